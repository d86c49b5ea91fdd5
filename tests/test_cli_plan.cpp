// `lobefx plan` through the real command line: keys, text, and bad scenes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace lobefx {
namespace {

using testing_cli::run;

TEST(CliPlan, JsonOfBuiltInScene) {
  const auto r = run({"plan", "--json", "--samples", "300"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scene"], "<built-in>");
  for (const char* key : {"k_max", "angle", "q_max", "input_bits", "output_bits", "materials",
                          "stages", "width_search", "config", "cost", "default_unit_cost"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"multipliers", "multipliers_by_width", "table_bits"})
    EXPECT_TRUE(j["cost"].contains(key)) << key;
  EXPECT_EQ(j["materials"].size(), 2u);
  EXPECT_EQ(j["stages"].size(), 8u);
}

TEST(CliPlan, TextNamesWhatWasLeftOut) {
  const auto r = run({"plan", std::string(LOBEFX_SCENE_DIR) + "/glossy.toml", "--samples", "300"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("left out  material table: one material"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("K_MAX = 3"), std::string::npos) << r.out;
}

TEST(CliPlan, BadScenesFailWithTheirMessage) {
  const auto missing = run({"plan", "/nonexistent.toml"});
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("/nonexistent.toml"), std::string::npos) << missing.err;
}

TEST(CliPlan, GlossMapKeepsThePerPixelStage) {
  const auto pp = run({"plan", std::string(LOBEFX_SCENE_DIR) + "/glossmap.toml"});
  ASSERT_EQ(pp.code, 0) << pp.err;
  EXPECT_NE(pp.out.find("kept      per-pixel s2, coef from n: n arrives with each pixel (worn-paint in [8, 512]"),
            std::string::npos)
      << pp.out;
  EXPECT_NE(pp.out.find("per_pixel_n = on"), std::string::npos) << pp.out;
}

}  // namespace
}  // namespace lobefx
