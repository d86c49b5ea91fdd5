// lobefx cosim: the verilated RTL against the C++ golden model, bit for bit
// (sim/cosim/cosim.hpp). --config names a configuration, --scene SCENE the
// unit planned for a scene; either is verilated at run time into a cached
// build directory on first use (sim/cosim/runtime_verilate.hpp). --rtl DIR
// --top MODULE verilates the user's RTL in DIR instead of hdl/ (it must have
// lobefx_top's ports, hdl/README.md), with that unit's package and tables.
// Prints vectors, mismatches, lost, extra, latency_cycles, cycles,
// throughput (results per cycle) and vectors_per_second; --json gives the
// same keys. Where the RTL has lobefx_top's stage signals, every stage's
// output is compared too (stage_mismatches; output_mismatches: y or out);
// --directed adds the corners and the datapath's edges (directed_kinds: how
// many of each kind). The default length takes about a second. --shard I/N runs the campaign's part I of N (lobefx merge adds
// the parts up). Exit code 1 when the RTL and the model disagree (the first
// mismatch's report and its replay command go to stderr), when the handshake
// hangs (the watchdog's report: the cycle, the valid bits, the ready chain,
// and a waveform up to it in --hang-trace), or when a --trace /
// --mismatch-trace / --hang-trace file cannot be created (before the run). A
// run longer than a few seconds prints its progress on stderr. --coverage DIR
// measures Verilator's line, branch and toggle coverage of the RTL over the
// run (sim/cosim/coverage.hpp: the report in DIR, its summary in the JSON's
// "coverage"). What the simulation prints ($display) goes to stderr: stdout
// carries only the results.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "cosim_json.hpp"
#include "cosim.hpp"
#include "coverage.hpp"
#include "flag_checks.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cli {
namespace {

// A word for a shell command line: as it is when it is plain, else quoted.
std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./+=:,@") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void register_cosim(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("cosim", "co-simulate the verilated RTL against the C++ fixed-point model");
  auto o = std::make_shared<cosim::CosimOptions>();
  o->vectors = cosim::kDefaultCampaignVectors;
  auto json = std::make_shared<bool>(false);
  auto scene = std::make_shared<std::string>();
  auto cache_dir = std::make_shared<std::string>();
  auto rtl = std::make_shared<std::string>();
  auto top = std::make_shared<std::string>();
  auto shard = std::make_shared<Shard>();
  auto coverage = std::make_shared<std::string>();
  auto waivers = std::make_shared<std::string>(cosim::default_waiver_file());
  auto lint_warn = std::make_shared<bool>(false);
  auto* config_opt = add_choice(cmd, "--config", o->config, "configuration: default | narrow | minimal",
                                rtl_config_names())
      ->capture_default_str();
  add_path(cmd, "--scene", *scene, "co-simulate the unit planned for this scene file (verilated at run time)",
           "a scene file (TOML)")
      ->excludes(config_opt);
  auto* rtl_opt = add_path(cmd, "--rtl", *rtl,
                           "your RTL: a directory of .sv/.v files (its lobefx.f, if there is one, lists "
                           "them in order) with a top module that has lobefx_top's ports (hdl/README.md)",
                           "a directory of .sv/.v files");
  auto* top_opt = add_path(cmd, "--top", *top, "the top module of --rtl", "a module name");
  rtl_opt->needs(top_opt);
  top_opt->needs(rtl_opt);
  add_path(cmd, "--cache-dir", *cache_dir,
           "where units verilated at run time are kept (default $LOBEFX_CACHE_DIR or the build tree's vl_cache)",
           "a directory (leave the flag out for the default)");
  cmd->add_flag("--directed", o->directed,
                "run the directed vectors ahead of the random ones: the corners and every rounding's, table "
                "interval's and clamp's edges, for every material");
  add_whole(cmd, "--vectors", o->vectors,
            "random vectors of the whole campaign; the default takes about a second on one core (the harness "
            "runs ~5 M vectors/s); at most 1e9 in one process: split larger ones with --shard",
            std::uint64_t{1}, FlagLimits::kCosimCampaignMax)
      ->capture_default_str();
  add_seed(cmd, "--seed", o->seed, "seed of the vectors (vector i from seed and i) and of the driver")
      ->capture_default_str();
  add_real(cmd, "--stall", o->stall, "probability that out_ready is low in a cycle (back-pressure)", 0, 0.99)
      ->capture_default_str();
  add_real(cmd, "--gap", o->gap, "probability of no input offered in a cycle", 0, 0.99)
      ->capture_default_str();
  add_whole(cmd, "--jobs", o->jobs, "threads taking the campaign's blocks in turn (the counts do not depend on it)",
            1, FlagLimits::kJobsMax)
      ->capture_default_str();
  add_shard(cmd, "--shard", *shard,
            "run part I of N of the campaign (blocks of 262144 vectors; lobefx merge adds the parts' JSON up)");
  add_path(cmd, "--trace", o->trace_file, "FST waveform of the run's first block", "an FST file to write");
  add_path(cmd, "--mismatch-trace", o->mismatch_trace,
           "FST written around the first mismatch (default lobefx_cosim_<config>_mismatch.fst)",
           "an FST file to write (leave the flag out for the default)");
  add_path(cmd, "--hang-trace", o->hang_trace,
           "FST of the cycles up to a hang, if the handshake stops moving (default lobefx_cosim_<config>_hang.fst)",
           "an FST file to write (leave the flag out for the default)");
  auto* cov_opt = add_path(cmd, "--coverage", *coverage,
                           "measure Verilator's line, branch and toggle coverage of the RTL (a build of its "
                           "own, slower) and write the report into this directory (coverage.info, html/)",
                           "a directory to write");
  add_path(cmd, "--coverage-waivers", *waivers,
           "the list of toggle bits excused as constants of a unit (default sim/cosim/coverage_waivers.txt)",
           "a waiver file (leave the flag out for the default)")
      ->needs(cov_opt);
  cmd->add_flag("--lint-warn", *lint_warn,
                "go on past Verilator's lint warnings on the RTL (printed, not fatal)");
  cmd->add_flag("--json", *json, "one JSON object with the same keys");
  cmd->callback([&ctx, cmd, o, json, scene, cache_dir, rtl, top, shard, coverage, waivers, lint_warn] {
    if (cmd->count("--coverage") > 0 && coverage->empty())
      throw FlagError("lobefx cosim: --coverage needs a directory (it is \"\")");
    cosim::CosimResult r;
    UnitIdentity id;  // which unit a shard ran (lobefx merge compares it)
    std::optional<cosim::CoverageSummary> cov;
    std::string unit_flags = scene->empty() ? "--config " + o->config : "--scene " + shell_word(*scene);
    if (!rtl->empty()) unit_flags += " --rtl " + shell_word(*rtl) + " --top " + shell_word(*top);
    try {
      cosim::CosimOptions run = *o;
      run.shard_index = shard->index;
      run.shard_count = shard->count;
      // One process runs at most kCosimVectorsMax of the campaign.
      const std::uint64_t nb = cosim::campaign_blocks(o->vectors);
      const std::uint64_t b0 = shard->index * nb / shard->count, b1 = (shard->index + 1) * nb / shard->count;
      const std::uint64_t mine =
          b1 > b0 ? std::min(o->vectors, b1 * cosim::kBlockVectors) - b0 * cosim::kBlockVectors : 0;
      if (mine > FlagLimits::kCosimVectorsMax)
        throw FlagError("lobefx cosim: --vectors = " + std::to_string(o->vectors) + " gives shard " +
                        std::to_string(shard->index) + "/" + std::to_string(shard->count) + " " +
                        std::to_string(mine) + " vectors; allowed: at most " +
                        std::to_string(FlagLimits::kCosimVectorsMax) +
                        " in one process (split the campaign with more shards)");
      // A run longer than a few seconds says how far it is.
      run.progress = [&ctx](const cosim::Progress& p) { ctx.err << "lobefx cosim: " << p.line() << "\n"; };
      cosim::VerilateOptions vo;
      vo.cache_dir = *cache_dir;
      vo.progress = [&ctx](const std::string& line) { ctx.err << "lobefx cosim: " << line << "\n"; };
      vo.coverage = !coverage->empty();
      vo.lint_warn = *lint_warn;
      if (vo.coverage) (void)cosim::read_waivers(*waivers);  // a bad list is named before the run
      if (!rtl->empty()) {
        vo.rtl_dir = *rtl;
        vo.top = *top;
      }
      std::shared_ptr<const UnitModel> model =
          scene->empty() ? cosim::golden_model(o->config)
                         : std::make_shared<const UnitModel>(derive_plan(load_scene(*scene)).cfg);
      vo.name = scene->empty() ? o->config : "scene";
      const auto unit = scene->empty() && rtl->empty() ? cosim::named_unit(o->config, vo)
                                                       : cosim::verilate_unit(model, vo);
      id = {cosim::unit_hash(*unit->model()), unit->rtl_hash()};
      ctx.err << "lobefx cosim: unit " << unit->dir() << (unit->from_cache() ? " (cached)" : " (built)") << "\n";
      if (!rtl->empty() && !unit->stage_probe())
        ctx.err << "lobefx cosim: " << *top << " has not lobefx_top's stage signals (v1..v5, q1, t2, w3, c4, y5): a "
                << "mismatch report gives the outputs, not the stage values\n";
      const cosim::CosimOptions u = cosim::cosim_options_for(unit);
      run.config = u.config;
      run.model = u.model;
      run.make_harness = u.make_harness;
      std::unique_ptr<cosim::CoverageCounts> counts;
      if (vo.coverage) {
        const std::filesystem::path runs = std::filesystem::path(*coverage) / "runs";
        std::filesystem::remove_all(runs);
        counts = std::make_unique<cosim::CoverageCounts>(runs.string());
        unit->collect_coverage(counts.get());
      }
      {
        const cosim::SimulatorOutputToStderr quiet;
        r = cosim::run_cosim(run);
      }
      if (counts) {
        unit->collect_coverage(nullptr);
        std::filesystem::remove_all(std::filesystem::path(*coverage) / "runs");
        const std::string label = !rtl->empty() ? "rtl:" + *top
                                  : scene->empty() ? o->config
                                                   : "scene:" + std::filesystem::path(*scene).stem().string();
        cov = cosim::write_coverage_report(*counts, *coverage, unit->dir() + "/rtl", unit->top(), label, *waivers);
      }
    } catch (const FlagError&) {
      throw;  // answered like every bad flag value
    } catch (const std::exception& e) {  // bad scene, unplannable scene, a tool that failed, a trace path
      ctx.err << "lobefx cosim: " << e.what() << "\n";
      ctx.exit_code = 1;
      return;
    }
    if (*json) {
      nlohmann::ordered_json j = cosim_json(r, unit_flags, id);
      if (!scene->empty()) j["scene"] = *scene;
      if (!rtl->empty()) {
        j["rtl"] = *rtl;
        j["top"] = *top;
      }
      if (cov) j["coverage"] = cosim::coverage_json(*cov);
      ctx.out << j.dump(2) << "\n";
    } else {
      ctx.out << "config = " << r.config << "\n"
              << "seed = " << r.seed << "  (replay: --seed " << r.seed << "; the counts do not depend on --jobs)\n";
      if (r.shard_count > 1) {
        ctx.out << "shard = " << r.shard_index << "/" << r.shard_count;
        if (r.end_block > r.first_block)
          ctx.out << "  (blocks " << r.first_block << ".." << r.end_block - 1 << " of " << r.blocks << ")\n";
        else
          ctx.out << "  (no block: more shards than the campaign's " << r.blocks << " blocks)\n";
      }
      ctx.out << "vectors = " << r.vectors << "\n"
              << "mismatches = " << r.mismatches << "\n"
              << "stage_mismatches = " << r.stage_mismatches << "\n"
              << "output_mismatches = " << r.output_mismatches << "\n"
              << "stages_checked = " << (r.stages_checked ? "true" : "false") << "\n"
              << "lost = " << r.lost << "\n"
              << "extra = " << r.extra << "\n"
              << "latency_cycles = " << r.latency_cycles << "\n"
              << "cycles = " << r.cycles << "\n"
              << "busy_cycles = " << r.busy_cycles << "\n"
              << "blocked_cycles = " << r.blocked_cycles << "\n"
              << "throughput = " << r.throughput << "\n"
              << "vectors_per_second = " << r.vectors_per_second << "\n";
      if (cov)
        ctx.out << "coverage_line_pct = " << cov->line.pct() << "\n"
                << "coverage_branch_pct = " << cov->branch.pct() << "\n"
                << "coverage_toggle_pct = " << cov->toggle.pct() << "  (" << cov->toggle.constant
                << " bits proven constant, " << cov->toggle.waived << " waived)\n"
                << "coverage_holes = " << cov->holes.size() << "\n"
                << "coverage_report = " << (cov->html.empty() ? cov->info : cov->html) << "\n";
    }
    if (cov) {
      for (const auto& h : cov->holes) ctx.err << "lobefx cosim: coverage hole: " << h << "\n";
      for (const auto& w : cov->stale_waivers) ctx.err << "lobefx cosim: coverage waiver does not hold: " << w << "\n";
    }
    if (r.first) {
      ctx.err << r.first->report();
      ctx.err << "replay (that block alone): " << cosim_replay(r, unit_flags, r.first->block) << "\n";
    }
    if (r.hang) {
      ctx.err << r.hang->report();
      ctx.err << "replay (that block alone): " << cosim_replay(r, unit_flags, r.hang->block) << "\n";
    }
    if (!r.ok()) ctx.exit_code = 1;
  });
}

}  // namespace lobefx::cli
