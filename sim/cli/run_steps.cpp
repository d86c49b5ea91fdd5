#include "run_steps.hpp"

#include <algorithm>
#include <chrono>

#include "output_file.hpp"
#include "gate_power.hpp"
#include "frame_picture.hpp"
#include "plan_report.hpp"
#include "report_dir.hpp"
#include "sigint.hpp"
#include "stability.hpp"

namespace lobefx::cli {

namespace fs = std::filesystem;

void Steps::begin(int i, const char* name, const std::string& doing) {
  poll();
  label_ = "step " + std::to_string(i) + " (" + name + ")";
  log_ << "lobefx run: [" << i << "/8] " << doing << " ...\n";
}

void Steps::after(const char* what) {
  poll();
  label_ = what;
}

void Steps::poll() {
  if (interrupted()) throw Cancelled();
}

Plan plan_step(const StepContext& sc, const Scene& scene) {
  PlanOptions po{sc.args.samples, 1};
  po.cancelled = interrupted;
  po.bounds = true;  // quant.csv and plan.json report them
  Plan plan = derive_plan(scene, po);
  for (const auto& w : plan.warnings) sc.log << "lobefx run: warning: " << scene.file << ": " << w.text() << "\n";
  write_file(sc.dir / "plan.json", plan_json(plan).dump(2) + "\n");
  write_file(sc.dir / "config.txt", plan.cfg.describe());
  return plan;
}

void quant_step(const StepContext& sc, const Plan& plan) {
  OutputFile f(sc.dir / "quant.csv");
  f << "material,n,k,datapath_max_ulp,arith_max_ulp,arith_rms_ulp,e2e_max_ulp,e2e_rms_ulp,"
       "model_max_rel,norm_max_rel,datapath_max_ulp_bound,e2e_max_ulp_bound\n";
  for (std::size_t i = 0; i < plan.materials.size(); ++i) {
    const auto& m = plan.materials[i];
    const auto& s = plan.stats[i];
    f << m.name << ',' << m.n << ',' << m.k << ',' << s.datapath_max_ulp << ',' << s.arith_max_ulp << ','
      << s.arith_rms_ulp << ',' << s.e2e_max_ulp << ',' << s.e2e_rms_ulp << ',' << s.model_max_rel << ','
      << s.norm_max_rel << ',';
    // No bound (a texture's n range past the plan's budget): empty cells.
    if (const ErrorBound& b = plan.bounds.at(i); b.not_computed.empty())
      f << b.datapath_max_ulp_bound << ',' << b.e2e_max_ulp_bound;
    else
      f << ',';
    f << '\n';
  }
  f.close();
}

AssetFrame asset_frame_step(const StepContext& sc, const Plan& plan, FrameInfo& info) {
  AssetFrame af;
  af.asset = load_asset(plan.scene.asset);
  for (const auto& w : af.asset.warnings) sc.log << "lobefx run: warning: " << plan.scene.asset << ": " << w << "\n";
  af.frame = build_frame(plan.scene, af.asset);
  for (const auto& w : af.frame.warnings) sc.log << "lobefx run: warning: " << plan.scene.file << ": " << w << "\n";
  const UnitModel unit(plan.cfg);
  af.values = evaluate_frame(plan, unit, af.frame);
  info.source = "asset";
  info.asset = plan.scene.asset;
  info.width = af.frame.width;
  info.height = af.frame.height;
  info.lights = static_cast<int>(af.frame.lights.size());
  info.pixels_hit = static_cast<long long>(af.frame.pixels_hit);
  info.evaluations = static_cast<long long>(af.frame.evals.size());
  info.view = af.frame.view;
  info.light_text = af.frame.lights;
  info.warnings = af.asset.warnings;
  info.warnings.insert(info.warnings.end(), af.frame.warnings.begin(), af.frame.warnings.end());
  info.trace_seconds = af.frame.trace_seconds;
  info.rays = af.frame.rays;
  info.quant = frame_quant(plan, af.frame, af.values);
  OutputFile f(sc.dir / "frame_quant.csv");
  f << "material,evaluations,max_ulp,p999_ulp,mean_ulp\n";
  for (const FrameQuant& q : info.quant)
    f << q.material << ',' << q.evaluations << ',' << q.max_ulp << ',' << q.p999_ulp << ',' << q.mean_ulp << '\n';
  f.close();
  return af;
}

std::shared_ptr<cosim::VerilatedUnit> verilate_step(const StepContext& sc, const Plan& plan) {
  cosim::VerilateOptions vo;
  vo.cache_dir = sc.args.cache_dir;
  std::ostream& log = sc.log;
  vo.progress = [&log](const std::string& line) { log << "lobefx run:       " << line << "\n"; };
  auto unit = cosim::verilate_unit(std::make_shared<const UnitModel>(plan.cfg), vo);
  Steps::poll();
  return unit;
}

CosimStep cosim_step(const StepContext& sc, const std::shared_ptr<cosim::VerilatedUnit>& unit) {
  cosim::CosimOptions co = cosim::cosim_options_for(unit);
  co.progress = sc.progress;
  co.vectors = sc.args.cosim_vectors;
  co.directed = true;
  co.stall = 0.1;
  co.gap = 0.05;
  co.seed = 1;
  co.mismatch_trace = (sc.dir / "cosim_mismatch.fst").string();
  co.hang_trace = (sc.dir / "cosim_hang.fst").string();
  CosimStep s;
  s.result = cosim::run_cosim(co);
  s.unit_dir = unit->dir();
  s.from_cache = unit->from_cache();
  if (s.result.first || s.result.hang) {
    // The trace is written where the run writes; name it where it will be kept.
    std::string rep = (s.result.first ? s.result.first->report() : "") + (s.result.hang ? s.result.hang->report() : "");
    const std::string from = sc.dir.string();
    for (std::size_t at; (at = rep.find(from)) != std::string::npos;) rep.replace(at, from.size(), sc.failed_dir);
    write_file(sc.dir / "cosim_mismatch.txt", rep);
  }
  return s;
}

FrameStep frame_step(const StepContext& sc, const Scene& scene, const Plan& plan, const cosim::VerilatedUnit& unit,
                     const AssetFrame* af) {
  FrameStep f;
  f.pixels = af ? static_cast<long long>(af->frame.pixels_hit) : static_cast<long long>(scene.width) * scene.height;
  f.lights = af ? static_cast<int>(af->frame.lights.size()) : scene.lights;
  f.evaluations = af ? static_cast<long long>(af->frame.evals.size()) : f.pixels * scene.lights;
  const auto evals = static_cast<std::uint64_t>(f.evaluations);
  for (double stall : {0.0, 0.1}) {
    auto h = unit.make_harness();
    cosim::RunOptions ro;
    ro.stall = stall;
    ro.seed = 11;
    ro.progress = sc.progress;
    ro.progress_total = evals;
    // The source runs dry on SIGINT, so that a long frame stops within a few cycles.
    const UnitModel& model = h->model();
    const cosim::VectorSource src =
        af ? cosim::VectorSource([af, &model](std::uint64_t i, cosim::Vector& v) {
          if (i >= af->frame.evals.size()) return false;
          const FrameEval& e = af->frame.evals[i];
          v.in = model.quantize(e.N, e.H);
          v.material = e.material;
          v.n = static_cast<std::uint32_t>(frame_n_code(model, af->frame, i));
          return true;
        })
           : cosim::random_source(h->model(), 11, evals);
    const auto rr = h->run([&src](std::uint64_t i, cosim::Vector& v) { return !interrupted() && src(i, v); }, ro);
    Steps::poll();
    FrameRun run;
    run.stall = stall;
    run.evaluations = rr.outputs;
    run.refused_cycles = rr.blocked_cycles;
    run.cycles_estimated = plan.cost.cycles_for(f.evaluations, static_cast<long long>(rr.blocked_cycles));
    run.cycles_verilator = static_cast<long long>(rr.busy_cycles());
    run.mismatches = rr.mismatches + rr.lost + rr.extra;
    run.match = rr.ok() && run.cycles_verilator == run.cycles_estimated;
    run.sim_seconds = rr.seconds;
    f.runs.push_back(run);
  }
  return f;
}

SynthStep synth_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit) {
  SynthStep s;
  s.report = synth::synthesise(unit.dir() + "/rtl", (sc.dir / "synth").string());
  const UnitCost& c = plan.cost;
  std::vector<std::pair<int, int>> model_w, yosys_w;
  for (const auto& m : c.multipliers) model_w.push_back(std::minmax(m.synth_a_bits, m.synth_b_bits));
  for (const auto& m : s.report.coarse.multipliers) yosys_w.push_back(std::minmax(m.a_bits, m.b_bits));
  std::sort(model_w.begin(), model_w.end());
  std::sort(yosys_w.begin(), yosys_w.end());
  s.multiplier_widths_match = model_w == yosys_w;
  s.table_bits_match = c.table_stored_bits() == s.report.coarse.table_bits();
  s.register_bits_match = c.register_bits == s.report.coarse.register_bits;
  if (plan.scene.target_given && synth::is_asic_target(plan.scene.target)) {
    const double clock = plan.pipeline ? plan.pipeline->clock_mhz : 0;
    s.asic = synth::synthesise_asic(unit.dir() + "/rtl", (sc.dir / "synth" / plan.scene.target).string(),
                                    plan.scene.target, clock > 0 ? std::optional<double>(clock) : std::nullopt);
    const GatePower g = scene_power(plan, *s.asic);
    s.gate_level = g.gate_json();
    s.power = g.power_json();
    s.gate_level_ok = g.gate.ok();
  }
  return s;
}

ClockChoice choose_clock(const RunArgs& a, const Plan& plan, const std::optional<SynthStep>& synth) {
  const double asked = a.clock_mhz > 0 ? a.clock_mhz : plan.scene.clock_mhz.value_or(0);
  const std::string asked_from = a.clock_mhz > 0 ? "--clock-mhz" : "the scene's clock_mhz";
  ClockChoice fmax;
  if (synth && synth->asic)
    fmax = {synth->asic->fmax_mhz, "OpenSTA fmax on " + synth->asic->target};
  else if (synth && synth->report.pnr.status == "placed" && plan.scene.target == "ice40-up5k")
    fmax = {synth->report.pnr.fmax_mhz, "nextpnr-ice40 fmax on " + synth->report.pnr.device};
  else if (synth && synth->report.pnr.status == "placed" && !plan.scene.target_given)
    fmax = {synth->report.pnr.fmax_mhz, "nextpnr-ice40 fmax on " + synth->report.pnr.device};
  else
    fmax = {plan.timing.fmax_mhz, "the delay model's fmax on " + plan.timing.target + " (estimated, no synthesis)", true};
  if (asked > 0 && (fmax.mhz <= 0 || asked <= fmax.mhz)) return {asked, asked_from, false};
  if (asked > 0) fmax.from += ", below " + asked_from;
  return fmax;
}

ErrorRuntimeStep error_runtime_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit,
                                    const ClockChoice& clock, const std::optional<SynthStep>& synth,
                                    const AssetFrame* af, FrameInfo* info) {
  ErrorRuntimeStep s;
  ErrorRuntimeOptions eo;
  if (af) {
    std::vector<std::size_t> in_lobe;
    eo.pairs = frame_samples(plan, af->frame, eo.samples, &in_lobe);
    if (info)
      for (std::size_t i = 0; i < eo.pairs.size(); ++i)
        info->judged.push_back(in_lobe[i] ? "frame (" + std::to_string(in_lobe[i]) + " pairs within its lobe)"
                               : af->frame.materials.at(i).evaluations
                                   ? "sampled (none of its " + std::to_string(af->frame.materials[i].evaluations) +
                                         " frame pairs within its lobe)"
                                   : std::string("sampled (not in the frame)"));
  }
  if (synth && synth->asic && synth->asic->target == plan.timing.target) {  // the flow measured this very unit
    eo.flow_area_um2 = synth->asic->area_um2;
    eo.flow_fmax_mhz = synth->asic->fmax_mhz;
  }
  eo.clock_mhz = clock.mhz;
  eo.clock_from = clock.from;
  eo.frame_evaluations = af ? static_cast<long long>(af->frame.evals.size())
                           : static_cast<long long>(plan.scene.width) * plan.scene.height * plan.scene.lights;
  eo.latency_cycles = plan.cost.latency_cycles;
  eo.cancelled = interrupted;
  {
    // The RTL's row: the very samples of every material through the verilated
    // unit, checked bit for bit, then timed bare (no scoreboard).
    std::vector<cosim::Vector> vs;
    for (const auto& x : error_runtime_samples(plan, *unit.model(), eo))
      vs.push_back({x.in, x.material, static_cast<std::uint32_t>(x.n_code)});
    auto h = unit.make_harness();
    cosim::RunOptions ro;
    ro.progress = sc.progress;
    ro.progress_total = vs.size();
    const auto rr = h->run(cosim::list_source(vs), ro);
    if (!rr.ok())
      throw std::runtime_error("the RTL differs from the model on the error-against-run-time samples" +
                               (rr.first ? ":\n" + rr.first->report() : std::string()));
    const auto t0 = std::chrono::steady_clock::now();
    s.rtl_cycles = h->run_bare(vs);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.rtl_vectors = vs.size();
    s.rtl_ns_per_eval = eo.rtl_ns_per_eval = 1e9 * sec / static_cast<double>(vs.size());
  }
  s.rows = error_runtime(plan, eo);
  {
    OutputFile f(sc.dir / "error_runtime.csv");
    write_error_runtime_csv(f, s.rows);
    f.close();
    OutputFile j(sc.dir / "error_runtime.json");
    write_error_runtime_json(j, s.rows);
    j.close();
  }
  {
    // File names relative to the report directory, so that the script works
    // wherever the directory ends up (run it from there).
    OutputFile g(sc.dir / "error_runtime.gp");
    g << "# cd to the report directory, then: gnuplot error_runtime.gp\n";
    write_error_runtime_gnuplot(g, "error_runtime.csv", "error_runtime.png", s.rows);
    g.close();
    OutputFile ga(sc.dir / "error_area.gp");
    ga << "# cd to the report directory, then: gnuplot error_area.gp\n";
    write_hardware_front_gnuplot(ga, "error_runtime.csv", "error_area.png", s.rows, FrontAxis::area);
    ga.close();
    OutputFile gf(sc.dir / "error_frame.gp");
    gf << "# cd to the report directory, then: gnuplot error_frame.gp\n";
    write_hardware_front_gnuplot(gf, "error_runtime.csv", "error_frame.png", s.rows, FrontAxis::frame);
    gf.close();
  }
  // (every file above closed: gnuplot reads the CSV)
  s.plotted = shell_ok("cd '" + sc.dir.string() + "' && gnuplot error_runtime.gp >/dev/null 2>&1");
  s.plotted_front = shell_ok("cd '" + sc.dir.string() + "' && gnuplot error_area.gp >/dev/null 2>&1") &&
                    shell_ok("cd '" + sc.dir.string() + "' && gnuplot error_frame.gp >/dev/null 2>&1");
  // The whole units for the scene, on the same samples and at the same clock.
  CandidateOptions co;
  co.samples = eo.samples;
  co.clock_mhz = clock.mhz;
  co.flow_area_um2 = eo.flow_area_um2;
  co.flow_fmax_mhz = eo.flow_fmax_mhz;
  co.pairs = eo.pairs;
  co.frame_evaluations = eo.frame_evaluations;
  s.recommendation = recommend(plan, co);
  return s;
}

StabilityStep stability_step(const StepContext& sc, const Plan& plan) {
  const auto st = stability_table(std::max(5, plan.cfg.k_max), plan.cfg.y_frac);
  OutputFile f(sc.dir / "stability.csv");
  write_stability_csv(f, st);
  f.close();
  StabilityStep s;
  s.rows = st.size();
  for (const auto& r : st) s.failed += !r.passed(), s.unexplained += !r.passed() && r.note.empty();
  return s;
}

std::vector<SphereStats> picture_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit,
                                      const AssetFrame* af, ImageStep* image) {
  const RenderedSpheres pic = render_spheres(*unit.model(), sphere_materials(plan), 256);
  write_png((sc.dir / "spheres.png").string(), pic.image);
  if (af) {
    const bool cos_n = plan.cfg.cos_power();
    const FramePicture fp = frame_picture(af->frame, af->values, plan.cfg.y_frac, cos_n ? "cos^n (double)" : "F(a) (double)");
    write_png((sc.dir / "frame.png").string(), fp.image);
    if (image) *image = {"frame.png", fp.vs_blinn, fp.vs_lobe_double};
  } else if (image) {
    // The sphere picture's own panels, over the pixels on the spheres.
    std::vector<std::uint8_t> b, f, u;
    for (std::size_t row = 0; row < pic.stats.size(); ++row)
      for (int j = 0; j < pic.size; ++j)
        for (int i = 0; i < pic.size; ++i)
          if (pic.on_sphere(i, j)) {
            const int r = static_cast<int>(row);
            b.push_back(pic.pixel(r, kPanelBlinn, i, j).r);
            f.push_back(pic.pixel(r, kPanelFMod, i, j).r);
            u.push_back(pic.pixel(r, kPanelFixed, i, j).r);
          }
    *image = {"spheres.png", image_diff(u, b), image_diff(u, f)};
  }
  return pic.stats;
}

RunReport run_steps(const StepContext& sc, const Scene& scene, Steps& steps) {
  RunReport r;
  r.scene_file = scene.file;
  steps.begin(1, "plan", "planning the unit for " + scene.file);
  r.plan = plan_step(sc, scene);
  steps.begin(2, "quantization error", "quantization error per material" +
                                          (scene.asset.empty() ? std::string()
                                                               : " and on the frame of " + scene.asset + " (" +
                                                                     std::to_string(scene.width) + " x " +
                                                                     std::to_string(scene.height) + ", Embree)"));
  quant_step(sc, r.plan);
  std::optional<AssetFrame> af;
  if (!scene.asset.empty()) {
    af = asset_frame_step(sc, r.plan, r.frame_info);
  } else {
    r.frame_info.width = scene.width;
    r.frame_info.height = scene.height;
    r.frame_info.lights = scene.lights;
    r.frame_info.pixels_hit = static_cast<long long>(scene.width) * scene.height;
    r.frame_info.evaluations = r.frame_info.pixels_hit * scene.lights;
  }
  const AssetFrame* afp = af ? &*af : nullptr;
  steps.begin(3, "co-simulation", "co-simulating the scene's unit (RTL verilated at run time)");
  const auto unit = verilate_step(sc, r.plan);
  r.cosim = sc.args.coverage ? coverage_cosim_step(sc, r.plan) : cosim_step(sc, unit);
  steps.begin(4, "the frame on the RTL",
              "the frame on the RTL: " + std::to_string(r.frame_info.evaluations) + " evaluations" +
                  (afp ? " (the asset's pixels)" : "") + ", cycles counted");
  r.frame = frame_step(sc, scene, r.plan, *unit, afp);
  if (sc.args.synth) {
    steps.begin(5, "synthesis", "synthesis: Yosys, synth_ice40, nextpnr-ice40 where it fits");
    r.synth = synth_step(sc, r.plan, *unit);
  }
  r.clock = choose_clock(sc.args, r.plan, r.synth);
  steps.begin(6, "error against run time", "error against run time (timed on this CPU)");
  r.error_runtime = error_runtime_step(sc, r.plan, *unit, r.clock, r.synth, afp, &r.frame_info);
  steps.begin(7, "stability", "stability on stiff and extreme cases");
  r.stability = stability_step(sc, r.plan);
  steps.begin(8, "the picture", afp ? "rendering the sphere picture and the frame" : "rendering the sphere picture");
  r.picture = picture_step(sc, r.plan, *unit, afp, &r.image);
  steps.after("writing the reports");
  // A disagreement of RTL and model (or of the cycle count and its estimate)
  // is the run's failure: every report is written, into DIR.failed/.
  r.dest = r.failure().empty() ? sc.shown_dir : sc.failed_dir;
  if (r.cosim.coverage) place_coverage_report(sc, r.dest, *r.cosim.coverage);
  write_file(sc.dir / "summary.json", to_json(r).dump(2) + "\n");
  return r;
}

}  // namespace lobefx::cli
