// lobefx run [SCENE] [--out DIR]: the main job. Plan the unit for the scene,
// measure its quantization error, its error against run time next to the
// double models and the table peer, its stability on stiff cases and its
// cost, print a one-screen summary and write the report directory.
//
// The reports are written into a fresh directory beside DIR and published
// with a rename only when every step succeeded, so DIR always holds one
// whole run. A failed run (an error, the RTL disagreeing with the model, or
// SIGINT) leaves DIR as it was and keeps what it wrote in DIR.failed/, the
// error in DIR.failed/error.txt.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>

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

extern char** environ;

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

// SIGINT during a run: the handler only sets the flag (async-signal-safe);
// the job polls it between steps and inside its long loops and fails the run
// like any error. SA_RESETHAND: a second SIGINT kills as usual. A SIGINT
// ignored on entry (a background job) stays ignored.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }
bool interrupted() { return g_interrupted != 0; }

class SigintGuard {
 public:
  SigintGuard() {
    g_interrupted = 0;
    if (sigaction(SIGINT, nullptr, &old_) != 0 || old_.sa_handler == SIG_IGN) return;
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    installed_ = sigaction(SIGINT, &sa, &old_) == 0;
  }
  ~SigintGuard() {
    if (installed_) sigaction(SIGINT, &old_, nullptr);
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

// What lobefx run writes into a report directory. A directory holding
// anything else is not replaced (it is not a report, or not ours).
const std::set<std::string>& report_entries() {
  static const std::set<std::string> s{
      "plan.json",        "config.txt",         "quant.csv",          "cosim_mismatch.txt",
      "cosim_mismatch.fst", "error_runtime.csv", "error_runtime.json", "error_runtime.gp",
      "error_runtime.png", "stability.csv",      "spheres.png",        "summary.json",
      "synth",             "error.txt"};
  return s;
}

std::string errno_text(const std::string& what, const fs::path& p) {
  return what + " " + p.string() + ": " + std::strerror(errno);
}

// Moves directory `from` to `to`, replacing `to` (a report directory) if it
// exists, as atomically as the filesystem allows: one renameat2 exchange
// where it is supported, else `to` renamed aside, `from` renamed in, the old
// one removed. Either way `to` names a whole directory at every moment but
// the one between the two renames of the fallback.
void replace_dir(const fs::path& from, const fs::path& to) {
  if (!fs::exists(fs::symlink_status(to))) {
    if (::rename(from.c_str(), to.c_str()) != 0) throw std::runtime_error(errno_text("cannot rename to", to));
    return;
  }
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(from);  // now the old one
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw std::runtime_error(errno_text("cannot exchange with", to));
  std::string aside = to.string() + ".old-XXXXXX";
  if (!::mkdtemp(aside.data())) throw std::runtime_error(errno_text("cannot create", aside));
  if (::rename(to.c_str(), aside.c_str()) != 0) {  // onto the empty directory just made
    const std::string e = errno_text("cannot move aside", to);
    fs::remove(aside);
    throw std::runtime_error(e);
  }
  if (::rename(from.c_str(), to.c_str()) != 0) {
    const std::string e = errno_text("cannot rename to", to);
    ::rename(aside.c_str(), to.c_str());  // put the old one back
    throw std::runtime_error(e);
  }
  fs::remove_all(aside);
}

// --out DIR: the temporary directory the run writes into (DIR.tmp-XXXXXX,
// beside DIR so that publishing is a rename on one filesystem), DIR and
// DIR.failed. Paths shown to the user keep the form given.
class ReportDir {
 public:
  explicit ReportDir(const std::string& out) {
    std::string shown = out;
    while (shown.size() > 1 && shown.back() == '/') shown.pop_back();
    shown_ = shown;
    final_ = fs::weakly_canonical(fs::absolute(shown));  // a symlink: its target
    if (final_.filename().empty() || final_ == final_.root_path())
      throw std::runtime_error("--out " + out + ": not a directory that can be replaced");
    failed_ = final_.string() + ".failed";
    existed_ = fs::exists(fs::symlink_status(final_));
    check_replaceable(final_, shown_);
    check_replaceable(failed_, failed_shown());
    fs::create_directories(final_.parent_path());
    std::string tmp = final_.string() + ".tmp-XXXXXX";
    if (!::mkdtemp(tmp.data())) throw std::runtime_error(errno_text("cannot create", tmp));
    tmp_ = tmp;
  }
  ~ReportDir() {
    std::error_code ec;
    if (!done_) fs::remove_all(tmp_, ec);  // neither published nor kept: nothing to keep
  }
  ReportDir(const ReportDir&) = delete;
  ReportDir& operator=(const ReportDir&) = delete;

  const fs::path& tmp() const { return tmp_; }
  const std::string& shown() const { return shown_; }
  std::string failed_shown() const { return shown_ + ".failed"; }
  bool existed() const { return existed_; }  // DIR was there before the run

  void publish() {
    replace_dir(tmp_, final_);
    done_ = true;
  }
  // The partial reports and the error (in error.txt) to DIR.failed.
  void keep_failed(const std::string& error) {
    open_report(tmp_ / "error.txt") << error << "\n";
    replace_dir(tmp_, failed_);
    done_ = true;
  }
  void leave() { done_ = true; }  // keep the temporary directory as it is

 private:
  // An existing p must be a directory with nothing but report files in it.
  static void check_replaceable(const fs::path& p, const std::string& shown) {
    const auto st = fs::status(p);
    if (!fs::exists(st)) return;
    if (!fs::is_directory(st))
      throw std::runtime_error("--out: " + shown + " exists and is not a directory");
    for (const auto& e : fs::directory_iterator(p))
      if (!report_entries().count(e.path().filename().string()))
        throw std::runtime_error("--out: " + shown + " holds " + e.path().filename().string() +
                                 ", which is not a lobefx run report: it would be replaced "
                                 "with the directory; give a new or a report directory");
  }

  std::string shown_;
  fs::path final_, failed_, tmp_;
  bool existed_ = false, done_ = false;
};

// Runs cmd with /bin/sh; true when it exits 0. Not std::system, which
// ignores SIGINT in the caller while the command runs.
bool shell_ok(const std::string& cmd) {
  const char* argv[] = {"sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The step running, for progress and for the error of a failed run.
class Steps {
 public:
  explicit Steps(std::ostream& log) : log_(log) {}
  void begin(int i, const char* name, const std::string& doing) {
    poll();
    label_ = "step " + std::to_string(i) + " (" + name + ")";
    log_ << "lobefx run: [" << i << "/8] " << doing << " ...\n";
  }
  void after(const char* what) {
    poll();
    label_ = what;
  }
  static void poll() {
    if (interrupted()) throw Cancelled();
  }
  const std::string& label() const { return label_; }

 private:
  std::ostream& log_;
  std::string label_ = "starting";
};

// The outcome of a run whose steps all completed: the screen (or the JSON)
// for standard output, and the failure when the RTL disagrees with the
// model or the cycle estimate ("" none).
struct Outcome {
  std::string screen;
  std::string failure;
};

Outcome run_steps(Context& ctx, const RunArgs& a, const Scene& scene, const ReportDir& rd,
                  Steps& steps) {
  auto& log = ctx.err;
  const fs::path dir = rd.tmp();
  const std::function<bool()> cancelled = interrupted;

  steps.begin(1, "plan", "planning the unit for " + scene.file);
  PlanOptions po{a.samples, 1};
  po.cancelled = cancelled;
  const Plan plan = derive_plan(scene, po);
  for (const auto& w : plan.warnings) log << "lobefx run: warning: " << scene.file << ": " << w.text() << "\n";
  const nlohmann::ordered_json pj = plan_json(plan);
  open_report(dir / "plan.json") << pj.dump(2) << "\n";
  open_report(dir / "config.txt") << plan.cfg.describe();
  nlohmann::ordered_json summary;
  summary["scene"] = scene.file;
  for (const char* key : {"k_max", "input_bits", "output_bits"}) summary[key] = pj[key];
  summary["warnings"] = pj["warnings"];

  steps.begin(2, "quantization error", "quantization error per material");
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

  steps.begin(3, "co-simulation", "co-simulating the scene's unit (RTL verilated at run time)");
  cosim::VerilateOptions vo;
  vo.cache_dir = a.cache_dir;
  vo.progress = [&log](const std::string& line) { log << "lobefx run:       " << line << "\n"; };
  const auto unit = cosim::verilate_unit(std::make_shared<const UnitModel>(plan.cfg), vo);
  // The co-simulations below say how far they are when they take long.
  const cosim::ProgressFn progress = [&log](const cosim::Progress& p) {
    log << "lobefx run:       " << p.line() << "\n";
  };
  steps.poll();
  std::string cosim_failure;  // the RTL against the model: "" agree
  {
    cosim::CosimOptions co = cosim::cosim_options_for(unit);
    co.progress = progress;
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
    if (r.first) {
      // The trace is written where the run writes; name it where it will be kept.
      std::string rep = r.first->report();
      const std::string from = dir.string(), to = rd.failed_shown();
      for (std::size_t at; (at = rep.find(from)) != std::string::npos;) rep.replace(at, from.size(), to);
      open_report(dir / "cosim_mismatch.txt") << rep;
    }
    if (r.mismatches || r.lost || r.extra)
      cosim_failure = "step 3 (co-simulation): the RTL and the model disagree (" +
                      std::to_string(r.mismatches) + " mismatches, " + std::to_string(r.lost) + " lost, " +
                      std::to_string(r.extra) + " extra of " + std::to_string(r.vectors) +
                      " vectors; the first in cosim_mismatch.txt)";
  }

  // The frame's workload on the RTL: every evaluation offered back to back,
  // once with the downstream always ready and once refusing 10 % of cycles;
  // Verilator's count of cycles from the first input to the last result
  // against the cost model's estimate for the same workload.
  const UnitCost& c = plan.cost;
  const long long pixels = static_cast<long long>(scene.width) * scene.height;
  const long long evals = pixels * scene.lights;
  steps.begin(4, "the frame on the RTL",
              "the frame on the RTL: " + std::to_string(evals) + " evaluations, cycles counted");
  nlohmann::ordered_json frame = nlohmann::ordered_json::array();
  bool frame_ok = true;
  for (double stall : {0.0, 0.1}) {
    auto h = unit->make_harness();
    cosim::RunOptions ro;
    ro.stall = stall;
    ro.seed = 11;
    ro.progress = progress;
    ro.progress_total = static_cast<std::uint64_t>(evals);
    // The source runs dry on SIGINT, so that a long frame stops within a few cycles.
    const cosim::VectorSource frame_src = cosim::random_source(h->model(), 11, static_cast<std::uint64_t>(evals));
    const auto rr = h->run([&frame_src](std::uint64_t i, cosim::Vector& v) { return !interrupted() && frame_src(i, v); },
                           ro);
    steps.poll();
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
  const std::string frame_failure =
      frame_ok ? "" : "step 4 (the frame on the RTL): Verilator's cycles differ from the cost model's "
                      "estimate, or the RTL from the model (summary.json, cost.frame_on_rtl)";

  // Synthesis of the very RTL just co-simulated (the cache entry's rtl/):
  // Yosys's counts beside the cost model's, the iCE40 mapping, and
  // nextpnr-ice40's fmax where the unit fits an iCE40UP5K; the clock for the
  // hardware times is --clock-mhz, else that fmax.
  double clock_mhz = a.clock_mhz;
  std::string clock_from = clock_mhz > 0 ? "--clock-mhz" : "";
  if (a.synth) {
    steps.begin(5, "synthesis", "synthesis: Yosys, synth_ice40, nextpnr-ice40 where it fits");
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

  steps.begin(6, "error against run time", "error against run time (timed on this CPU)");
  ErrorRuntimeOptions eo;
  eo.clock_mhz = clock_mhz;
  eo.cancelled = cancelled;
  {
    // The RTL's row: the very samples of every material through the verilated
    // unit, checked bit for bit, then timed bare (no scoreboard).
    std::vector<cosim::Vector> vs;
    for (const auto& s : error_runtime_samples(plan, *unit->model(), eo))
      vs.push_back({s.in, s.material, static_cast<std::uint32_t>(s.n_code)});
    auto h = unit->make_harness();
    cosim::RunOptions ro;
    ro.progress = progress;
    ro.progress_total = vs.size();
    const auto rr = h->run(cosim::list_source(vs), ro);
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
    // File names relative to the report directory, so that the script works
    // wherever the directory ends up (run it from there).
    auto g = open_report(dir / "error_runtime.gp");
    g << "# cd to the report directory, then: gnuplot error_runtime.gp\n";
    write_error_runtime_gnuplot(g, "error_runtime.csv", "error_runtime.png", er);
  }
  const bool plotted = shell_ok("cd '" + dir.string() + "' && gnuplot error_runtime.gp >/dev/null 2>&1");

  steps.begin(7, "stability", "stability on stiff and extreme cases");
  const auto st = stability_table(std::max(5, plan.cfg.k_max), plan.cfg.y_frac);
  {
    auto f = open_report(dir / "stability.csv");
    write_stability_csv(f, st);
  }
  std::size_t failed = 0, unexplained = 0;
  for (const auto& r : st) failed += !r.passed(), unexplained += !r.passed() && r.note.empty();
  summary["stability"] = {{"rows", st.size()}, {"failed", failed}, {"unexplained", unexplained}};

  steps.begin(8, "the picture", "rendering the sphere picture");
  {
    const RenderedSpheres pic = render_spheres(*unit->model(), sphere_materials(plan), 256);
    write_png((dir / "spheres.png").string(), pic.image);
    for (const auto& st : pic.stats)
      summary["picture"].push_back({{"material", st.name},
                                    {"fixed_max_ulp", st.fixed_max_ulp},
                                    {"fixed_mean_ulp", st.fixed_mean_ulp},
                                    {"model_max_ulp", st.model_max_ulp}});
  }
  steps.after("writing the reports");

  // A disagreement of RTL and model (or of the cycle count and its estimate)
  // is the run's failure: every report is written, into DIR.failed/.
  Outcome out;
  out.failure = !cosim_failure.empty() ? cosim_failure : frame_failure;
  const std::string dest = out.failure.empty() ? rd.shown() : rd.failed_shown();
  summary["plot"] = plotted ? (fs::path(dest) / "error_runtime.png").string() : "";
  summary["cost"] = {{"multipliers", c.multipliers.size()},
                     {"table_bits", c.table_bits()},
                     {"latency_cycles", c.latency_cycles},
                     {"initiation_interval", c.initiation_interval},
                     {"evaluations_per_frame", pixels * scene.lights},
                     {"frame_cycles_no_stall", c.cycles_for(evals)},
                     {"frame_on_rtl", frame},
                     {"frame_cycles_match", frame_ok}};
  open_report(dir / "summary.json") << summary.dump(2) << "\n";

  std::ostringstream o;
  if (a.json) {
    o << summary.dump(2) << "\n";
    out.screen = o.str();
    return out;
  }
  char b[256];
  o << "lobefx run: " << scene.file << " -> " << dest << "/\n\n";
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
  for (const auto& w : plan.warnings) o << "  warning: " << w.text() << "\n";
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
  out.screen = o.str();
  return out;
}

// A message that starts with the scene's file name does not get it twice.
std::string without_prefix(std::string msg, const std::string& file) {
  if (msg.rfind(file + ": ", 0) == 0) msg.erase(0, file.size() + 2);
  return msg;
}

void run_job(Context& ctx, const RunArgs& a) {
  auto& log = ctx.err;
  Scene scene;
  try {
    scene = a.scene.empty() ? default_scene() : load_scene(a.scene);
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
  Outcome out;
  std::string error;  // a failed run's message, "" for a good one
  int code = 0;
  try {
    out = run_steps(ctx, a, scene, *rd, steps);
    Steps::poll();  // SIGINT after the last step still stops the run
    if (!out.failure.empty()) error = out.failure, code = 1;
  } catch (const Cancelled&) {
    error = steps.label() + ": interrupted (SIGINT)";
    code = 130;
  } catch (const std::exception& e) {
    error = steps.label() + ": " + without_prefix(e.what(), scene.file);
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
    ctx.out << out.screen;
    return;
  }
  // The RTL disagreeing with the model still shows its screen (pointing at DIR.failed/).
  ctx.out << out.screen;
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
  cmd->add_option("scene", args->scene, "scene file (TOML); the built-in scene if omitted");
  cmd->add_option("--out", args->out, "report directory (created)");
  add_whole(cmd, "--samples", args->samples, "samples per material in the width search",
            FlagLimits::kPlanSamplesMin, FlagLimits::kPlanSamplesMax);
  add_whole(cmd, "--cosim-vectors", args->cosim_vectors, "random vectors for the co-simulation",
            std::uint64_t{1}, FlagLimits::kRunCosimVectorsMax);
  cmd->add_option("--cache-dir", args->cache_dir,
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
