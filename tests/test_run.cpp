// The main job on the built-in scene writes every report file; error against
// run time covers every evaluator. A failed or interrupted run leaves the
// report directory as it was.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_runner.hpp"
#include "domain.hpp"
#include "error_runtime.hpp"
#include "hardware_front.hpp"
#include "normalisation.hpp"
#include "sphere_render.hpp"
#include "unit_model.hpp"
#include "file_text.hpp"

extern char** environ;

namespace lobefx {
namespace {

using testing_files::file_text;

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
  // peers, the plan's own unit and its RTL, the scene planned as a Blinn unit,
  // at the minimax scale and as a lut unit.
  EXPECT_EQ(rows.size(), p.materials.size() * (4 + 4 + 2 + 2 + 3));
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
      // n = 0 would make the lobe 1 everywhere; the Blinn unit's lobe is
      // Blinn's, the minimax unit's within F(a)'s distance of it.
      const bool blinn = r.variant.ends_with(" blinn"), minimax = r.variant.ends_with(" minimax");
      if (blinn) {
        EXPECT_LT(r.max_err_blinn, 1e-3) << r.variant;
      } else if (minimax) {
        EXPECT_LT(r.max_err_blinn, 0.2) << r.variant;
      } else {
        EXPECT_LT(r.max_err_fmod, 1e-3) << r.variant;
      }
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

// A material without normalisation has coef 1 in every unit error against
// run time builds, whatever its exact coef: chrome-trim's (n = 2000, k = 4) is
// past the plan's coef range. At the plan's own input width and mode, a
// variant row is the plan's unit bit for bit, per-pixel n included.
TEST(ErrorRuntime, VariantsKeepThePlansMaterials) {
  for (const char* scene : {"mixed", "glossmap-mixed"}) {
    const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + scene + ".toml"), {300, 1});
    if (std::string(scene) == "mixed") {
      ASSERT_EQ(p.materials[3].name, "chrome-trim");
      ASSERT_FALSE(p.materials[3].normalise);
      ASSERT_GE(coef(2000, 4), std::ldexp(1.0, p.cfg.coef_int));  // so that the check means something
    }
    ErrorRuntimeOptions opt;
    opt.samples = 300;
    opt.timing_evals = 300;
    opt.input_bits = {p.cfg.input_bits};
    std::vector<ErrorRuntimeRow> rows;
    ASSERT_NO_THROW(rows = error_runtime(p, opt)) << scene;
    const std::string same = std::string(name(p.cfg.mode)) + " B=" + std::to_string(p.cfg.input_bits);
    for (const auto& m : p.materials) {
      const ErrorRuntimeRow *variant = nullptr, *plan = nullptr;
      for (const auto& r : rows)
        if (r.material == m.name && r.evaluator == "fixed") {
          if (r.variant == same) variant = &r;
          if (r.variant == "plan " + same) plan = &r;
        }
      ASSERT_TRUE(variant && plan) << scene << " " << m.name;
      EXPECT_EQ(variant->max_err_fmod, plan->max_err_fmod) << scene << " " << m.name;
      EXPECT_EQ(variant->max_err_blinn, plan->max_err_blinn) << scene << " " << m.name;
    }
  }
}

TEST(ErrorRuntime, AFailureNamesItsMaterial) {
  Plan p = derive_plan(default_scene(), {300, 1});
  p.materials[1].n = 10 * p.cfg.n_max;  // no unit of this plan takes it
  ErrorRuntimeOptions opt;
  opt.samples = 100;
  opt.timing_evals = 100;
  try {
    error_runtime(p, opt);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()).rfind("material 'satin': ", 0), 0u) << e.what();
  }
}

// At the plan's own fmax the built-in scene's Blinn re-plan (a lower fmax)
// cannot keep up: its row, like every hardware row, runs at its own fmax
// where that is below the clock, says so in hw_clock, and its hw_ns and
// frame time are the recommendation's candidate's.
TEST(ErrorRuntime, AUnitBelowTheClockRunsAtItsOwnFmax) {
  const Plan p = derive_plan(default_scene(), {300, 1});
  ErrorRuntimeOptions opt;
  opt.samples = 300;
  opt.timing_evals = 300;
  opt.input_bits = {12, 24};
  opt.clock_mhz = p.timing.fmax_mhz;
  opt.clock_from = "the plan's fmax";
  opt.frame_evaluations = static_cast<long long>(p.scene.width) * p.scene.height * p.scene.lights;
  opt.latency_cycles = p.cost.latency_cycles;
  const auto rows = error_runtime(p, opt);
  CandidateOptions co;
  co.samples = opt.samples;
  co.clock_mhz = opt.clock_mhz;
  const auto cands = unit_candidates(p, co);
  const auto cand = [&](const std::string& unit) -> const UnitCandidate& {
    const auto it = std::find_if(cands.begin(), cands.end(), [&](const UnitCandidate& c) { return c.unit == unit; });
    EXPECT_NE(it, cands.end()) << unit;
    return it != cands.end() ? *it : cands.front();
  };
  ASSERT_LT(cand("Blinn").fmax_mhz, opt.clock_mhz);  // so that the check means something
  const Replanned lr = replan_kind(p, Lobe::lut);
  ASSERT_TRUE(lr.plan) << lr.why;
  const std::string lut_row =
      "plan " + std::string(name(lr.plan->cfg.mode)) + " B=" + std::to_string(lr.plan->cfg.input_bits) + " lut";
  int hw = 0, own = 0, blinn = 0, lut = 0;
  for (const auto& r : rows) {
    if (r.cycles_per_eval <= 0) continue;
    ++hw;
    ASSERT_GT(r.fmax_mhz, 0) << r.variant;
    const bool slower = r.fmax_mhz < opt.clock_mhz;
    own += slower;
    EXPECT_DOUBLE_EQ(r.hw_ns, 1e3 / std::min(opt.clock_mhz, r.fmax_mhz)) << r.variant;
    if (slower) {
      EXPECT_NE(r.hw_clock.find("its own fmax (" + r.area_from), std::string::npos) << r.hw_clock;
      EXPECT_NE(r.hw_clock.find(opt.clock_from), std::string::npos) << r.hw_clock;
    } else {
      EXPECT_EQ(r.hw_clock, opt.clock_from) << r.variant;
    }
    // The rows of whole units are the candidates' figures.
    const std::string plan_row = "plan " + std::string(name(p.cfg.mode)) + " B=" + std::to_string(p.cfg.input_bits);
    for (auto [variant, unit] : {std::pair{plan_row, "F_mod a=0.95"}, std::pair{plan_row + " blinn", "Blinn"},
                                 std::pair{plan_row + " minimax", "F(a) minimax"}, std::pair{lut_row, "lut unit"}})
      if (r.evaluator == "fixed" && r.variant == variant) {
        const UnitCandidate& c = cand(unit);
        EXPECT_DOUBLE_EQ(r.fmax_mhz, c.fmax_mhz) << unit;
        EXPECT_DOUBLE_EQ(r.hw_ns, 1e3 / c.clock_mhz) << unit;
        EXPECT_DOUBLE_EQ(r.hw_frame_ms, c.frame_ms) << unit;
        blinn += std::string(unit) == "Blinn";
        lut += std::string(unit) == "lut unit";
      }
  }
  EXPECT_EQ(lut, static_cast<int>(p.materials.size()));
  EXPECT_GT(hw, 0);
  EXPECT_GE(own, static_cast<int>(p.materials.size()));  // the Blinn rows at least
  EXPECT_EQ(blinn, static_cast<int>(p.materials.size()));
}

TEST(CliRun, BuiltInSceneWritesEveryReport) {
  const fs::path dir = fs::temp_directory_path() / "lobefx_test_run";
  fs::remove_all(dir);
  const auto r = testing_cli::run(
      {"run", "--out", dir.string(), "--samples", "300", "--cosim-vectors", "2000", "--json"});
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
  EXPECT_FALSE(j.contains("coverage"));  // only with --coverage
  EXPECT_FALSE(fs::exists(dir / "coverage"));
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
  // gnuplot drew the plot (bootstrap installs it): summary.json names it and it is a PNG.
  ASSERT_EQ(j["plot"], (dir / "error_runtime.png").string());
  {
    std::ifstream png(dir / "error_runtime.png", std::ios::binary);
    char sig[8] = {};
    png.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG");
    EXPECT_GT(fs::file_size(dir / "error_runtime.png"), 2000u);
  }
  // And the hardware fronts beside it: error against area, against frame time.
  ASSERT_EQ(j["plots_front"].size(), 2u);
  for (const char* f : {"error_area.png", "error_frame.png"}) {
    std::ifstream png(dir / f, std::ios::binary);
    char sig[8] = {};
    png.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << f;
    EXPECT_GT(fs::file_size(dir / f), 2000u) << f;
  }
  // The recommendation ends the run: the built-in scene has no budget, so the front.
  ASSERT_TRUE(j.contains("recommendation"));
  EXPECT_TRUE(j["recommendation"]["meets"].is_null());
  EXPECT_FALSE(j["recommendation"]["front"].empty());
  EXPECT_EQ(j["recommendation"]["unit"], j["recommendation"]["front"][0]);
  // Synthesis of the co-simulated RTL agrees with the cost model.
  ASSERT_TRUE(j.contains("synth"));
  EXPECT_TRUE(j["synth"]["multiplier_widths_match"].get<bool>());
  EXPECT_TRUE(j["synth"]["table_bits_match"].get<bool>());
  EXPECT_TRUE(j["synth"]["register_bits_match"].get<bool>());
  EXPECT_GT(j["synth"]["ice40"]["lut4"], 0);
  // The unit does not fit an iCE40UP5K and no standard-cell target is named:
  // the clock is the delay model's fmax of the natural depth, an estimate.
  const double mhz = j["clock"]["mhz"].get<double>();
  EXPECT_EQ(mhz, j["hardware"]["model"]["fmax_mhz"].get<double>());
  EXPECT_TRUE(j["clock"]["estimated"].get<bool>());
  EXPECT_GT(mhz, 40.0);
  EXPECT_DOUBLE_EQ(j["clock"]["ns_per_evaluation"].get<double>(), 1e3 / mhz);
  EXPECT_TRUE(j["hardware"]["pipeline"].is_null());
  // The RTL's rows in error against run time, at the clock.
  std::ifstream ej(dir / "error_runtime.json");
  const auto rows = nlohmann::json::parse(ej);
  int rtl = 0;
  for (const auto& row : rows) {
    if (row["evaluator"] == "rtl") ++rtl;
    // A row whose unit closes timing below the clock runs at its own fmax.
    const double row_mhz = std::min(mhz, row["fmax_mhz"].get<double>());
    EXPECT_DOUBLE_EQ(row["hw_ns"].get<double>(), row["cycles_per_eval"].get<double>() > 0 ? 1e3 / row_mhz : 0.0);
    if (row["cycles_per_eval"].get<double>() > 0) {
      EXPECT_NEAR(row["hw_frame_ms"].get<double>(), 1920.0 * 1080 / (row_mhz * 1e3), 1e-3);
    }
  }
  EXPECT_EQ(rtl, 2);  // one per material
  const auto bad = testing_cli::run({"run", "/nonexistent.toml", "--out", dir.string()});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("/nonexistent.toml"), std::string::npos);
  fs::remove_all(dir);
}

// Every regular file under dir by its path relative to dir, with a checksum
// of its contents (FNV-1a, 64 bits).
std::map<std::string, std::uint64_t> snapshot(const fs::path& dir) {
  std::map<std::string, std::uint64_t> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      std::ifstream f(e.path(), std::ios::binary);
      std::uint64_t h = 14695981039346656037ull;
      for (char c; f.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
      files[fs::relative(e.path(), dir).string()] = h;
    }
  return files;
}

// The built-in scene with another frame (the same unit: a frame does not change the plan).
fs::path scene_with_frame(const fs::path& dir, const std::string& file, int width, int height, int lights) {
  std::string t(default_scene_text());
  auto set = [&t](const std::string& from, const std::string& to) {
    const auto at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
  };
  set("width = 1920", "width = " + std::to_string(width));
  set("height = 1080", "height = " + std::to_string(height));
  set("lights = 1", "lights = " + std::to_string(lights));
  const fs::path p = dir / file;
  std::ofstream(p) << t;
  return p;
}

std::vector<std::string> run_args(const fs::path& scene, const fs::path& out) {
  return {"run", scene.string(), "--out", out.string(), "--no-synth", "--samples", "300",
          "--cosim-vectors", "500"};
}

// Names in dir other than the given ones (left-overs such as DIR.tmp-*).
std::vector<std::string> others(const fs::path& dir, const std::set<std::string>& expected) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir))
    if (!expected.count(e.path().filename().string())) v.push_back(e.path().filename().string());
  return v;
}

// Without synthesis the hardware times come from the delay model's fmax,
// marked as an estimate, per evaluation and per frame.
TEST(CliRun, NoSynthTimesTheHardwareWithTheModelsEstimate) {
  const fs::path root = fs::temp_directory_path() / "lobefx_test_run_model_clock";
  fs::remove_all(root);
  fs::create_directories(root);
  auto a = run_args(scene_with_frame(root, "small.toml", 64, 32, 2), root / "out");
  a.push_back("--json");
  const auto r = testing_cli::run(a);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["clock"]["estimated"].get<bool>());
  const double mhz = j["clock"]["mhz"].get<double>();
  EXPECT_EQ(mhz, j["hardware"]["model"]["fmax_mhz"].get<double>());
  EXPECT_GT(mhz, 20.0);
  EXPECT_TRUE(j["hardware"]["model"]["estimated"].get<bool>());
  EXPECT_GT(j["hardware"]["model"]["area_um2"].get<double>(), 1e5);
  std::ifstream ej(root / "out" / "error_runtime.json");
  const auto rows = nlohmann::json::parse(ej);
  int hw = 0;
  for (const auto& row : rows)
    if (row["cycles_per_eval"].get<double>() > 0) {
      ++hw;
      // The clock, or the row's own fmax where that is lower; the plan's own
      // rows at the plan's latency, the others at their own pipeline's.
      const double row_mhz = std::min(mhz, row["fmax_mhz"].get<double>());
      const std::string v = row["variant"];
      const bool plans_own = row["evaluator"] == "rtl" || (v.starts_with("plan ") && !v.ends_with(" blinn") &&
                                                            !v.ends_with(" minimax") && !v.ends_with(" a=0.95") &&
                                                            !v.ends_with(" lut"));
      EXPECT_DOUBLE_EQ(row["hw_ns"].get<double>(), 1e3 / row_mhz) << v;
      const double frame = 64.0 * 32 * 2 / (row_mhz * 1e3);
      if (plans_own) {
        EXPECT_NEAR(row["hw_frame_ms"].get<double>(), frame + j["cost"]["latency_cycles"].get<double>() / (row_mhz * 1e3),
                    1e-9) << v;
      } else {
        EXPECT_TRUE(row["hw_frame_ms"].get<double>() > frame && row["hw_frame_ms"].get<double>() < frame + 64 / (row_mhz * 1e3))
            << v << " " << row["hw_frame_ms"];
      }
      EXPECT_NE(row["hw_clock"].get<std::string>().find("estimated"), std::string::npos);
      // No flow ran: every area is the model's, or the peer's from its table bits.
      EXPECT_GT(row["area_um2"].get<double>(), 0) << row["variant"];
      EXPECT_GT(row["fmax_mhz"].get<double>(), 0) << row["variant"];
      EXPECT_EQ(row["area_from"], row["evaluator"] == "lut" ? "table-bits" : "model") << row["variant"];
      if (row["evaluator"] == "rtl") {
        EXPECT_EQ(row["area_um2"], j["hardware"]["model"]["area_um2"]);
      }
    }
  EXPECT_GT(hw, 0);
  EXPECT_FALSE(j["recommendation"]["unit"].get<std::string>().empty());
  // No asset: the sphere's frame, and the image figures of spheres.png's panels.
  EXPECT_EQ(j["frame"]["source"], "sphere");
  EXPECT_EQ(j["frame"]["evaluations"], 64 * 32 * 2);
  EXPECT_EQ(j["image"]["picture"], "spheres.png");
  EXPECT_LE(j["image"]["vs_lobe_double"]["max_lsb"].get<int>(), 1);
  EXPECT_FALSE(fs::exists(root / "out" / "frame.png"));
  fs::remove_all(root);
}

// A run that fails after writing its first reports (its unit cannot be
// verilated: the cache directory is a file) leaves DIR as it was and its own
// reports, with the error, in DIR.failed; DIR a file, or a directory of
// something else, is refused before anything is written.
TEST(CliRun, FailedRunLeavesTheReportUntouched) {
  const fs::path root = fs::temp_directory_path() / "lobefx_test_run_failed";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path dir = root / "rep", failed = root / "rep.failed", blocker = root / "not-a-dir";
  std::ofstream(blocker) << "a file\n";
  const fs::path small = scene_with_frame(root, "small.toml", 32, 16, 1);
  const std::string mixed = std::string(LOBEFX_SCENE_DIR) + "/mixed.toml";
  const std::string glossy = std::string(LOBEFX_SCENE_DIR) + "/glossy.toml";
  auto failing = [&](const std::string& scene) {
    auto a = run_args(scene, dir);
    a.insert(a.end(), {"--cache-dir", blocker.string()});
    return testing_cli::run(a);
  };

  // Into a DIR that does not exist yet: it still does not.
  const auto r0 = failing(mixed);
  EXPECT_EQ(r0.code, 1);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(fs::exists(failed / "plan.json"));
  EXPECT_NE(file_text(failed / "error.txt").find(mixed + ": step 3 (co-simulation): "), std::string::npos)
      << file_text(failed / "error.txt");

  const auto good = testing_cli::run(run_args(small, dir));
  ASSERT_EQ(good.code, 0) << good.err;
  const auto before = snapshot(dir);
  EXPECT_TRUE(before.count("summary.json"));
  EXPECT_TRUE(before.count("plan.json"));

  // Another scene fails into the same DIR: DIR is the good run's, file for
  // file; DIR.failed is this run's (the one before replaced).
  const auto r2 = failing(glossy);
  EXPECT_EQ(r2.code, 1);
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_NE(r2.err.find("lobefx run: " + glossy + ": step 3 (co-simulation): "), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find(dir.string() + "/ is unchanged"), std::string::npos) << r2.err;
  std::ifstream pj(failed / "plan.json");
  EXPECT_EQ(nlohmann::json::parse(pj)["scene"], glossy);
  EXPECT_NE(file_text(failed / "error.txt").find(glossy + ": step 3 (co-simulation): "), std::string::npos);
  EXPECT_EQ(others(root, {"rep", "rep.failed", "not-a-dir", "small.toml"}), std::vector<std::string>{});

  // DIR a file; DIR a directory of other things: refused, untouched.
  const auto file = testing_cli::run(run_args(small, blocker));
  EXPECT_EQ(file.code, 1);
  EXPECT_NE(file.err.find("exists and is not a directory"), std::string::npos) << file.err;
  EXPECT_EQ(file_text(blocker), "a file\n");
  fs::create_directories(root / "mine");
  std::ofstream(root / "mine" / "notes.txt") << "mine\n";
  const auto foreign = testing_cli::run(run_args(small, root / "mine"));
  EXPECT_EQ(foreign.code, 1);
  EXPECT_NE(foreign.err.find("holds notes.txt"), std::string::npos) << foreign.err;
  EXPECT_EQ(file_text(root / "mine" / "notes.txt"), "mine\n");
  EXPECT_EQ(others(root, {"rep", "rep.failed", "not-a-dir", "small.toml", "mine"}), std::vector<std::string>{});
  fs::remove_all(root);
}

// The built lobefx as a process, its standard error on a pipe.
struct Child {
  pid_t pid = -1;
  int err = -1;
  std::string log;
  // Reads what is there within ms milliseconds; false at end of file.
  bool read_some(int ms) {
    pollfd p{err, POLLIN, 0};
    if (poll(&p, 1, ms) <= 0) return true;
    char b[4096];
    const ssize_t n = ::read(err, b, sizeof b);
    if (n <= 0) return false;
    log.append(b, static_cast<std::size_t>(n));
    return true;
  }
};

Child spawn_lobefx(const std::vector<std::string>& args) {
  Child c;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  // SIGINT as a terminal would deliver it, even if this test runs with it ignored.
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  sigset_t def, none;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&at, &def);
  posix_spawnattr_setsigmask(&at, &none);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::vector<std::string> all{LOBEFX_BIN};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, LOBEFX_BIN, &fa, &at, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  ::close(fds[1]);
  c.err = fds[0];
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + LOBEFX_BIN);
  return c;
}

// SIGINT in the middle of a run (its frame on the RTL, a frame so large that
// it would take hours): the run stops, exits 130, and DIR is as it was.
TEST(CliRun, SigintLeavesTheReportUntouched) {
  using clock = std::chrono::steady_clock;
  const fs::path root = fs::temp_directory_path() / "lobefx_test_run_sigint";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path dir = root / "rep", failed = root / "rep.failed";
  const auto good = testing_cli::run(run_args(scene_with_frame(root, "small.toml", 32, 16, 1), dir));
  ASSERT_EQ(good.code, 0) << good.err;
  const auto before = snapshot(dir);

  Child c = spawn_lobefx(run_args(scene_with_frame(root, "huge.toml", 16384, 16384, 64), dir));
  // Until it has started its frame (a cold cache verilates the unit first).
  for (const auto t0 = clock::now(); c.log.find("[4/8]") == std::string::npos;) {
    if (!c.read_some(200) || clock::now() - t0 > std::chrono::minutes(10)) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      FAIL() << "the run did not reach its frame:\n" << c.log;
    }
  }
  ASSERT_EQ(kill(c.pid, SIGINT), 0);
  int status = 0;
  for (const auto t0 = clock::now(); waitpid(c.pid, &status, WNOHANG) == 0;) {
    c.read_some(100);
    if (clock::now() - t0 > std::chrono::minutes(2)) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      FAIL() << "the run did not stop on SIGINT:\n" << c.log;
    }
  }
  while (c.read_some(100)) {
  }
  ::close(c.err);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << c.log;
  EXPECT_EQ(WEXITSTATUS(status), 130) << c.log;
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_NE(c.log.find("step 4 (the frame on the RTL): interrupted (SIGINT)"), std::string::npos) << c.log;
  EXPECT_NE(file_text(failed / "error.txt").find("step 4 (the frame on the RTL): interrupted (SIGINT)"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(failed / "plan.json"));
  EXPECT_EQ(others(root, {"rep", "rep.failed", "small.toml", "huge.toml"}), std::vector<std::string>{});
  fs::remove_all(root);
}

}  // namespace
}  // namespace lobefx
