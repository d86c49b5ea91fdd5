// The main job on the built-in scene writes every report file; error against
// run time covers every evaluator.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "domain.hpp"
#include "error_runtime.hpp"
#include "sphere_render.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

TEST(ErrorRuntime, EveryEvaluatorAndAParetoFront) {
  const Plan p = derive_plan(default_scene(), {300, 1});
  ErrorRuntimeOptions opt;
  opt.samples = 500;
  opt.timing_evals = 2000;
  opt.input_bits = {12, 20};
  opt.rtl_ns_per_eval = 123;
  opt.clock_mhz = 50;
  const auto rows = error_runtime(p, opt);
  // Per material: 4 double models, 2 widths x 2 modes of the unit, 2 table
  // peers, the plan's own unit and its RTL.
  EXPECT_EQ(rows.size(), p.materials.size() * (4 + 4 + 2 + 2));
  for (const auto& r : rows) {
    EXPECT_GT(r.cpu_ns, 0) << r.evaluator;
    if (r.evaluator == "blinn") {
      EXPECT_EQ(r.max_err_blinn, 0);
    } else if (r.evaluator == "F_mod") {
      EXPECT_EQ(r.max_err_fmod, 0);
    } else if (r.evaluator == "fixed" && r.variant == "chord B=20") {
      EXPECT_LT(r.max_err_fmod, 1e-4);
    }
    // Hardware rows at 50 MHz, one result per cycle: 20 ns.
    EXPECT_EQ(r.hw_ns, r.cycles_per_eval > 0 ? 20.0 : 0.0) << r.evaluator;
  }
  // The RTL row carries the plan's unit's errors and the caller's timing.
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].evaluator == "rtl") {
      ASSERT_GT(i, 0u);
      EXPECT_EQ(rows[i - 1].variant.rfind("plan ", 0), 0u);
      EXPECT_EQ(rows[i].max_err_blinn, rows[i - 1].max_err_blinn);
      EXPECT_EQ(rows[i].cpu_ns, 123);
    }
  EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.pareto; }));
}

// A gloss map: the plan's row, its samples for the RTL and the picture all
// drive the unit's n input with the n the material is reported at.
TEST(ErrorRuntime, PerPixelRowsUseTheirN) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap.toml"), {300, 1});
  const UnitModel planned(p.cfg);
  ErrorRuntimeOptions opt;
  opt.samples = 400;
  opt.timing_evals = 1000;
  opt.input_bits = {20};
  bool seen = false;
  for (const auto& r : error_runtime(p, opt))
    if (r.evaluator == "fixed" && r.variant.rfind("plan ", 0) == 0) {
      EXPECT_LT(r.max_err_fmod, 1e-3);  // n = 0 would make the lobe 1 everywhere
      seen = true;
    }
  EXPECT_TRUE(seen);
  const auto samples = error_runtime_samples(p, planned, opt);
  ASSERT_EQ(samples.size(), 400u);
  for (const auto& s : samples) EXPECT_EQ(s.n_code, 512);
  const RenderedSpheres pic = render_spheres(planned, sphere_materials(p), 64);
  ASSERT_EQ(pic.stats.size(), 1u);
  EXPECT_LT(pic.stats[0].fixed_max_ulp, 2);
}

TEST(CliRun, BuiltInSceneWritesEveryReport) {
  const fs::path dir = fs::temp_directory_path() / "lobefx_test_run";
  fs::remove_all(dir);
  const auto r = testing_cli::run(
      {"run", "--out", dir.string(), "--samples", "300", "--cosim-vectors", "2000", "--clock-mhz", "250", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"plan.json", "config.txt", "quant.csv", "error_runtime.csv", "error_runtime.json", "error_runtime.gp",
                        "stability.csv", "spheres.png", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 10u) << f;
  }
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stability"]["unexplained"], 0);
  EXPECT_EQ(j["materials"].size(), 2u);
  EXPECT_EQ(j["cosim"]["mismatches"], 0);
  EXPECT_GT(j["cosim"]["vectors"], 2000);  // the directed corners, then 2000 random
  EXPECT_EQ(j["cosim"]["config"], "scene");  // the scene's own unit, verilated at run time
  // The frame (1920 x 1080, one light) on the RTL: Verilator's cycles equal the estimate.
  EXPECT_TRUE(j["cost"]["frame_cycles_match"].get<bool>());
  ASSERT_EQ(j["cost"]["frame_on_rtl"].size(), 2u);
  for (const auto& f : j["cost"]["frame_on_rtl"]) {
    EXPECT_EQ(f["evaluations"], 1920 * 1080);
    EXPECT_EQ(f["cycles_estimated"], f["cycles_verilator"]);
  }
  EXPECT_EQ(j["cost"]["frame_on_rtl"][0]["cycles_verilator"], j["cost"]["frame_cycles_no_stall"]);
  EXPECT_GT(j["cost"]["frame_on_rtl"][1]["refused_cycles"], 0);
  EXPECT_NE(r.err.find("[8/8]"), std::string::npos);  // progress shown
  // Synthesis of the co-simulated RTL agrees with the cost model.
  ASSERT_TRUE(j.contains("synth"));
  EXPECT_TRUE(j["synth"]["multiplier_widths_match"].get<bool>());
  EXPECT_TRUE(j["synth"]["table_bits_match"].get<bool>());
  EXPECT_TRUE(j["synth"]["register_bits_match"].get<bool>());
  EXPECT_GT(j["synth"]["ice40"]["lut4"], 0);
  EXPECT_EQ(j["clock"]["mhz"], 250);
  EXPECT_DOUBLE_EQ(j["clock"]["ns_per_evaluation"].get<double>(), 4.0);
  // The RTL's rows in error against run time, at the clock.
  std::ifstream ej(dir / "error_runtime.json");
  const auto rows = nlohmann::json::parse(ej);
  int rtl = 0;
  for (const auto& row : rows) {
    if (row["evaluator"] == "rtl") ++rtl;
    EXPECT_EQ(row["hw_ns"].get<double>(), row["cycles_per_eval"].get<double>() > 0 ? 4.0 : 0.0);
  }
  EXPECT_EQ(rtl, 2);  // one per material
  const auto bad = testing_cli::run({"run", "/nonexistent.toml", "--out", dir.string()});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("/nonexistent.toml"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lobefx
