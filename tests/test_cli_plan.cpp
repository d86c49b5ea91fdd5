// `lobefx plan` through the real command line: keys, text, and bad scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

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

TEST(CliPlan, WarnsOfAMaterialItCannotServe) {
  const std::string scene = (std::filesystem::temp_directory_path() / "lobefx_test_cli_plan_warn.toml").string();
  std::ofstream(scene) << "[unit]\noutput_bits = 12\ninput_bits = 8\nangle = \"dot\"\n"
                          "[[material]]\nname = \"mirror\"\nn = 1e6\nk = 2\n"
                          "[[material]]\nname = \"broad\"\nn = 4\nk = 1\n";
  const auto r = run({"plan", scene, "--json", "--samples", "300"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["warnings"].is_array());
  const auto it = std::find_if(j["warnings"].begin(), j["warnings"].end(),
                               [](const auto& w) { return w["material"] == "mirror"; });
  ASSERT_NE(it, j["warnings"].end()) << j["warnings"].dump(2);
  const auto& w = *it;
  for (const char* key : {"material", "e2e_max_ulp", "limit_ulp", "cause", "fix", "fix_angle",
                          "fix_input_bits", "fix_e2e_max_ulp", "text"})
    EXPECT_TRUE(w.contains(key)) << key;
  EXPECT_GT(w["e2e_max_ulp"].get<double>(), w["limit_ulp"].get<double>());
  EXPECT_GT(w["fix_input_bits"].get<int>(), 8);
  // The mirror's own figure from the materials table.
  EXPECT_EQ(w["e2e_max_ulp"], j["materials"][0]["e2e_max_ulp"]);
  // On standard error too, naming the scene and the material.
  EXPECT_NE(r.err.find("lobefx plan: warning: " + scene + ": material 'mirror': end-to-end error"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(w["fix"].get<std::string>()), std::string::npos) << r.err;
  std::filesystem::remove(scene);

  const auto quiet = run({"plan", "--json", "--samples", "300"});
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(nlohmann::json::parse(quiet.out)["warnings"], nlohmann::json::array());
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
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

// The line after the stages gives the planned unit's own K_MAX, the one its
// configuration has: 1 for a Blinn unit (no power stage), the materials'
// largest k for an F_mod unit, on mixed.toml's materials either way.
TEST(CliPlan, TheKMaxLineIsTheUnitsOwn) {
  const auto dir = std::filesystem::temp_directory_path() / "lobefx_test_cli_plan_kmax";
  std::filesystem::create_directories(dir);
  const auto blinn_mixed = dir / "mixed-blinn.toml";
  std::ofstream(blinn_mixed) << "[unit]\noutput_bits = 14\naccuracy_ulps = 1\nangle = \"chord\"\nlobe = \"blinn\"\n"
                                "[frame]\nwidth = 2560\nheight = 1440\nlights = 4\n"
                                "[[material]]\nname = \"rubber\"\nn = 8\nnormalise = true\n"
                                "[[material]]\nname = \"plastic\"\nn = 60\nnormalise = true\n"
                                "[[material]]\nname = \"lacquer\"\nn = 400\nnormalise = true\n"
                                "[[material]]\nname = \"chrome-trim\"\nn = 2000\nnormalise = false\n";
  for (auto [scene, k_max] : {std::pair{blinn_mixed.string(), 1},
                              std::pair{std::string(LOBEFX_SCENE_DIR) + "/blinn.toml", 1},
                              std::pair{std::string(LOBEFX_SCENE_DIR) + "/mixed.toml", 4}}) {
    const auto r = run({"plan", scene, "--samples", "300"});
    ASSERT_EQ(r.code, 0) << scene << ": " << r.err;
    const auto line = r.out.find("\nK_MAX = ");
    ASSERT_NE(line, std::string::npos) << r.out;
    EXPECT_EQ(std::stoi(r.out.substr(line + 9)), k_max) << scene;
    const auto cfg = r.out.find("\nk_max = ", r.out.find("\nConfiguration\n"));
    ASSERT_NE(cfg, std::string::npos) << r.out;
    EXPECT_EQ(std::stoi(r.out.substr(cfg + 9)), k_max) << scene;
    const auto j = run({"plan", scene, "--samples", "300", "--json"});
    ASSERT_EQ(j.code, 0) << j.err;
    EXPECT_EQ(nlohmann::json::parse(j.out)["k_max"].get<int>(), k_max) << scene;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lobefx
