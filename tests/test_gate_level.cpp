// Gate-level co-simulation (sim/synth/gate_sim.*): the netlist Yosys mapped
// onto the OSU 0.18 um cells equals the C++ model on every vector it is
// given (the directed corners, random vectors, a scene's frame, a `lobefx
// vectors` folder), natural and pipelined, on Icarus (the library's Verilog
// cells) and Verilator (the liberty's functions); a changed cell is caught at
// the first vector it changes; the activity of every cell is counted; the
// scene's frame (core/report/sphere_frame.*) as the unit sees it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "file_text.hpp"
#include "gate_sim.hpp"
#include "mapped_unit.hpp"
#include "named_configs.hpp"
#include "scene.hpp"
#include "sphere_frame.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_asic::map_unit;

void expect_equal_to_model(const synth::GateSimResult& r, std::size_t vectors) {
  EXPECT_TRUE(r.ok()) << (r.first ? r.first->report() : "results missing: " + std::to_string(r.missing));
  EXPECT_EQ(r.vectors, vectors);
  EXPECT_EQ(r.results, vectors);
  EXPECT_EQ(r.mismatches, 0u);
  EXPECT_EQ(r.missing, 0u);
  // One vector a clock, then the pipeline's drain.
  EXPECT_GE(r.cycles, vectors);
  EXPECT_LT(r.cycles, vectors + 64);
}

TEST(GateLevel, NarrowEqualsTheModelOnTheCornersAndRandomVectors) {
  const auto m = map_unit("", "narrow", "narrow_corners");
  const auto v = testing_asic::corners_and_random(m.model, 5, 2000);
  const auto r = synth::simulate_gate_level(m.asic, m.model, v);
  EXPECT_EQ(r.simulator, "icarus");
  expect_equal_to_model(r, v.size());
  EXPECT_TRUE(r.activity.empty());  // not asked for
}

TEST(GateLevel, NarrowCountsTheActivityOfEveryCell) {
  const auto m = map_unit("", "narrow", "narrow_activity");
  const auto v = testing_asic::random_inputs(m.model, 9, 1000);
  synth::GateSimOptions o;
  o.with_activity = true;
  const auto r = synth::simulate_gate_level(m.asic, m.model, v, o);
  expect_equal_to_model(r, v.size());
  EXPECT_EQ(static_cast<long long>(r.activity.size()), m.asic.cells);
  double sum = 0;
  int regs = 0, busy = 0;
  for (const auto& [name, a] : r.activity) {
    EXPECT_GE(a.toggles_per_vector, 0) << name;
    EXPECT_GE(a.duty, 0) << name;
    EXPECT_LE(a.duty, 1) << name;
    sum += a.toggles_per_vector;
    busy += a.toggles_per_vector > 0.01;
    if (name.find("_reg") != std::string::npos) {
      ++regs;
      // A flip-flop takes one value a clock: at most one toggle a vector (+1 for the fill).
      EXPECT_LE(a.toggles_per_vector, 1.0 + 1.0 / static_cast<double>(v.size())) << name;
    }
  }
  EXPECT_EQ(regs, m.asic.registers);
  // Random vectors keep most of the unit switching, far from every net every clock.
  const double mean = sum / static_cast<double>(r.activity.size());
  EXPECT_GT(mean, 0.05);
  EXPECT_LT(mean, 1.0);
  EXPECT_GT(busy, static_cast<int>(r.activity.size()) / 2);
  // The valid bit of every stage stays high from the first vector to the last.
  const auto valid = r.activity.find("u_q/u_out.g_reg.v_q_reg");
  ASSERT_NE(valid, r.activity.end());
  EXPECT_LE(valid->second.toggles_per_vector * static_cast<double>(v.size()), 2.0);
  EXPECT_GT(valid->second.duty, 0.95);
}

// One cell of the norm stage swapped for its complement: the run fails at
// the first vector whose result the change reaches, and every result before
// it is the model's.
TEST(GateLevel, ChangedCellFailsAtTheFirstVectorItChanges) {
  auto m = map_unit("", "narrow", "narrow_changed");
  std::string net = testing_files::file_text(m.asic.netlist);
  const auto norm = net.find("module lobefx_stage_norm");
  ASSERT_NE(norm, std::string::npos);
  const auto cell = net.find("  XOR2X1 ", norm);
  ASSERT_NE(cell, std::string::npos);
  net.replace(cell, 9, "  XNOR2X1 ");
  const std::string changed = m.asic.work_dir + "/asic_net_changed.v";
  std::ofstream(changed) << net;
  m.asic.netlist = changed;
  const auto v = testing_asic::random_inputs(m.model, 3, 800);
  const auto r = synth::simulate_gate_level(m.asic, m.model, v);
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.mismatches, 0u);
  ASSERT_TRUE(r.first.has_value());
  const auto& f = *r.first;
  ASSERT_LT(f.index, v.size());
  const UnitOutput want = m.model.eval(v[f.index].in, v[f.index].material, v[f.index].n);
  EXPECT_EQ(f.model.y, want.y);
  EXPECT_EQ(f.model.out, want.out);
  EXPECT_NE(std::stoll(f.gate_out, nullptr, 16), want.out);
  // Every earlier result is the model's.
  std::ifstream outs(r.work_dir + "/outputs.hex");
  std::string y, out;
  for (std::uint64_t i = 0; i < f.index; ++i) {
    ASSERT_TRUE(outs >> y >> out);
    const UnitOutput e = m.model.eval(v[i].in, v[i].material, v[i].n);
    EXPECT_EQ(std::stoll(y, nullptr, 16), e.y) << i;
    EXPECT_EQ(std::stoll(out, nullptr, 16), e.out) << i;
  }
  const std::string rep = f.report();
  EXPECT_NE(rep.find("MISMATCH at vector " + std::to_string(f.index)), std::string::npos) << rep;
  EXPECT_NE(rep.find("--- model stages"), std::string::npos) << rep;
}

TEST(GateLevel, UnknownSimulatorAndNoVectorsAreErrors) {
  synth::AsicReport r;
  const UnitModel m(rtl_config("narrow"));
  synth::GateSimOptions o;
  o.simulator = "xcelium";
  try {
    synth::simulate_gate_level(r, m, {UnitInput{}}, o);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed icarus | verilator"), std::string::npos) << e.what();
  }
  EXPECT_THROW(synth::simulate_gate_level(r, m, {}, {}), std::invalid_argument);
  // A liberty without a Verilog model of its cells beside it: Icarus cannot run.
  const std::string lib = testing_asic::fresh_dir("lib_alone") + ".lib";
  std::ofstream(lib) << "library (x) { }\n";
  try {
    synth::check_gate_tools({}, lib);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--gate-sim verilator"), std::string::npos) << e.what();
  }
}

// The frame a scene is rendered in, as the unit gets it.
TEST(SphereFrame, EveryEvaluationInRasterOrderWithTheLightsInnermost) {
  const UnitModel m(rtl_config("narrow"));
  const std::size_t M = m.materials().size();
  ASSERT_GT(M, 2u);
  const SphereFrame f(m, 12, 8, 2);
  ASSERT_EQ(f.evaluations(), 12u * 8 * 2);
  // Off the sphere (a corner): the wall faces the viewer, N = V.
  const UnitInput corner = f.at(0);
  EXPECT_EQ(corner.in[0], 0);
  EXPECT_EQ(corner.in[1], 0);
  EXPECT_GT(corner.in[2], 0);
  // The two lights of a pixel differ in H, not in N.
  const UnitInput a = f.at(2 * (4 * 12 + 6)), b = f.at(2 * (4 * 12 + 6) + 1);
  EXPECT_EQ(std::vector<std::int64_t>(a.in.begin(), a.in.begin() + 3), std::vector<std::int64_t>(b.in.begin(), b.in.begin() + 3));
  EXPECT_NE(std::vector<std::int64_t>(a.in.begin() + 3, a.in.end()), std::vector<std::int64_t>(b.in.begin() + 3, b.in.end()));
  // Materials in vertical bands of equal width, left to right, in every row.
  for (std::uint64_t e = 0; e < f.evaluations(); ++e)
    EXPECT_EQ(f.at(e).material, (e / 2 % 12) * M / 12) << e;
  EXPECT_EQ(f.at(2 * 11).material, M - 1);
  EXPECT_THROW(f.at(f.evaluations()), std::out_of_range);
  EXPECT_THROW(SphereFrame(m, 0, 8, 1), std::invalid_argument);
}

TEST(SphereFrame, SampleIsRunsOfNeighboursSpreadOverTheFrame) {
  const UnitModel m(rtl_config("narrow"));
  const SphereFrame f(m, 1920, 1080, 1);
  const auto s = frame_sample(f, 1000);
  ASSERT_EQ(s.size(), 1000u);
  // The first run is the frame's first evaluations, the last ends at its end.
  for (std::uint64_t k = 0; k < kFrameRun; ++k) EXPECT_EQ(s[k].in, f.at(k).in) << k;
  EXPECT_EQ(s.back().in, f.at(f.evaluations() - kFrameRun + (1000 % kFrameRun) - 1).in);
  // A frame smaller than the count: all of it, in order.
  const SphereFrame small(m, 10, 5, 3);
  const auto all = frame_sample(small, 1000);
  ASSERT_EQ(all.size(), small.evaluations());
  for (std::uint64_t e = 0; e < all.size(); ++e) EXPECT_EQ(all[e].in, small.at(e).in);
}

// synth --gate-level on a `lobefx vectors` folder, and the flags' errors
// (before any synthesis).
TEST(GateLevelCli, VectorsFolderEqualsTheModel) {
  const std::string dir = testing_asic::fresh_dir("cli_vectors");
  auto v = testing_cli::run({"vectors", "--config", "narrow", "--count", "400", "--directed", "--out", dir + "/vec"});
  ASSERT_EQ(v.code, 0) << v.err;
  auto r = testing_cli::run({"synth", "--config", "narrow", "--target", "asic-osu018", "--out", dir + "/rtl",
                             "--gate-level", "--vectors-dir", dir + "/vec", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const json vec = json::parse(testing_files::file_text(dir + "/vec/vectors.json"));
  const auto& g = j["gate_level"];
  EXPECT_EQ(g["simulator"], "icarus");
  EXPECT_EQ(g["activity"], "vectors");
  EXPECT_EQ(g["vectors"], vec["count"]);
  EXPECT_EQ(g["mismatches"], 0);
  EXPECT_GT(g["seconds"].get<double>(), 0);
  EXPECT_TRUE(j["power"].is_null());
}

TEST(GateLevelCli, VectorsOfAnotherUnitAreRefusedBeforeSynthesis) {
  const std::string dir = testing_asic::fresh_dir("cli_other");
  ASSERT_EQ(testing_cli::run({"vectors", "--config", "minimal", "--count", "10", "--out", dir + "/vec"}).code, 0);
  auto r = testing_cli::run({"synth", "--config", "narrow", "--target", "asic-osu018", "--out", dir + "/rtl",
                             "--gate-level", "--vectors-dir", dir + "/vec"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("vectors.json: unit_hash"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vectors of another unit"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/rtl/synth")) << "refused before the synthesis";
  // A row out of range names its line, field and the range.
  const std::string narrow_vec = dir + "/nvec";
  ASSERT_EQ(testing_cli::run({"vectors", "--config", "narrow", "--count", "3", "--out", narrow_vec}).code, 0);
  std::istringstream csv(testing_files::file_text(narrow_vec + "/vectors.csv"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);
  lines[2] = "1,99,0,0,0,0,0,0,0,0,0";
  std::ofstream bad(narrow_vec + "/vectors.csv");
  for (const auto& l : lines) bad << l << "\n";
  bad.close();
  r = testing_cli::run({"synth", "--config", "narrow", "--target", "asic-osu018", "--out", dir + "/rtl2",
                        "--gate-level", "--vectors-dir", narrow_vec});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("vectors.csv:3: field nx = '99': allowed a whole number in [-8, 7]"), std::string::npos) << r.err;
}

TEST(GateLevelCli, FlagsThatDoNotGoTogetherAreRefused) {
  const std::string out = testing_asic::fresh_dir("cli_flags");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--target", "asic-osu018", "--vectors", "10"}, "--vectors needs --gate-level or --power"},
      {{"--target", "asic-osu018", "--gate-level", "--vectors", "10", "--vectors-dir", out},
       "--vectors and --vectors-dir: give one"},
      {{"--target", "asic-osu018", "--gate-level", "--frame-sample", "100"},
       "--frame-sample: a --config unit has no scene"},
      {{"--target", "asic-osu018", "--gate-level", "--vectors-seed", "3"}, "--vectors-seed is the seed of --vectors N"},
      {{"--target", "ice40-up5k", "--power"}, "--power does not apply to --target ice40-up5k"},
      {{"--target", "asic-osu018", "--gate-level", "--gate-sim", "xcelium"}, "--gate-sim"},
  };
  for (const auto& [flags, want] : cases) {
    std::vector<std::string> args = {"synth", "--config", "narrow", "--out", out};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto r = testing_cli::run(args);
    EXPECT_NE(r.code, 0) << want;
    EXPECT_NE(r.err.find(want), std::string::npos) << "want '" << want << "' in: " << r.err;
  }
  EXPECT_FALSE(fs::exists(out + "/synth"));
}

// Slow: Verilator's build of a netlist (minutes), and the larger units.
TEST(GateLevelSlow, IcarusAndVerilatorAgreeOnResultsAndActivity) {
  const auto m = map_unit("", "narrow", "narrow_both");
  const auto v = testing_asic::corners_and_random(m.model, 7, 2000);
  synth::GateSimOptions o;
  o.with_activity = true;
  o.cache_dir = testing_asic::fresh_dir("narrow_both_cache");
  const auto ic = synth::simulate_gate_level(m.asic, m.model, v, o);
  o.simulator = "verilator";
  const auto vl = synth::simulate_gate_level(m.asic, m.model, v, o);
  expect_equal_to_model(ic, v.size());
  expect_equal_to_model(vl, v.size());
  EXPECT_FALSE(vl.cached_build);
  ASSERT_EQ(ic.activity.size(), vl.activity.size());
  // Zero delay on both: the same toggles, but for a net's first value (x
  // in Icarus, 0 in Verilator) and the clock's last half period.
  for (const auto& [name, a] : ic.activity) {
    const auto& b = vl.activity.at(name);
    EXPECT_NEAR(a.toggles_per_vector, b.toggles_per_vector, 1.5 / static_cast<double>(v.size())) << name;
    EXPECT_NEAR(a.duty, b.duty, 0.01) << name;
  }
  // Built once: the second run takes it from the cache.
  const auto again = synth::simulate_gate_level(m.asic, m.model, v, o);
  EXPECT_TRUE(again.cached_build);
  expect_equal_to_model(again, v.size());
}

void expect_unit_equal_to_model(const std::string& scene, const std::string& config, const std::string& tag,
                                double clock_mhz, std::uint64_t vectors) {
  const auto m = map_unit(scene, config, tag, clock_mhz);
  std::vector<UnitInput> v;
  if (m.unit.scene) {
    v = frame_sample(SphereFrame(m.model, m.unit.scene->width, m.unit.scene->height, m.unit.scene->lights), vectors);
    for (const auto& c : testing_asic::corners_and_random(m.model, 11, 0)) v.push_back(c);
  } else {
    v = testing_asic::corners_and_random(m.model, 11, vectors);
  }
  const auto r = synth::simulate_gate_level(m.asic, m.model, v);
  expect_equal_to_model(r, v.size());
  EXPECT_EQ(m.asic.latency_cycles, m.model.shape().latency);
}

TEST(GateLevelSlow, MinimalEqualsTheModel) { expect_unit_equal_to_model("", "minimal", "minimal", 0, 2000); }
TEST(GateLevelSlow, DefaultUnitEqualsTheModel) { expect_unit_equal_to_model("", "default", "default", 0, 500); }
TEST(GateLevelSlow, NarrowPipelinedTo250MhzEqualsTheModel) {
  expect_unit_equal_to_model("", "narrow", "narrow_250", 250, 3000);
}
TEST(GateLevelSlow, GlossySceneFrameEqualsTheModel) {
  expect_unit_equal_to_model(LOBEFX_SCENE_DIR "/glossy.toml", "", "glossy", 0, 2000);
}
TEST(GateLevelSlow, GlossyScenePipelinedTo200MhzEqualsTheModel) {
  expect_unit_equal_to_model(LOBEFX_SCENE_DIR "/glossy.toml", "", "glossy_200", 200, 1000);
}

}  // namespace
}  // namespace lobefx
