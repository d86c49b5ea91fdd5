// synth on a standard-cell target with a clock closes timing (sim/cli/
// synth_closure.hpp): the JSON's closure, each stage's model and measured
// delay, the last iteration's slack the report's. synth SCENE takes the
// scene's [unit] target (the flag over it; ice40-up5k when neither names one).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "mapped_unit.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing_asic::fresh_dir;

std::string scene_file(const std::string& name, const std::string& unit) {
  const fs::path p = fs::temp_directory_path() / (name + ".toml");
  std::ofstream(p) << "[unit]\n" << unit << "[[material]]\nname = \"a\"\nn = 40\nk = 2\n";
  return p.string();
}

json synth_json(const std::vector<std::string>& flags, const std::string& tag) {
  std::vector<std::string> args = {"synth"};
  args.insert(args.end(), flags.begin(), flags.end());
  for (const char* a : {"--out", "", "--json"}) args.push_back(a);
  args[args.size() - 2] = fresh_dir(tag);
  const auto r = testing_cli::run(args);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json();
}

void expect_closure_consistent(const json& j, double mhz) {
  ASSERT_TRUE(j.contains("closure")) << j.dump();
  const auto& c = j["closure"];
  ASSERT_FALSE(c.empty());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i]["iteration"], i + 1);
    double worst = 0;
    std::string worst_name;
    for (const auto& s : c[i]["stages"]) {
      for (const char* k : {"name", "model_delay_ns", "corrected_delay_ns", "measured_delay_ns"})
        EXPECT_TRUE(s.contains(k)) << k;
      EXPECT_GT(s["model_delay_ns"].get<double>(), 0);
      if (s["measured_delay_ns"].get<double>() > worst)
        worst = s["measured_delay_ns"].get<double>(), worst_name = s["name"];
    }
    EXPECT_EQ(c[i]["worst_stage"], worst_name);
    EXPECT_LE(c[i]["slack_ns"].get<double>(), 1e3 / mhz - worst + 1e-9);
  }
  // The last iteration is the mapping the report describes.
  EXPECT_NEAR(c.back()["slack_ns"].get<double>(), j["slack_ns"].get<double>(), 2e-3);
  for (const auto& s : c.back()["stages"])
    for (const auto& f : j["stages"])
      if (f["name"] == "u_" + s["name"].get<std::string>()) {
        EXPECT_NEAR(s["measured_delay_ns"].get<double>(), f["delay_ns"].get<double>(), 1e-9) << s["name"];
      }
  EXPECT_EQ(j["closure_met"], c.back()["slack_ns"].get<double>() >= 0);
}

// The smallest unit at a clock the model's plan meets: one iteration.
TEST(SynthClosure, NarrowMetAt150MHzInOneIteration) {
  const json j = synth_json({"--config", "narrow", "--target", "asic-osu018", "--clock-mhz", "150"}, "n150");
  expect_closure_consistent(j, 150);
  EXPECT_EQ(j["closure"].size(), 1u);
  EXPECT_TRUE(j["closure_met"].get<bool>());
  EXPECT_TRUE(j["closure_limit"].is_null());
}

// Narrow at 200 MHz: the model's plan misses in STA (its angle stage); the
// stage is cut again with its measured delay and the clock is met.
TEST(SynthClosureSlow, NarrowAt200MHzMissesThenMeets) {
  const json j = synth_json({"--config", "narrow", "--target", "asic-osu018", "--clock-mhz", "200"}, "n200");
  expect_closure_consistent(j, 200);
  const auto& c = j["closure"];
  ASSERT_GE(c.size(), 2u);
  EXPECT_LT(c.front()["slack_ns"].get<double>(), 0);
  EXPECT_GE(c.back()["slack_ns"].get<double>(), 0);
  EXPECT_TRUE(j["closure_met"].get<bool>());
  EXPECT_GT(j["pipeline"]["extra_cycles"].get<int>(), 0);
}

// Without synthesis: an unrunnable --sta shows which flow synth took.
TEST(SynthTarget, TheScenesTargetUnlessTheFlagSaysOtherwise) {
  const std::string asic = scene_file("asic_scene", "target = \"asic-osu018\"\n");
  const std::string none = scene_file("plain_scene", "");
  const auto a = testing_cli::run({"synth", asic, "--sta", "/nonexistent/sta", "--out", fresh_dir("t1")});
  EXPECT_EQ(a.code, 1);
  EXPECT_NE(a.err.find("/nonexistent/sta: program not found"), std::string::npos) << a.err;
  const auto b = testing_cli::run({"synth", none, "--sta", "/nonexistent/sta", "--out", fresh_dir("t2")});
  EXPECT_EQ(b.code, 1);
  EXPECT_NE(b.err.find("--sta does not apply to --target ice40-up5k"), std::string::npos) << b.err;
  const auto c = testing_cli::run(
      {"synth", asic, "--target", "ice40-up5k", "--sta", "/nonexistent/sta", "--out", fresh_dir("t3")});
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.err.find("--sta does not apply to --target ice40-up5k"), std::string::npos) << c.err;
  // A named configuration has no scene: the iCE40 flow unless --target says otherwise.
  const auto d = testing_cli::run({"synth", "--config", "narrow", "--sta", "/x", "--out", fresh_dir("t4")});
  EXPECT_NE(d.err.find("--sta does not apply to --target ice40-up5k"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace lobefx
