// Units pipelined to a clock by the planner, through the standard-cell flow
// (Yosys onto osu018, OpenSTA): the slack at the requested clock is met, the
// latency is the cost model's, and the delay and area model is within its
// tolerance of the flow. The pipelined RTL lints clean under Verilator -Wall
// and Icarus Verilog parses it. A scene's clock_mhz and target.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "asic_flow.hpp"
#include "cli/unit_rtl.hpp"
#include "cost_model.hpp"
#include "scene.hpp"
#include "synth_report.hpp"
#include "tool.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_pipe_sta_" + name);
  fs::remove_all(d);
  return d.string();
}

std::string text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Plans the unit for the clock, maps and times it at that clock.
void expect_meets(const std::string& scene, const std::string& config, double mhz, bool model_checked) {
  const std::string tag = (config.empty() ? fs::path(scene).stem().string() : config) + "_" +
                          std::to_string(static_cast<int>(mhz));
  const cli::ChosenUnit u = cli::choose_unit(scene, config, {mhz, "asic-osu018"});
  ASSERT_TRUE(u.pipeline.has_value()) << tag;
  EXPECT_TRUE(u.pipeline->met) << tag << ": " << u.pipeline->miss;
  const std::string dir = fresh_dir(tag);
  cli::write_rtl_dir(u, dir);
  const synth::AsicReport r = synth::synthesise_asic(dir, dir + "/synth", "asic-osu018", mhz);
  ASSERT_TRUE(r.slack_ns.has_value()) << tag;
  EXPECT_GE(*r.slack_ns, 0.0) << tag << ": critical " << r.critical.from << " -> " << r.critical.to << " "
                              << r.critical.delay_ns << " ns";
  EXPECT_EQ(r.latency_cycles, unit_cost(u.cfg, u.materials).latency_cycles) << tag;
  if (model_checked) {
    EXPECT_NEAR(u.timing.fmax_mhz, r.fmax_mhz, 0.15 * r.fmax_mhz) << tag << ": the delay model's fmax";
    EXPECT_NEAR(u.timing.area_um2, r.area_um2, 0.10 * r.area_um2) << tag << ": the area model's area";
  }
  fs::remove_all(dir);
}

TEST(PipelineSta, NarrowMeetsTwoClocks) {
  expect_meets("", "narrow", 150, true);
  expect_meets("", "narrow", 250, true);
}

// The Blinn scene's unit, its exp stage cut by the planner (the cos stage's
// cuts, then the shift by e): the slack is met, the latency is the cost
// model's and the delay and area model within its tolerance.
TEST(PipelineSta, BlinnScenePlanMeets150MHz) { expect_meets(LOBEFX_SCENE_DIR "/blinn.toml", "", 150, true); }

TEST(PipelineSta, GlossyScenePlanMeetsTwoClocks) {
  expect_meets(LOBEFX_SCENE_DIR "/glossy.toml", "", 100, false);
  expect_meets(LOBEFX_SCENE_DIR "/glossy.toml", "", 150, false);
}

// The default unit at 250 MHz: the planner cuts inside the partial
// products' sums and between y's rounding and coef * y; the mapped unit
// meets the clock (the whole default mapping takes minutes: slow).
TEST(PipelineSta, DefaultMeets250MHz) { expect_meets("", "default", 250, false); }

// The delay model's fmax against the flow's, minimal pipelined (its area is
// outside the model's 10 %: README, "Pipelining to a clock").
TEST(PipelineSta, MinimalDelayModelWithinFifteenPercent) {
  const cli::ChosenUnit u = cli::choose_unit("", "minimal", {200, "asic-osu018"});
  const std::string dir = fresh_dir("minimal_model");
  cli::write_rtl_dir(u, dir);
  const synth::AsicReport r = synth::synthesise_asic(dir, dir + "/synth", "asic-osu018", 200.0);
  EXPECT_NEAR(u.timing.fmax_mhz, r.fmax_mhz, 0.15 * r.fmax_mhz);
  EXPECT_GE(*r.slack_ns, 0.0);
  fs::remove_all(dir);
}

TEST(PipelineRtl, LintsCleanAndIcarusParsesIt) {
  for (const auto& [config, mhz] : std::vector<std::pair<std::string, double>>{{"narrow", 350}, {"minimal", 250}}) {
    const cli::ChosenUnit u = cli::choose_unit("", config, {mhz, "asic-osu018"});
    const std::string dir = fresh_dir("lint_" + config);
    const RtlFiles f = cli::write_rtl_dir(u, dir);
    std::vector<std::string> files = {f.package};
    std::istringstream list(text(dir + "/lobefx.f"));
    for (std::string l; std::getline(list, l);)
      if (!l.empty() && l.find("lobefx_cfg_pkg") == std::string::npos) files.push_back(dir + "/" + l);
    std::vector<std::string> vl = {"verilator", "--lint-only", "-Wall", "--top-module", "lobefx_top"};
    vl.insert(vl.end(), files.begin(), files.end());
    const auto r = synth::run_tool(vl, dir + "/lint.log", 300);
    EXPECT_EQ(r.exit_code, 0) << config << "\n" << text(dir + "/lint.log");
    EXPECT_EQ(text(dir + "/lint.log"), "") << config;
    std::vector<std::string> iv = {"iverilog", "-g2012", "-o", dir + "/a.vvp"};
    iv.insert(iv.end(), files.begin(), files.end());
    const auto ri = synth::run_tool(iv, dir + "/iverilog.log", 300);
    EXPECT_EQ(ri.exit_code, 0) << config << "\n" << text(dir + "/iverilog.log");
    fs::remove_all(dir);
  }
}

// Every cut taken, the multipliers in four slices summed in two groups: the
// cost model's register bits are the flip-flops Yosys keeps (constant and
// unread bits go), as at the natural depth (test_synth).
void expect_cut_registers_match_yosys(const std::string& config, const std::string& scene = "") {
  {
    cli::ChosenUnit u = cli::choose_unit(scene, config);
    PipelineConfig& p = u.cfg.pipeline;
    for (int i = 0; i < kCuts; ++i) p.cut[i] = Reg::reg;
    if (u.cfg.k_max < 2) p.at(Cut::power_partial) = p.at(Cut::power_sum) = Reg::none;
    for (int i = 0; i < kMuls; ++i) {
      const int w = u.cfg.sliced_width(static_cast<Mul>(i));
      int n = w == 0 ? 1 : std::min(4, w);
      while (n > 1 && !valid_slices(w, n)) --n;
      p.slices[i] = n;
      p.groups[i] = n >= 2 ? 2 : 1;
    }
    u.cfg.validate();
    const std::string dir = fresh_dir("regs_" + (config.empty() ? fs::path(scene).stem().string() : config));
    cli::write_rtl_dir(u, dir);
    synth::SynthOptions opt;
    opt.ice40 = false;
    const synth::SynthReport r = synth::synthesise(dir, dir + "/synth", opt);
    const UnitCost c = unit_cost(u.cfg, u.materials);
    std::string groups;  // the model's, to find the one that differs
    for (const RegisterGroup& g : c.registers) groups += "\n  " + g.where + " " + std::to_string(g.flops());
    EXPECT_EQ(c.register_bits, r.coarse.register_bits) << config << scene << groups;
    EXPECT_LE(c.register_bits, c.register_bits_declared) << config;
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at when it fails
  }
}
TEST(PipelineRtl, CutRegistersMatchYosys) { expect_cut_registers_match_yosys("narrow"); }
// The Blinn unit: the exp stage's cuts (the cos stage's, with e in the side band).
TEST(PipelineRtl, BlinnCutRegistersMatchYosys) {
  expect_cut_registers_match_yosys("", LOBEFX_SCENE_DIR "/blinn.toml");
}
// About two minutes of Yosys: slow.
TEST(PipelineRtl, DefaultCutRegistersMatchYosys) { expect_cut_registers_match_yosys("default"); }

TEST(PipelineScene, ClockAndTargetAreRead) {
  const Scene s = parse_scene("[unit]\nclock_mhz = 180\ntarget = \"asic-osu035\"\n[[material]]\nname = \"a\"\nn = 40\nk = 2\n");
  ASSERT_TRUE(s.clock_mhz.has_value());
  EXPECT_EQ(*s.clock_mhz, 180);
  EXPECT_EQ(s.target, "asic-osu035");
  EXPECT_TRUE(s.target_given);
  try {
    parse_scene("[unit]\ntarget = \"asic-osu999\"\n[[material]]\nname = \"a\"\nn = 40\nk = 2\n", "t.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key(), "unit.target") << e.what();
    EXPECT_NE(std::string(e.what()).find("ice40-up5k"), std::string::npos) << e.what();
  }
  try {
    parse_scene("[unit]\nclock_mhz = 0\n[[material]]\nname = \"a\"\nn = 40\nk = 2\n", "t.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key(), "unit.clock_mhz") << e.what();
  }
}

}  // namespace
}  // namespace lobefx
