// The cost model (core/rtl/cost_model.hpp) against Yosys on the emitted RTL
// (sim/synth), nextpnr-ice40's fmax where the unit fits an iCE40UP5K, and the
// errors a missing or failing tool gives.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.hpp"
#include "cli/unit_rtl.hpp"
#include "cost_model.hpp"
#include "synth_report.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_synth_" + name);
  fs::remove_all(d);
  return d.string();
}

using Widths = std::vector<std::pair<int, int>>;  // (larger, smaller) operand width, sorted

Widths sorted(Widths w) {
  for (auto& [a, b] : w)
    if (a < b) std::swap(a, b);
  std::sort(w.begin(), w.end());
  return w;
}

// Emits the unit, counts it with Yosys (coarse cells only) and checks every
// figure the cost model predicts for synthesis.
void expect_model_matches_yosys(const std::string& scene, const std::string& config,
                                const std::string& tag) {
  const cli::ChosenUnit u = cli::choose_unit(scene, config);
  const std::string dir = fresh_dir(tag);
  cli::write_rtl_dir(u, dir);
  synth::SynthOptions opt;
  opt.ice40 = false;
  const synth::SynthReport r = synth::synthesise(dir, dir + "/synth", opt);
  const UnitCost c = unit_cost(u.cfg, u.materials);

  Widths model, yosys;
  for (const auto& m : c.multipliers) model.push_back({m.synth_a_bits, m.synth_b_bits});
  for (const auto& m : r.coarse.multipliers) yosys.push_back({m.a_bits, m.b_bits});
  EXPECT_EQ(sorted(model), sorted(yosys)) << tag << ": multipliers by operand width";
  // The datapath widths bound what synthesis keeps (constant columns only go).
  for (const auto& m : c.multipliers) {
    EXPECT_LE(m.synth_a_bits, m.a_bits) << m.stage;
    // b gains a 0 sign bit when it is unsigned in a signed product; a signed
    // b (the squares) does not, and theta2's top bits are 0 with the R table's
    // range cut: the multiset above carries the exact widths.
    EXPECT_LE(m.synth_b_bits, m.b_bits + (m.signed_mul ? 1 : 0)) << m.stage;
    EXPECT_GE(m.synth_b_bits, m.b_bits - u.cfg.r_range_bits) << m.stage;
  }
  // Yosys drops a ROM's constant columns (opt_mem); the model counts them apart.
  EXPECT_EQ(c.table_stored_bits(), r.coarse.table_bits()) << tag << ": table bits";
  EXPECT_LE(c.table_stored_bits(), c.table_bits());
  EXPECT_EQ(c.register_bits, r.coarse.register_bits) << tag << ": register bits";
  EXPECT_LE(c.register_bits, c.register_bits_declared);
}

TEST(SynthCrossCheck, NarrowMatchesCostModel) { expect_model_matches_yosys("", "narrow", "narrow"); }
TEST(SynthCrossCheck, MinimalMatchesCostModel) { expect_model_matches_yosys("", "minimal", "minimal"); }
// One material: its s2 and coef are constants (no table, no registers), s2
// a 7-bit constant after its zero columns go.
TEST(SynthCrossCheck, GlossyScenePlanMatchesCostModel) {
  expect_model_matches_yosys(LOBEFX_SCENE_DIR "/glossy.toml", "", "glossy");
}
TEST(SynthCrossCheck, MixedScenePlanMatchesCostModel) {
  expect_model_matches_yosys(LOBEFX_SCENE_DIR "/mixed.toml", "", "mixed");
}

// Per-pixel n: two more multipliers in stage 1 (n by the s2 and coef slopes,
// constants of its one material), s2 and coef registers fed by them.
TEST(SynthCrossCheck, GlossMapScenePlanMatchesCostModel) {
  expect_model_matches_yosys(LOBEFX_SCENE_DIR "/glossmap.toml", "", "glossmap");
}

TEST(SynthPnr, NarrowFitsUp5kWithPositiveFmax) {
  const cli::ChosenUnit u = cli::choose_unit("", "narrow");
  const std::string dir = fresh_dir("pnr");
  cli::write_rtl_dir(u, dir);
  const synth::SynthReport r = synth::synthesise(dir, dir + "/synth");
  EXPECT_GT(r.ice40.lut4, 0);
  EXPECT_GT(r.ice40.mac16, 0);
  EXPECT_LE(r.ice40.mac16, 8);
  // synth_ice40 keeps every coarse register bit except what it merges further.
  EXPECT_LE(r.ice40.dff, r.coarse.register_bits);
  ASSERT_EQ(r.pnr.status, "placed") << r.pnr.reason;
  EXPECT_GT(r.pnr.fmax_mhz, 1.0);
  EXPECT_LT(r.pnr.fmax_mhz, 500.0);
  EXPECT_GT(r.pnr.lc_used, r.ice40.lut4 / 2);
  EXPECT_LE(r.pnr.lc_used, r.pnr.lc_available);
  EXPECT_EQ(r.pnr.io_used, 4);  // the pin wrapper
}

// narrow pipelined by the ice40-up5k model to 50 MHz: nextpnr places it at
// 50 MHz or more on seeds 1-3 (1-8 measured: 50.2 to 54.6 MHz; 45.8 to 48.7
// on seeds 1-4 when the planner put the iCE40's skid buffers at stage
// outputs), within the delay model's 15 % of the plan's estimate, with every
// SB_MAC16 clocked (a DSP without a register would be timed apart from clk)
// and within the device.
TEST(SynthPnr, NarrowPlannedTo50MHzMeetsItOnUp5k) {
  const cli::ChosenUnit u = cli::choose_unit("", "narrow", {50, "ice40-up5k"});
  ASSERT_TRUE(u.pipeline.has_value());
  EXPECT_TRUE(u.pipeline->met) << u.pipeline->miss;
  const std::string dir = fresh_dir("pnr50");
  cli::write_rtl_dir(u, dir);
  for (int seed : {1, 2, 3}) {
    synth::SynthOptions opt;
    opt.freq_mhz = 50;
    opt.seed = seed;
    const synth::SynthReport r = synth::synthesise(dir, dir + "/synth" + std::to_string(seed), opt);
    ASSERT_EQ(r.pnr.status, "placed") << r.pnr.reason;
    std::printf("narrow planned to 50 MHz, seed %d: nextpnr %.2f MHz, the plan's model %.2f MHz\n", seed,
                r.pnr.fmax_mhz, u.timing.fmax_mhz);
    EXPECT_GE(r.pnr.fmax_mhz, 50.0) << "seed " << seed << ", see " << r.pnr.log;
    EXPECT_GE(r.pnr.fmax_mhz, 0.85 * u.timing.fmax_mhz) << "seed " << seed << ", see " << r.pnr.log;
    EXPECT_LE(r.pnr.fmax_mhz, 1.15 * u.timing.fmax_mhz) << "seed " << seed << ", see " << r.pnr.log;
    EXPECT_GT(r.ice40.mac16, 0);
    EXPECT_EQ(r.ice40.mac16_unclocked, 0);
    EXPECT_LE(r.pnr.dsp_used, r.pnr.dsp_available);
    EXPECT_LE(r.pnr.lc_used, r.pnr.lc_available);
    EXPECT_LE(r.pnr.ram_used, r.pnr.ram_available);
    std::ifstream log(r.pnr.log);
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("PACKER_GND_NET_$glb_clk"), std::string::npos) << "a path timed in the tied-off clock";
  }
}

TEST(SynthPnr, MinimalDoesNotFitUp5kAndSaysWhy) {
  const std::string dir = fresh_dir("nofit");
  cli::write_rtl_dir(cli::choose_unit("", "minimal"), dir);
  const synth::SynthReport r = synth::synthesise(dir, dir + "/synth");
  ASSERT_GT(r.ice40.mac16, 8);
  EXPECT_EQ(r.pnr.status, "does_not_fit");
  EXPECT_NE(r.pnr.reason.find("SB_MAC16 " + std::to_string(r.ice40.mac16) + " > 8"), std::string::npos)
      << r.pnr.reason;
}

TEST(SynthTool, MissingYosysNamesToolAndCommand) {
  const std::string dir = fresh_dir("missing");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  synth::SynthOptions opt;
  opt.yosys = "/nonexistent/yosys";
  try {
    synth::synthesise(dir, dir + "/synth", opt);
    FAIL() << "no error";
  } catch (const synth::ToolError& e) {
    EXPECT_EQ(e.tool(), "/nonexistent/yosys");
    const std::string w = e.what();
    EXPECT_NE(w.find("not found"), std::string::npos) << w;
    EXPECT_NE(w.find("command: '/nonexistent/yosys'"), std::string::npos) << w;
  }
}

TEST(SynthTool, FailingYosysNamesLog) {
  const std::string dir = fresh_dir("failing");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  synth::SynthOptions opt;
  opt.yosys = "/bin/false";
  try {
    synth::synthesise(dir, dir + "/synth", opt);
    FAIL() << "no error";
  } catch (const synth::ToolError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.tool(), "/bin/false");  // the program given, not "yosys"
    EXPECT_EQ(w.rfind("/bin/false: failed (exit 1)", 0), 0u) << w;
    EXPECT_NE(w.find("log: " + fs::absolute(dir + "/synth/coarse.log").string()), std::string::npos) << w;
  }
}

TEST(SynthTool, FailingNextpnrNamesToolCommandAndLog) {
  const std::string dir = fresh_dir("failing_pnr");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  synth::SynthOptions opt;
  opt.nextpnr = "/bin/false";
  try {
    synth::synthesise(dir, dir + "/synth", opt);
    FAIL() << "no error";
  } catch (const synth::ToolError& e) {
    EXPECT_EQ(e.tool(), "/bin/false");
    EXPECT_NE(e.command().find("'/bin/false' '--up5k'"), std::string::npos) << e.command();
    EXPECT_NE(std::string(e.what()).find("log: "), std::string::npos) << e.what();
  }
}

TEST(SynthTool, NotAnRtlDirectory) {
  const std::string dir = fresh_dir("empty");
  fs::create_directories(dir);
  try {
    synth::synthesise(dir, dir + "/synth");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + " is not an emitted RTL directory: " + dir + "/lobefx.f missing"),
              std::string::npos)
        << e.what();
  }
}

// The sources are the ones the folder's lobefx.f lists: another .sv file
// there (here one Yosys cannot parse) is not read.
TEST(SynthTool, ReadsTheFileListNotEverySvFile) {
  const std::string dir = fresh_dir("list");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  std::ofstream(dir + "/zz_not_listed.sv") << "module broken(; endmodule\n";
  const auto srcs = synth::rtl_sources(dir);
  EXPECT_EQ(fs::path(srcs.front()).filename(), "lobefx_cfg_pkg.sv");
  EXPECT_EQ(std::count_if(srcs.begin(), srcs.end(),
                          [](const std::string& s) { return s.find("zz_not_listed") != std::string::npos; }),
            0);
  synth::SynthOptions opt;
  opt.ice40 = false;
  const synth::SynthReport r = synth::synthesise(dir, dir + "/synth", opt);
  EXPECT_GT(r.coarse.multipliers.size(), 0u);
}

TEST(CliSynth, JsonOfNarrowWithoutPnr) {
  const std::string dir = fresh_dir("cli");
  const auto r = testing_cli::run({"synth", "--config", "narrow", "--out", dir, "--json", "--no-pnr"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pnr"]["status"], "skipped");
  EXPECT_EQ(j["cost_model"]["multipliers_by_synth_width"], j["yosys"]["multipliers_by_width"]);
  EXPECT_EQ(j["cost_model"]["register_bits"], j["yosys"]["register_bits"]);
  EXPECT_EQ(j["cost_model"]["table_stored_bits"], j["yosys"]["table_bits"]);
  EXPECT_GT(j["ice40"]["lut4"].get<long long>(), 0);
  EXPECT_TRUE(j["scene"].is_null());
}

TEST(CliSynth, MissingToolIsAClearError) {
  const std::string dir = fresh_dir("cli_missing");
  const auto r = testing_cli::run({"synth", "--config", "narrow", "--out", dir, "--yosys", "/nonexistent/yosys"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lobefx synth: /nonexistent/yosys: program not found"), std::string::npos) << r.err;
}

// A --yosys PROGRAM that runs and fails is named as that program.
TEST(CliSynth, FailingYosysIsNamedAsGiven) {
  const std::string dir = fresh_dir("cli_failing");
  const auto r = testing_cli::run({"synth", "--config", "narrow", "--out", dir, "--no-pnr", "--yosys", "/bin/false"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lobefx synth: /bin/false: failed (exit 1)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("yosys: failed"), std::string::npos) << r.err;
}

TEST(CliSynth, SceneAndConfigTogetherRejected) {
  const auto r = testing_cli::run({"synth", LOBEFX_SCENE_DIR "/glossy.toml", "--config", "narrow", "--out", fresh_dir("both")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("give a scene or --config, not both"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lobefx
