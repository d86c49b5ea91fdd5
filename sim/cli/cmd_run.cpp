// lobefx run [SCENE | ASSET] [--out DIR]: the main job. Plan the unit for the scene,
// measure its quantization error, its error against run time next to the
// double models and the table peer, its stability on stiff cases and its
// cost, print a one-screen summary and write the report directory. The
// steps are in run_steps.hpp, what they find in run_report.hpp.
//
// The reports are written into a fresh directory beside DIR and published
// with a rename only when every step succeeded, so DIR always holds one
// whole run (report_dir.hpp). A failed run (an error, the RTL disagreeing
// with the model, or SIGINT or SIGTERM) leaves DIR as it was and keeps what it wrote in
// DIR.failed/, the error in DIR.failed/error.txt.
#include <memory>
#include <ostream>

#include "context.hpp"
#include "flag_checks.hpp"
#include "import_scene.hpp"
#include "report_dir.hpp"
#include "run_steps.hpp"
#include "sigint.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {
namespace {

// A message that starts with the scene's file name does not get it twice.
std::string without_prefix(std::string msg, const std::string& file) {
  if (msg.rfind(file + ": ", 0) == 0) msg.erase(0, file.size() + 2);
  return msg;
}

void run_job(Context& ctx, const RunArgs& a) {
  auto& log = ctx.err;
  Scene scene;
  try {
    if (a.scene.empty()) {
      scene = default_scene();
    } else if (is_asset_file(a.scene)) {  // lobefx run ASSET: its import, not written
      std::vector<std::string> warnings;
      scene = scene_of_asset(a.scene, warnings);
      for (const auto& w : warnings) log << "lobefx run: warning: " << a.scene << ": " << w << "\n";
    } else {
      scene = load_scene(a.scene);
    }
    apply_pipeline_flags(scene, {a.clock_mhz, a.target});
  } catch (const std::exception& e) {  // the message names the file
    log << "lobefx run: " << e.what() << "\n";
    ctx.exit_code = 1;
    return;
  }
  std::unique_ptr<ReportDir> rd;
  try {
    rd = std::make_unique<ReportDir>(a.out);
  } catch (const std::exception& e) {  // nothing written yet, nothing to keep
    log << "lobefx run: " << scene.file << ": " << e.what() << "\n";
    ctx.exit_code = 1;
    return;
  }

  const SigintGuard sigint;
  Steps steps(log);
  const StepContext sc{a, rd->tmp(), rd->shown(), rd->failed_shown(), log,
                       [&log](const cosim::Progress& p) { log << "lobefx run:       " << p.line() << "\n"; }};
  std::string screen;
  std::string error;  // a failed run's message, "" for a good one
  int code = 0;
  try {
    const RunReport report = run_steps(sc, scene, steps);
    screen = a.json ? to_json(report).dump(2) + "\n" : to_screen(report);
    Steps::poll();  // SIGINT after the last step still stops the run
    if (const std::string f = report.failure(); !f.empty()) error = f, code = 1;
  } catch (const Cancelled&) {
    error = steps.label() + ": interrupted (" + interrupt_name() + ")";
    code = interrupt_exit_code();
  } catch (const std::exception& e) {
    error = steps.label() + ": " + rd->with_tmp_as(without_prefix(e.what(), scene.file), rd->failed_shown());
    code = 1;
  }

  if (error.empty()) {
    try {
      rd->publish();
    } catch (const std::exception& e) {
      rd->leave();
      log << "lobefx run: " << scene.file << ": publishing the reports: " << e.what()
          << "\nlobefx run: they are in " << rd->tmp().string() << "/\n";
      ctx.exit_code = 1;
      return;
    }
    ctx.out << screen;
    return;
  }
  // The RTL disagreeing with the model still shows its screen (pointing at DIR.failed/).
  ctx.out << screen;
  log << "lobefx run: " << scene.file << ": " << error << "\n";
  try {
    rd->keep_failed("lobefx run: " + scene.file + ": " + error);
    log << "lobefx run: the reports of this run are in " << rd->failed_shown()
        << "/ (the error in error.txt); " << rd->shown() << (rd->existed() ? "/ is unchanged\n" : "/ was not created\n");
  } catch (const std::exception& e) {
    rd->leave();
    log << "lobefx run: cannot keep the reports of this run in " << rd->failed_shown() << "/ ("
        << e.what() << "); they are in " << rd->tmp().string() << "/\n";
  }
  ctx.exit_code = code;
}

}  // namespace

void register_run(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("run", "The main job: plan, measure, cost, report");
  auto args = std::make_shared<RunArgs>();
  add_path(cmd, "scene", args->scene,
           "scene file (TOML), or a 3D asset (glTF, OBJ ...: its import, run without writing it); the built-in "
           "scene if omitted",
           "a scene file (TOML) or an asset; leave the argument out for the built-in scene");
  add_path(cmd, "--out", args->out, "report directory (created)", "a directory path");
  add_whole(cmd, "--samples", args->samples, "samples per material in the width search",
            FlagLimits::kPlanSamplesMin, FlagLimits::kPlanSamplesMax);
  add_whole(cmd, "--cosim-vectors", args->cosim_vectors,
            "random vectors for the co-simulation (after the directed ones); the default takes about a second "
            "on one core",
            std::uint64_t{1}, FlagLimits::kRunCosimVectorsMax)
      ->capture_default_str();
  add_path(cmd, "--cache-dir", args->cache_dir,
           "where units verilated at run time are kept (default $LOBEFX_CACHE_DIR or the build tree's vl_cache)",
           "a directory (leave the flag out for the default)");
  cmd->add_flag("!--no-synth", args->synth, "skip synthesis (Yosys, nextpnr-ice40)");
  add_real(cmd, "--clock-mhz", args->clock_mhz,
           "pipeline the unit to this clock; the hardware times at it or at the measured fmax, whichever is lower "
           "(default: the scene's clock_mhz, else the fmax: OpenSTA's, nextpnr-ice40's, or the delay model's)",
           SceneLimits::kClockMhzMin, SceneLimits::kClockMhzMax);
  add_choice(cmd, "--target", args->target,
             "the target to pipeline for and time on: asic-osu018 | asic-osu035 | asic-osu050 (OpenSTA in the "
             "synthesis step) | ice40-up5k (default: the scene's, else the asic-osu018 model without its flow)",
             std::vector<std::string>(std::begin(SceneLimits::kTargets), std::end(SceneLimits::kTargets)));
  cmd->add_flag("--coverage", args->coverage,
                "co-simulate on the unit verilated with Verilator's coverage (slower) and write the coverage "
                "report into DIR/coverage/");
  cmd->add_flag("--json", args->json, "print the summary as JSON");
  cmd->callback([&ctx, args] {
    try {
      run_job(ctx, *args);
    } catch (const std::exception& e) {  // bad scene, unplannable scene, unwritable report
      ctx.err << "lobefx run: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
