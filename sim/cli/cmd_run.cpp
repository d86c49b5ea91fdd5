// lobefx run [SCENE] [--out DIR]: the main job. Plan the unit for the scene,
// measure its quantization error, its error against run time next to the
// double models and the table peer, its stability on stiff cases and its
// cost, print a one-screen summary and write the report directory.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "cosim.hpp"
#include "flag_checks.hpp"
#include "runtime_verilate.hpp"
#include "synth_report.hpp"
#include "plan_report.hpp"
#include "sphere_render.hpp"
#include "error_runtime.hpp"
#include "plan.hpp"
#include "stability.hpp"
#include "unit_model.hpp"

namespace lobefx::cli {
namespace {

namespace fs = std::filesystem;

std::ofstream open_report(const fs::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  return f;
}

struct RunArgs {
  std::string scene, out = "reports";
  std::size_t samples = 2000;
  std::uint64_t cosim_vectors = 20000;
  std::string cache_dir;  // units verilated at run time ("" default)
  bool synth = true;      // Yosys and nextpnr on the unit's RTL
  double clock_mhz = 0;   // > 0: the clock of the hardware times
  bool json = false;
};

void run_job(Context& ctx, const RunArgs& a) {
  auto& log = ctx.err;
  const fs::path dir(a.out);
  fs::create_directories(dir);
  const Scene scene = a.scene.empty() ? default_scene() : load_scene(a.scene);

  log << "lobefx run: [1/8] planning the unit for " << scene.file << " ...\n";
  const Plan plan = derive_plan(scene, {a.samples, 1});
  const nlohmann::ordered_json pj = plan_json(plan);
  open_report(dir / "plan.json") << pj.dump(2) << "\n";
  open_report(dir / "config.txt") << plan.cfg.describe();
  nlohmann::ordered_json summary;
  summary["scene"] = scene.file;
  for (const char* key : {"k_max", "input_bits", "output_bits"}) summary[key] = pj[key];

  log << "lobefx run: [2/8] quantization error per material ...\n";
  {
    auto f = open_report(dir / "quant.csv");
    f << "material,n,k,datapath_max_ulp,arith_max_ulp,arith_rms_ulp,e2e_max_ulp,e2e_rms_ulp,"
         "model_max_rel,norm_max_rel\n";
    for (std::size_t i = 0; i < plan.materials.size(); ++i) {
      const auto& m = plan.materials[i];
      const auto& s = plan.stats[i];
      f << m.name << ',' << m.n << ',' << m.k << ',' << s.datapath_max_ulp << ','
        << s.arith_max_ulp << ',' << s.arith_rms_ulp << ',' << s.e2e_max_ulp << ','
        << s.e2e_rms_ulp << ',' << s.model_max_rel << ',' << s.norm_max_rel << '\n';
    }
  }
  summary["materials"] = pj["materials"];

  log << "lobefx run: [3/8] co-simulating the scene's unit (RTL verilated at run time) ...\n";
  cosim::VerilateOptions vo;
  vo.cache_dir = a.cache_dir;
  vo.progress = [&log](const std::string& line) { log << "lobefx run:       " << line << "\n"; };
  const auto unit = cosim::verilate_unit(std::make_shared<const UnitModel>(plan.cfg), vo);
  {
    cosim::CosimOptions co = cosim::cosim_options_for(unit);
    co.vectors = a.cosim_vectors;
    co.directed = true;
    co.stall = 0.1;
    co.gap = 0.05;
    co.seed = 1;
    co.mismatch_trace = (dir / "cosim_mismatch.fst").string();
    const cosim::CosimResult r = cosim::run_cosim(co);
    summary["cosim"] = {{"config", r.config},       {"unit_dir", unit->dir()},
                        {"from_cache", unit->from_cache()},
                        {"vectors", r.vectors},
                        {"mismatches", r.mismatches}, {"lost", r.lost},
                        {"extra", r.extra},          {"latency_cycles", r.latency_cycles},
                        {"cycles", r.cycles},        {"throughput", r.throughput},
                        {"vectors_per_second", r.vectors_per_second}};
    if (r.first) open_report(dir / "cosim_mismatch.txt") << r.first->report();
  }

  // The frame's workload on the RTL: every evaluation offered back to back,
  // once with the downstream always ready and once refusing 10 % of cycles;
  // Verilator's count of cycles from the first input to the last result
  // against the cost model's estimate for the same workload.
  const UnitCost& c = plan.cost;
  const long long pixels = static_cast<long long>(scene.width) * scene.height;
  const long long evals = pixels * scene.lights;
  log << "lobefx run: [4/8] the frame on the RTL: " << evals << " evaluations, cycles counted ...\n";
  nlohmann::ordered_json frame = nlohmann::ordered_json::array();
  bool frame_ok = true;
  for (double stall : {0.0, 0.1}) {
    auto h = unit->make_harness();
    cosim::RunOptions ro;
    ro.stall = stall;
    ro.seed = 11;
    const auto rr = h->run(cosim::random_source(h->model(), 11, static_cast<std::uint64_t>(evals)), ro);
    const long long est = c.cycles_for(evals, static_cast<long long>(rr.blocked_cycles));
    const bool match = rr.ok() && static_cast<long long>(rr.busy_cycles()) == est;
    frame_ok = frame_ok && match;
    frame.push_back({{"stall", stall},
                     {"evaluations", rr.outputs},
                     {"refused_cycles", rr.blocked_cycles},
                     {"cycles_estimated", est},
                     {"cycles_verilator", rr.busy_cycles()},
                     {"mismatches", rr.mismatches + rr.lost + rr.extra},
                     {"match", match},
                     {"sim_seconds", rr.seconds}});
  }

  // Synthesis of the very RTL just co-simulated (the cache entry's rtl/):
  // Yosys's counts beside the cost model's, the iCE40 mapping, and
  // nextpnr-ice40's fmax where the unit fits an iCE40UP5K; the clock for the
  // hardware times is --clock-mhz, else that fmax.
  double clock_mhz = a.clock_mhz;
  std::string clock_from = clock_mhz > 0 ? "--clock-mhz" : "";
  if (a.synth) {
    log << "lobefx run: [5/8] synthesis: Yosys, synth_ice40, nextpnr-ice40 where it fits ...\n";
    const auto sr = synth::synthesise(unit->dir() + "/rtl", (dir / "synth").string());
    std::vector<std::pair<int, int>> model_w, yosys_w;
    for (const auto& m : c.multipliers) model_w.push_back(std::minmax(m.synth_a_bits, m.synth_b_bits));
    for (const auto& m : sr.coarse.multipliers) yosys_w.push_back(std::minmax(m.a_bits, m.b_bits));
    std::sort(model_w.begin(), model_w.end());
    std::sort(yosys_w.begin(), yosys_w.end());
    nlohmann::ordered_json sj;
    sj["yosys"] = {{"multipliers", sr.coarse.multipliers.size()},
                   {"table_bits", sr.coarse.table_bits()},
                   {"register_bits", sr.coarse.register_bits}};
    sj["cost_model"] = {{"multipliers", c.multipliers.size()},
                        {"table_bits", c.table_stored_bits()},
                        {"register_bits", c.register_bits}};
    sj["multiplier_widths_match"] = model_w == yosys_w;
    sj["table_bits_match"] = c.table_stored_bits() == sr.coarse.table_bits();
    sj["register_bits_match"] = c.register_bits == sr.coarse.register_bits;
    sj["ice40"] = {{"lut4", sr.ice40.lut4}, {"carry", sr.ice40.carry}, {"dff", sr.ice40.dff},
                   {"mac16", sr.ice40.mac16}, {"ram40_4k", sr.ice40.ram40}};
    sj["pnr"] = {{"status", sr.pnr.status}, {"device", sr.pnr.device}, {"reason", sr.pnr.reason}};
    if (sr.pnr.status == "placed") {
      sj["pnr"]["fmax_mhz"] = sr.pnr.fmax_mhz;
      if (clock_mhz <= 0) clock_mhz = sr.pnr.fmax_mhz, clock_from = "nextpnr-ice40 fmax on " + sr.pnr.device;
    }
    summary["synth"] = sj;
  }
  summary["clock"] = {{"mhz", clock_mhz}, {"from", clock_from.empty() ? "none (give --clock-mhz)" : clock_from}};
  if (clock_mhz > 0) {
    summary["clock"]["ns_per_evaluation"] = 1e3 / clock_mhz;
    summary["clock"]["frame_seconds_no_stall"] = static_cast<double>(c.cycles_for(evals)) / (clock_mhz * 1e6);
  }

  log << "lobefx run: [6/8] error against run time (timed on this CPU) ...\n";
  ErrorRuntimeOptions eo;
  eo.clock_mhz = clock_mhz;
  {
    // The RTL's row: the very samples of every material through the verilated
    // unit, checked bit for bit, then timed bare (no scoreboard).
    std::vector<cosim::Vector> vs;
    for (const auto& s : error_runtime_samples(plan, *unit->model(), eo))
      vs.push_back({s.in, s.material, static_cast<std::uint32_t>(s.n_code)});
    auto h = unit->make_harness();
    const auto rr = h->run(cosim::list_source(vs), cosim::RunOptions{});
    if (!rr.ok())
      throw std::runtime_error("the RTL differs from the model on the error-against-run-time samples" +
                               (rr.first ? ":\n" + rr.first->report() : std::string()));
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t cycles = h->run_bare(vs);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    eo.rtl_ns_per_eval = 1e9 * sec / static_cast<double>(vs.size());
    summary["rtl_sim"] = {{"vectors", vs.size()}, {"cycles", cycles}, {"ns_per_eval", eo.rtl_ns_per_eval}};
  }
  const auto er = error_runtime(plan, eo);
  {
    auto f = open_report(dir / "error_runtime.csv");
    write_error_runtime_csv(f, er);
    auto j = open_report(dir / "error_runtime.json");
    write_error_runtime_json(j, er);
    auto g = open_report(dir / "error_runtime.gp");
    write_error_runtime_gnuplot(g, (dir / "error_runtime.csv").string(),
                                (dir / "error_runtime.png").string(), er);
  }
  const std::string plot = "gnuplot '" + (dir / "error_runtime.gp").string() + "' 2>/dev/null";
  summary["plot"] = std::system(plot.c_str()) == 0 ? (dir / "error_runtime.png").string() : "";

  log << "lobefx run: [7/8] stability on stiff and extreme cases ...\n";
  const auto st = stability_table(std::max(5, plan.cfg.k_max), plan.cfg.y_frac);
  {
    auto f = open_report(dir / "stability.csv");
    write_stability_csv(f, st);
  }
  std::size_t failed = 0, unexplained = 0;
  for (const auto& r : st) failed += !r.passed(), unexplained += !r.passed() && r.note.empty();
  summary["stability"] = {{"rows", st.size()}, {"failed", failed}, {"unexplained", unexplained}};

  log << "lobefx run: [8/8] rendering the sphere picture ...\n";
  {
    const RenderedSpheres pic = render_spheres(*unit->model(), sphere_materials(plan), 256);
    write_png((dir / "spheres.png").string(), pic.image);
    for (const auto& st : pic.stats)
      summary["picture"].push_back({{"material", st.name},
                                    {"fixed_max_ulp", st.fixed_max_ulp},
                                    {"fixed_mean_ulp", st.fixed_mean_ulp},
                                    {"model_max_ulp", st.model_max_ulp}});
  }

  summary["cost"] = {{"multipliers", c.multipliers.size()},
                     {"table_bits", c.table_bits()},
                     {"latency_cycles", c.latency_cycles},
                     {"initiation_interval", c.initiation_interval},
                     {"evaluations_per_frame", pixels * scene.lights},
                     {"frame_cycles_no_stall", c.cycles_for(evals)},
                     {"frame_on_rtl", frame},
                     {"frame_cycles_match", frame_ok}};
  open_report(dir / "summary.json") << summary.dump(2) << "\n";
  // The reports are written either way; a disagreement of RTL and model (or
  // of the cycle count and its estimate) is the job's failure.
  const auto& cs0 = summary["cosim"];
  if (cs0["mismatches"] != 0 || cs0["lost"] != 0 || cs0["extra"] != 0 || !frame_ok) {
    log << "lobefx run: the RTL and the model (or the cycle estimate) disagree: see "
        << (dir / "summary.json").string() << " and cosim_mismatch.txt\n";
    ctx.exit_code = 1;
  }

  if (a.json) {
    ctx.out << summary.dump(2) << "\n";
    return;
  }
  auto& o = ctx.out;
  char b[256];
  o << "lobefx run: " << scene.file << " -> " << dir.string() << "/\n\n";
  std::snprintf(b, sizeof b, "unit: K_MAX %d, input %d bits, output %d bits, %zu multipliers, %lld table bits\n",
                plan.cfg.k_max, plan.cfg.input_bits, plan.cfg.y_frac, c.multipliers.size(),
                c.table_bits());
  o << b;
  for (const auto& s : plan.stages)
    if (!s.kept) o << "  left out: " << s.stage << " (" << s.why << ")\n";
  o << "\nmaterial          n    k   datapath ulp  arith ulp  e2e ulp  F_mod epicenter delta\n";
  for (const auto& m : summary["materials"]) {
    std::snprintf(b, sizeof b, "%-12s %7g %4d %13.3f %10.3f %8.3f %14.4f\n",
                  m["name"].get<std::string>().c_str(), m["n"].get<double>(), m["k"].get<int>(),
                  m["datapath_max_ulp"].get<double>(), m["arith_max_ulp"].get<double>(),
                  m["e2e_max_ulp"].get<double>(), m["model_max_delta"].get<double>());
    o << b;
  }
  o << "\nerror against run time (max |value - Blinn|, CPU ns/eval), Pareto front:\n";
  for (const auto& r : er)
    if (r.pareto) {
      std::snprintf(b, sizeof b, "  %-12s %-8s %-18s %10.3g  %8.1f ns\n", r.material.c_str(),
                    r.evaluator.c_str(), r.variant.c_str(), r.max_err_blinn, r.cpu_ns);
      o << b;
    }
  const auto& cs = summary["cosim"];
  std::snprintf(b, sizeof b,
                "\nRTL co-simulation (the %s's unit, 10%% back-pressure, 5%% input gaps): %llu vectors, "
                "%llu mismatches, %llu lost, %llu extra; latency %llu cycles, %.3f results/cycle\n",
                cs["config"].get<std::string>().c_str(), cs["vectors"].get<unsigned long long>(),
                cs["mismatches"].get<unsigned long long>(), cs["lost"].get<unsigned long long>(),
                cs["extra"].get<unsigned long long>(),
                cs["latency_cycles"].get<unsigned long long>(), cs["throughput"].get<double>());
  o << b;
  std::snprintf(b, sizeof b, "\nstability: %zu cases, %zu failed checks, all explained: %s\n",
                st.size(), failed, unexplained ? "NO" : "yes");
  o << b;
  std::snprintf(b, sizeof b,
                "frame: %lld pixels x %d lights = %lld evaluations = %lld cycles at one per clock "
                "plus %d of latency (no stall)\n",
                pixels, scene.lights, pixels * scene.lights, c.cycles_for(pixels * scene.lights),
                c.latency_cycles);
  o << b;
  for (const auto& f : frame) {
    std::snprintf(b, sizeof b,
                  "  on the RTL, %s: %lld cycles estimated, %lld counted by Verilator: %s\n",
                  f["stall"].get<double>() == 0 ? "downstream always ready"
                                                : "downstream refusing 10% of cycles",
                  f["cycles_estimated"].get<long long>(), f["cycles_verilator"].get<long long>(),
                  f["match"].get<bool>() ? "equal" : "DIFFERENT");
    o << b;
  }
  if (summary.contains("synth")) {
    const auto& sj = summary["synth"];
    const auto& y = sj["yosys"];
    const auto& ice = sj["ice40"];
    const auto& pnr = sj["pnr"];
    o << "\nsynthesis (Yosys on the co-simulated RTL): " << y["multipliers"].get<int>() << " multipliers, "
      << y["table_bits"].get<long long>() << " table bits, " << y["register_bits"].get<long long>()
      << " register bits; cost model "
      << (sj["multiplier_widths_match"].get<bool>() && sj["table_bits_match"].get<bool>() &&
                  sj["register_bits_match"].get<bool>()
              ? "agrees on every figure"
              : "DIFFERS (see summary.json)")
      << "\n  iCE40: " << ice["lut4"].get<long long>() << " LUT4, " << ice["carry"].get<long long>()
      << " carry, " << ice["dff"].get<long long>() << " DFF, " << ice["mac16"].get<long long>()
      << " MAC16; nextpnr-ice40: ";
    if (pnr["status"].get<std::string>() == "placed")
      o << "placed on " << pnr["device"].get<std::string>() << ", fmax " << pnr["fmax_mhz"].get<double>() << " MHz\n";
    else
      o << pnr["status"].get<std::string>() << " (" << pnr["reason"].get<std::string>() << ")\n";
  }
  const auto& ck = summary["clock"];
  if (ck["mhz"].get<double>() > 0) {
    std::snprintf(b, sizeof b, "clock %.2f MHz (%s): %.2f ns per evaluation, %.3f ms per frame (no stall)\n",
                  ck["mhz"].get<double>(), ck["from"].get<std::string>().c_str(),
                  ck["ns_per_evaluation"].get<double>(), 1e3 * ck["frame_seconds_no_stall"].get<double>());
  } else {
    std::snprintf(b, sizeof b, "clock: no estimate (the unit does not fit an iCE40UP5K; give --clock-mhz)\n");
  }
  o << b;
  o << "\nreports: plan.json config.txt quant.csv error_runtime.csv error_runtime.json"
    << (summary["plot"].get<std::string>().empty() ? "" : " error_runtime.png")
    << " stability.csv spheres.png summary.json\n";
}

}  // namespace

void register_run(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("run", "The main job: plan, measure, cost, report");
  auto args = std::make_shared<RunArgs>();
  cmd->add_option("scene", args->scene, "scene file (TOML); the built-in scene if omitted");
  add_out_dir(cmd, "--out", args->out, "report directory (created)");
  add_whole(cmd, "--samples", args->samples, "samples per material in the width search",
            FlagLimits::kPlanSamplesMin, FlagLimits::kPlanSamplesMax);
  add_whole(cmd, "--cosim-vectors", args->cosim_vectors, "random vectors for the co-simulation",
            std::uint64_t{1}, FlagLimits::kRunCosimVectorsMax);
  add_out_dir(cmd, "--cache-dir", args->cache_dir,
              "where units verilated at run time are kept (default $LOBEFX_CACHE_DIR or the build tree's vl_cache)");
  cmd->add_flag("!--no-synth", args->synth, "skip synthesis (Yosys, nextpnr-ice40)");
  add_real(cmd, "--clock-mhz", args->clock_mhz,
           "clock for the hardware times (default: nextpnr-ice40's fmax when the unit fits an iCE40UP5K)",
           0, FlagLimits::kClockMhzMax, true);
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
