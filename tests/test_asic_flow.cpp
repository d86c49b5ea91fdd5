// The standard-cell flow (sim/synth/asic_flow.*): Yosys onto the OSU cells,
// OpenSTA's slack on either side of fmax, the report's figures consistent
// with each other, the stage table from lobefx_top's stage instances, and
// the errors a missing program or library gives.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "example_scenes.hpp"
#include "asic_flow.hpp"
#include "cli/unit_rtl.hpp"
#include "cli_runner.hpp"
#include "cost_model.hpp"
#include "named_configs.hpp"
#include "tool.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_asic_" + name);
  fs::remove_all(d);
  return d.string();
}

const std::vector<std::string> kStages = {"u_q", "u_angle", "u_scale", "u_cos", "u_power", "u_norm"};

// The report's figures agree with each other and with the RTL.
void expect_consistent(const synth::AsicReport& r, const cli::ChosenUnit& u) {
  std::vector<std::string> names;
  double area = 0, worst = 0;
  long long regs = 0;
  for (const auto& s : r.stages) {
    names.push_back(s.name);
    area += s.area_um2;
    regs += s.registers;
    EXPECT_GT(s.registers, 0) << s.name;
    EXPECT_GT(s.area_um2, 0) << s.name;
    EXPECT_GT(s.worst.delay_ns, 0) << s.name;
    EXPECT_LE(s.worst.delay_ns, r.critical.delay_ns + 1e-9) << s.name;
    // The path ends in the stage's own registers.
    EXPECT_EQ(s.worst.to.rfind(s.instance + "/", 0), 0u) << s.name << ": " << s.worst.to;
    EXPECT_FALSE(s.worst.from.empty()) << s.name;
    worst = std::max(worst, s.worst.delay_ns);
  }
  // In pipeline order, the instances lobefx_top holds (generate scope dropped).
  // A Blinn unit's stage 4 is the exp stage, and it has no power stage; a
  // lut unit's stage 2 is the lut stage, and it has no stages 3 to 5.
  std::vector<std::string> expected =
      u.cfg.lobe == Lobe::blinn ? std::vector<std::string>{"u_q", "u_angle", "u_scale", "u_exp", "u_norm"} : kStages;
  if (u.cfg.table_lobe()) expected = {"u_q", "u_lut", "u_norm"};
  if (!u.cfg.normalise) expected.pop_back();
  EXPECT_EQ(names, expected);
  if (u.cfg.normalise) {
    EXPECT_EQ(r.stages.back().instance, "g_norm.u_norm");
    EXPECT_EQ(r.stages.back().module, "lobefx_stage_norm");
  }
  EXPECT_NEAR(area, r.area_um2, 0.5) << "area = sum of the stages";
  EXPECT_EQ(regs, r.registers);
  EXPECT_NEAR(r.fmax_mhz, 1e3 / r.critical.delay_ns, 1e-9);
  // The worst path ends in a stage's registers or at an output.
  const double out = r.to_outputs ? r.to_outputs->delay_ns : 0;
  EXPECT_NEAR(std::max(worst, out), r.critical.delay_ns, 1e-4);
  EXPECT_EQ(r.latency_cycles, unit_cost(u.cfg, u.materials).latency_cycles);
  EXPECT_GT(r.cells, r.registers);
}

// Maps the unit once, then times it below and above fmax.
void expect_slack_sign(const std::string& scene, const std::string& config, const std::string& tag) {
  const cli::ChosenUnit u = cli::choose_unit(scene, config);
  const std::string dir = fresh_dir(tag);
  cli::write_rtl_dir(u, dir);
  const synth::AsicReport r = synth::synthesise_asic(dir, dir + "/synth", "asic-osu018");
  EXPECT_FALSE(r.clock_mhz.has_value());
  EXPECT_FALSE(r.slack_ns.has_value());
  expect_consistent(r, u);
  // Pre-layout 0.18 um: a unit of a few multipliers per stage runs at tens to
  // hundreds of MHz in a few square millimetres at most.
  EXPECT_GT(r.fmax_mhz, 20);
  EXPECT_LT(r.fmax_mhz, 1000);
  EXPECT_GT(r.area_um2, 1e4);
  EXPECT_LT(r.area_um2, 2e7);

  for (const double f : {0.9, 1.1}) {
    const double clock = r.fmax_mhz * f;
    const synth::AsicReport t = synth::retime_asic(r, clock);
    ASSERT_TRUE(t.slack_ns.has_value());
    ASSERT_TRUE(t.clock_mhz.has_value());
    EXPECT_EQ(*t.clock_mhz, clock);
    if (f < 1)
      EXPECT_GE(*t.slack_ns, 0) << tag << " at " << clock << " MHz";
    else
      EXPECT_LT(*t.slack_ns, 0) << tag << " at " << clock << " MHz";
    // An ideal clock: the same netlist has the same worst path at any period.
    EXPECT_NEAR(t.critical.delay_ns, r.critical.delay_ns, 1e-3);
    EXPECT_NEAR(*t.slack_ns, 1e3 / clock - t.critical.delay_ns, 1e-3);
    expect_consistent(t, u);
  }
}

TEST(AsicFlow, NarrowSlackMetBelowFmaxViolatedAbove) { expect_slack_sign("", "narrow", "narrow"); }

TEST(AsicFlow, GlossyScenePlanSlackMetBelowFmaxViolatedAbove) {
  expect_slack_sign(LOBEFX_SCENE_DIR "/glossy.toml", "", "glossy");
}

// The library is the one the target names: the same unit in 0.35 um cells
// is larger and slower than in 0.18 um.
TEST(AsicFlow, NarrowOnOsu035IsLargerAndSlowerThanOsu018) {
  const std::string dir = fresh_dir("osu035");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  const auto a = synth::synthesise_asic(dir, dir + "/synth018", "asic-osu018");
  const auto b = synth::synthesise_asic(dir, dir + "/synth035", "asic-osu035");
  EXPECT_NE(b.liberty.find("osu035_stdcells.lib"), std::string::npos) << b.liberty;
  EXPECT_GT(b.area_um2, 2 * a.area_um2);
  EXPECT_GT(b.critical.delay_ns, 1.2 * a.critical.delay_ns);
}

TEST(AsicFlow, JsonOfNarrowFromTheCommandLine) {
  const std::string dir = fresh_dir("cli");
  const auto r = testing_cli::run(
      {"synth", "--config", "narrow", "--target", "asic-osu018", "--clock-mhz", "50", "--out", dir, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"target", "area_um2", "fmax_mhz", "critical_path_ns", "clock_mhz", "slack_ns",
                        "latency_cycles", "stages", "critical_path"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["target"], "asic-osu018");
  EXPECT_EQ(j["clock_mhz"].get<double>(), 50.0);
  const double crit = j["critical_path_ns"].get<double>();
  EXPECT_NEAR(j["fmax_mhz"].get<double>(), 1e3 / crit, 1e-6);
  EXPECT_NEAR(j["slack_ns"].get<double>(), 20.0 - crit, 1e-3);
  EXPECT_GE(j["slack_ns"].get<double>(), 0);  // narrow runs well above 50 MHz on 0.18 um
  EXPECT_EQ(j["critical_path"]["delay_ns"], j["critical_path_ns"]);
  double area = 0;
  std::vector<std::string> names;
  for (const auto& s : j["stages"]) {
    for (const char* k : {"name", "delay_ns", "area_um2"}) EXPECT_TRUE(s.contains(k)) << k;
    names.push_back(s["name"]);
    area += s["area_um2"].get<double>();
  }
  EXPECT_EQ(names, kStages);
  EXPECT_NEAR(area, j["area_um2"].get<double>(), 0.5);
  EXPECT_EQ(j["latency_cycles"], 7);
  EXPECT_TRUE(fs::is_regular_file(j["files"]["netlist"].get<std::string>()));
  EXPECT_EQ(j["work_dir"], (fs::path(dir) / "synth" / "asic-osu018").string());
}

TEST(AsicFlow, TextNamesTheLimitingStage) {
  const std::string dir = fresh_dir("text");
  const auto r = testing_cli::run({"synth", "--config", "narrow", "--target", "asic-osu018", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("critical path"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no clock asked for"), std::string::npos) << r.out;
  // One stage row is marked as the one that sets the clock.
  int marked = 0;
  std::istringstream lines(r.out);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("* u_", 0) == 0) ++marked;
  EXPECT_GE(marked, 1) << r.out;
}

// The model-beside-measured table pairs every stage the flow times: the
// lut unit's stage 2 (u_lut) is the model's angle stage, a Blinn unit's
// stage 4 (u_exp) its cos stage. Each row: the instance, the model's delay,
// STA's, the error.
void expect_every_stage_paired(const std::string& scene, const std::vector<std::string>& stages,
                               const std::string& tag) {
  const std::string dir = fresh_dir(tag);
  const auto r = testing_cli::run({"synth", scene, "--target", "asic-osu018", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t table = r.out.find("model    measured   error");
  ASSERT_NE(table, std::string::npos) << r.out;
  std::istringstream lines(r.out.substr(table));
  std::vector<std::string> rows;
  for (std::string l; std::getline(lines, l);) {
    std::istringstream f(l);
    std::string name;
    double model = 0, measured = 0;
    if (f >> name >> model >> measured && name.rfind("u_", 0) == 0) {
      rows.push_back(name);
      EXPECT_GT(model, 0) << l;
      EXPECT_GT(measured, 0) << l;
    }
  }
  EXPECT_EQ(rows, stages) << r.out;
}

TEST(AsicCli, ModelBesideMeasuredPairsTheLutStage) {
  expect_every_stage_paired(LOBEFX_SCENE_DIR "/lut.toml", {"u_q", "u_lut", "u_norm"}, "pair_lut");
}

TEST(AsicCli, ModelBesideMeasuredPairsTheExpStage) {
  expect_every_stage_paired(LOBEFX_SCENE_DIR "/blinn.toml", {"u_q", "u_angle", "u_scale", "u_exp", "u_norm"},
                            "pair_blinn");
}

// Every named configuration and every example scene's plan has an fmax and
// an area on osu018 (the default unit maps in about a minute).
struct Unit {
  std::string name, scene, config;
};

std::vector<Unit> every_unit() {
  std::vector<Unit> v;
  for (const auto& n : rtl_config_names()) v.push_back({"config_" + n, "", n});
  for (const auto& p : testing_files::example_scene_files())
    v.push_back({testing_files::scene_test_name(p), p.string(), ""});
  return v;
}

void PrintTo(const Unit& u, std::ostream* os) { *os << u.name; }

class AsicEveryUnit : public ::testing::TestWithParam<Unit> {};

TEST_P(AsicEveryUnit, HasFmaxAndAreaOnOsu018) {
  const Unit& p = GetParam();
  const cli::ChosenUnit u = cli::choose_unit(p.scene, p.config);
  const std::string dir = fresh_dir("every_" + p.name);
  cli::write_rtl_dir(u, dir);
  const synth::AsicReport r = synth::synthesise_asic(dir, dir + "/synth", "asic-osu018");
  expect_consistent(r, u);
  EXPECT_GT(r.fmax_mhz, 20);
  EXPECT_GT(r.area_um2, 1e4);
}

std::string unit_name(const ::testing::TestParamInfo<Unit>& i) { return i.param.name; }
INSTANTIATE_TEST_SUITE_P(Every, AsicEveryUnit, ::testing::ValuesIn(every_unit()), unit_name);

TEST(AsicTool, MissingStaIsNamedBeforeYosysRuns) {
  const std::string dir = fresh_dir("nosta");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  synth::AsicOptions opt;
  opt.sta = "/nonexistent/sta";
  try {
    synth::synthesise_asic(dir, dir + "/synth", "asic-osu018", std::nullopt, opt);
    FAIL() << "no error";
  } catch (const synth::ToolError& e) {
    EXPECT_EQ(e.tool(), "/nonexistent/sta");  // named as given
    const std::string w = e.what();
    EXPECT_NE(w.find("/nonexistent/sta"), std::string::npos) << w;
    EXPECT_NE(w.find("opensta"), std::string::npos) << w;
  }
  EXPECT_FALSE(fs::exists(dir + "/synth/asic_map.log"));
}

TEST(AsicTool, MissingLibraryIsNamed) {
  const std::string dir = fresh_dir("nolib");
  cli::write_rtl_dir(cli::choose_unit("", "narrow"), dir);
  synth::AsicOptions opt;
  opt.liberty = "/nonexistent/osu018_stdcells.lib";
  try {
    synth::synthesise_asic(dir, dir + "/synth", "asic-osu018", std::nullopt, opt);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("liberty file /nonexistent/osu018_stdcells.lib not found"), std::string::npos) << w;
    EXPECT_NE(w.find("asic-osu018"), std::string::npos) << w;
  }
}

// Yosys runs ABC from its own folder: a Yosys without yosys-abc beside it is refused.
TEST(AsicTool, MissingAbcBesideYosysIsNamed) {
  const std::string dir = fresh_dir("noabc");
  fs::create_directories(dir + "/bin");
  const std::string fake = dir + "/bin/yosys";
  std::ofstream(fake) << "#!/bin/sh\nexit 0\n";
  fs::permissions(fake, fs::perms::owner_all);
  synth::AsicOptions opt;
  opt.yosys = fake;
  try {
    synth::check_asic_tools("asic-osu018", opt);
    FAIL() << "no error";
  } catch (const synth::ToolError& e) {
    EXPECT_EQ(e.tool(), fs::canonical(dir).string() + "/bin/yosys-abc");
    EXPECT_NE(std::string(e.what()).find("berkeley-abc"), std::string::npos) << e.what();
  }
}

TEST(AsicTool, UnknownTargetListsTheAllowedOnes) {
  try {
    synth::asic_library("asic-osu013");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("asic-osu018 | asic-osu035 | asic-osu050"), std::string::npos) << e.what();
  }
}

TEST(AsicCli, MissingStaIsAClearError) {
  const auto r = testing_cli::run({"synth", "--config", "narrow", "--target", "asic-osu018", "--sta",
                                   "/nonexistent/sta", "--out", fresh_dir("cli_nosta")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lobefx synth: /nonexistent/sta: program not found or not executable: /nonexistent/sta"),
            std::string::npos)
      << r.err;
}

TEST(AsicCli, FlagsOfTheOtherFlowAreRefused) {
  // (--clock-mhz applies to both: it pipelines the unit.)
  const auto a = testing_cli::run({"synth", "--config", "narrow", "--sta", "sta", "--out", fresh_dir("f1")});
  EXPECT_EQ(a.code, 1);
  EXPECT_NE(a.err.find("--sta does not apply to --target ice40-up5k"), std::string::npos) << a.err;
  const auto b = testing_cli::run(
      {"synth", "--config", "narrow", "--target", "asic-osu035", "--no-pnr", "--out", fresh_dir("f2")});
  EXPECT_EQ(b.code, 1);
  EXPECT_NE(b.err.find("--no-pnr does not apply to --target asic-osu035"), std::string::npos) << b.err;
}

}  // namespace
}  // namespace lobefx
