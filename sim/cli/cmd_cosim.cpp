// lobefx cosim: the verilated RTL against the C++ golden model, bit for bit
// (sim/cosim/cosim.hpp). --config names a configuration, --scene SCENE the
// unit planned for a scene; either is verilated at run time into a cached
// build directory on first use (sim/cosim/runtime_verilate.hpp). Prints vectors, mismatches, lost, extra,
// latency_cycles, cycles, throughput (results per cycle) and
// vectors_per_second; --json gives the same keys. Exit code 1 when the RTL
// and the model disagree (the first mismatch's report goes to stderr), or
// when a --trace / --mismatch-trace file cannot be created (before the run).
// A run longer than a few seconds prints its progress on stderr.
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "cosim_json.hpp"
#include "cosim.hpp"
#include "flag_checks.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cli {

void register_cosim(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("cosim", "co-simulate the verilated RTL against the C++ fixed-point model");
  auto o = std::make_shared<cosim::CosimOptions>();
  auto json = std::make_shared<bool>(false);
  auto scene = std::make_shared<std::string>();
  auto cache_dir = std::make_shared<std::string>();
  auto* config_opt = add_choice(cmd, "--config", o->config, "configuration: default | narrow | minimal",
                                rtl_config_names())
      ->capture_default_str();
  cmd->add_option("--scene", *scene,
                  "co-simulate the unit planned for this scene file (verilated at run time)")
      ->excludes(config_opt);
  cmd->add_option("--cache-dir", *cache_dir,
                  "where units verilated at run time are kept (default $LOBEFX_CACHE_DIR or the build tree's vl_cache)");
  cmd->add_flag("--directed", o->directed, "run the directed corners ahead of the random vectors");
  add_whole(cmd, "--vectors", o->vectors, "random vectors (all jobs together)", std::uint64_t{1},
            FlagLimits::kCosimVectorsMax)
      ->capture_default_str();
  add_seed(cmd, "--seed", o->seed, "seed of the vectors and the driver (job j: seed + j)")
      ->capture_default_str();
  add_real(cmd, "--stall", o->stall, "probability that out_ready is low in a cycle (back-pressure)", 0, 0.99)
      ->capture_default_str();
  add_real(cmd, "--gap", o->gap, "probability of no input offered in a cycle", 0, 0.99)
      ->capture_default_str();
  add_whole(cmd, "--jobs", o->jobs, "independent models on this many threads", 1, FlagLimits::kJobsMax)
      ->capture_default_str();
  cmd->add_option("--trace", o->trace_file, "FST waveform of the whole run (job 0)");
  cmd->add_option("--mismatch-trace", o->mismatch_trace,
                  "FST written around the first mismatch (default lobefx_cosim_<config>_mismatch.fst)");
  cmd->add_flag("--json", *json, "one JSON object with the same keys");
  cmd->callback([&ctx, o, json, scene, cache_dir] {
    cosim::CosimResult r;
    try {
      cosim::CosimOptions run = *o;
      // A run longer than a few seconds says how far it is.
      run.progress = [&ctx](const cosim::Progress& p) { ctx.err << "lobefx cosim: " << p.line() << "\n"; };
      cosim::VerilateOptions vo;
      vo.cache_dir = *cache_dir;
      vo.progress = [&ctx](const std::string& line) { ctx.err << "lobefx cosim: " << line << "\n"; };
      const auto unit = scene->empty()
                            ? cosim::named_unit(o->config, vo)
                            : cosim::verilate_unit(std::make_shared<const UnitModel>(derive_plan(load_scene(*scene)).cfg), vo);
      ctx.err << "lobefx cosim: unit " << unit->dir() << (unit->from_cache() ? " (cached)" : " (built)") << "\n";
      const cosim::CosimOptions u = cosim::cosim_options_for(unit);
      run.config = u.config;
      run.model = u.model;
      run.make_harness = u.make_harness;
      r = cosim::run_cosim(run);
    } catch (const std::exception& e) {  // bad scene, unplannable scene, a tool that failed, a trace path
      ctx.err << "lobefx cosim: " << e.what() << "\n";
      ctx.exit_code = 1;
      return;
    }
    if (*json) {
      nlohmann::ordered_json j = cosim_json(r);
      if (!scene->empty()) j["scene"] = *scene;
      ctx.out << j.dump(2) << "\n";
    } else {
      ctx.out << "config = " << r.config << "\n"
              << "seed = " << r.seed << "  (replay: --seed " << r.seed << " --jobs " << r.jobs << ")\n"
              << "vectors = " << r.vectors << "\n"
              << "mismatches = " << r.mismatches << "\n"
              << "lost = " << r.lost << "\n"
              << "extra = " << r.extra << "\n"
              << "latency_cycles = " << r.latency_cycles << "\n"
              << "cycles = " << r.cycles << "\n"
              << "busy_cycles = " << r.busy_cycles << "\n"
              << "blocked_cycles = " << r.blocked_cycles << "\n"
              << "throughput = " << r.throughput << "\n"
              << "vectors_per_second = " << r.vectors_per_second << "\n";
    }
    if (r.first) ctx.err << r.first->report();
    if (!r.ok()) ctx.exit_code = 1;
  });
}

}  // namespace lobefx::cli
