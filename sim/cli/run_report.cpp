#include "run_report.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cosim_json.hpp"
#include "plan_report.hpp"

namespace lobefx::cli {

bool FrameStep::ok() const {
  for (const auto& f : runs)
    if (!f.match) return false;
  return true;
}

std::string RunReport::failure() const {
  const auto& c = cosim.result;
  if (!cosim.ok())
    return "step 3 (co-simulation): the RTL and the model disagree (" + std::to_string(c.mismatches) +
           " mismatches, " + std::to_string(c.lost) + " lost, " + std::to_string(c.extra) + " extra of " +
           std::to_string(c.vectors) + " vectors; the first in cosim_mismatch.txt)";
  if (!frame.ok())
    return "step 4 (the frame on the RTL): Verilator's cycles differ from the cost model's "
           "estimate, or the RTL from the model (summary.json, cost.frame_on_rtl)";
  if (synth && !synth->gate_level_ok)
    return "step 5 (synthesis): the gate-level netlist differs from the model (summary.json, gate_level)";
  return "";
}

nlohmann::ordered_json to_json(const RunReport& r) {
  const nlohmann::ordered_json pj = plan_json(r.plan);
  const UnitCost& c = r.plan.cost;
  nlohmann::ordered_json s;
  s["scene"] = r.scene_file;
  for (const char* key : {"k_max", "input_bits", "output_bits"}) s[key] = pj[key];
  s["warnings"] = pj["warnings"];
  s["materials"] = pj["materials"];

  nlohmann::ordered_json cj = cosim_json(r.cosim.result);
  cj.erase("first_mismatch");  // in cosim_mismatch.txt
  cj["unit_dir"] = r.cosim.unit_dir;
  cj["from_cache"] = r.cosim.from_cache;
  s["cosim"] = cj;
  if (r.cosim.coverage) s["coverage"] = cosim::coverage_json(*r.cosim.coverage);

  if (r.synth) {
    const auto& sr = r.synth->report;
    nlohmann::ordered_json sj;
    sj["yosys"] = {{"multipliers", sr.coarse.multipliers.size()},
                   {"table_bits", sr.coarse.table_bits()},
                   {"register_bits", sr.coarse.register_bits}};
    sj["cost_model"] = {{"multipliers", c.multipliers.size()},
                        {"table_bits", c.table_stored_bits()},
                        {"register_bits", c.register_bits}};
    sj["multiplier_widths_match"] = r.synth->multiplier_widths_match;
    sj["table_bits_match"] = r.synth->table_bits_match;
    sj["register_bits_match"] = r.synth->register_bits_match;
    sj["ice40"] = {{"lut4", sr.ice40.lut4}, {"carry", sr.ice40.carry}, {"dff", sr.ice40.dff},
                   {"mac16", sr.ice40.mac16}, {"ram40_4k", sr.ice40.ram40}};
    sj["pnr"] = {{"status", sr.pnr.status}, {"device", sr.pnr.device}, {"reason", sr.pnr.reason}};
    if (sr.pnr.status == "placed") sj["pnr"]["fmax_mhz"] = sr.pnr.fmax_mhz;
    s["synth"] = sj;
  }

  s["clock"] = {{"mhz", r.clock.mhz},
                {"from", r.clock.from.empty() ? "none (give --clock-mhz)" : r.clock.from},
                {"estimated", r.clock.estimated}};
  s["hardware"] = {{"target", r.plan.timing.target},
                   {"model", timing_json(r.plan.timing)},
                   {"pipeline", r.plan.pipeline ? pipeline_json(*r.plan.pipeline, r.plan.cfg) : nlohmann::ordered_json(nullptr)}};
  if (r.synth && r.synth->asic) {
    s["hardware"]["measured"] = synth::to_json(*r.synth->asic);
    s["gate_level"] = r.synth->gate_level;
    s["power"] = r.synth->power;
  }
  if (r.clock.mhz > 0) {
    s["clock"]["ns_per_evaluation"] = 1e3 / r.clock.mhz;
    s["clock"]["frame_seconds_no_stall"] =
        static_cast<double>(c.cycles_for(r.frame.evaluations)) / (r.clock.mhz * 1e6);
  }
  s["rtl_sim"] = {{"vectors", r.error_runtime.rtl_vectors},
                  {"cycles", r.error_runtime.rtl_cycles},
                  {"ns_per_eval", r.error_runtime.rtl_ns_per_eval}};
  s["stability"] = {{"rows", r.stability.rows}, {"failed", r.stability.failed},
                    {"unexplained", r.stability.unexplained}};
  {
    const FrameInfo& fi = r.frame_info;
    nlohmann::ordered_json fj{{"source", fi.source},          {"width", fi.width},
                              {"height", fi.height},          {"lights", fi.lights},
                              {"pixels_hit", fi.pixels_hit},  {"evaluations", fi.evaluations}};
    if (fi.source == "asset") {
      fj["asset"] = fi.asset;
      fj["view"] = fi.view;
      fj["light_sources"] = fi.light_text;
      fj["warnings"] = fi.warnings;
      fj["rays_per_second"] = fi.trace_seconds > 0 ? static_cast<double>(fi.rays) / fi.trace_seconds : 0.0;
      fj["quant"] = nlohmann::ordered_json::array();
      for (const FrameQuant& q : fi.quant)
        fj["quant"].push_back({{"material", q.material},
                               {"evaluations", q.evaluations},
                               {"max_ulp", q.max_ulp},
                               {"p999_ulp", q.p999_ulp},
                               {"mean_ulp", q.mean_ulp}});
      fj["judged_on"] = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < fi.judged.size() && i < r.plan.materials.size(); ++i)
        fj["judged_on"].push_back({{"material", r.plan.materials[i].name}, {"on", fi.judged[i]}});
    }
    s["frame"] = fj;
    auto diff = [](const ImageDiff& d) {
      return nlohmann::ordered_json{{"max_lsb", d.max_lsb},
                                    {"pixels_differing_pct", d.pixels_differing_pct},
                                    {"psnr_db", d.psnr_db ? nlohmann::ordered_json(*d.psnr_db) : nlohmann::ordered_json()}};
    };
    s["image"] = {{"picture", r.image.picture},
                  {"vs_blinn", diff(r.image.vs_blinn)},
                  {"vs_lobe_double", diff(r.image.vs_lobe_double)}};
  }
  for (const auto& st : r.picture)
    s["picture"].push_back({{"material", st.name},
                            {"fixed_max_ulp", st.fixed_max_ulp},
                            {"fixed_mean_ulp", st.fixed_mean_ulp},
                            {"model_max_ulp", st.model_max_ulp}});
  s["plot"] = r.error_runtime.plotted ? (std::filesystem::path(r.dest) / "error_runtime.png").string() : "";
  s["plots_front"] = nlohmann::ordered_json::array();
  if (r.error_runtime.plotted_front)
    for (const char* f : {"error_area.png", "error_frame.png"})
      s["plots_front"].push_back((std::filesystem::path(r.dest) / f).string());

  nlohmann::ordered_json frame = nlohmann::ordered_json::array();
  for (const auto& f : r.frame.runs)
    frame.push_back({{"stall", f.stall},
                     {"evaluations", f.evaluations},
                     {"refused_cycles", f.refused_cycles},
                     {"cycles_estimated", f.cycles_estimated},
                     {"cycles_verilator", f.cycles_verilator},
                     {"mismatches", f.mismatches},
                     {"match", f.match},
                     {"sim_seconds", f.sim_seconds}});
  s["cost"] = {{"multipliers", c.multipliers.size()},
               {"table_bits", c.table_bits()},
               {"latency_cycles", c.latency_cycles},
               {"initiation_interval", c.initiation_interval},
               {"evaluations_per_frame", r.frame.evaluations},
               {"frame_cycles_no_stall", c.cycles_for(r.frame.evaluations)},
               {"frame_on_rtl", frame},
               {"frame_cycles_match", r.frame.ok()}};
  s["recommendation"] = recommendation_json(r.error_runtime.recommendation);
  return s;
}

std::string to_screen(const RunReport& r) {
  const Plan& plan = r.plan;
  const UnitCost& c = plan.cost;
  std::ostringstream o;
  char b[256];
  o << "lobefx run: " << r.scene_file << " -> " << r.dest << "/\n\n";
  std::snprintf(b, sizeof b, "unit: K_MAX %d, input %d bits, output %d bits, %zu multipliers, %lld table bits\n",
                plan.cfg.k_max, plan.cfg.input_bits, plan.cfg.y_frac, c.multipliers.size(), c.table_bits());
  o << b;
  for (const auto& s : plan.stages)
    if (!s.kept) o << "  left out: " << s.stage << " (" << s.why << ")\n";
  o << "\nmaterial          n    k   datapath ulp  arith ulp  e2e ulp  F(a) epicenter delta  scale a  vs Blinn (a = 0.95)\n";
  for (std::size_t i = 0; i < plan.materials.size(); ++i) {
    const auto& m = plan.materials[i];
    const auto& s = plan.stats[i];
    std::snprintf(b, sizeof b, "%-12s %7g %4d %13.3f %10.3f %8.3f %21.4f %8.4f  %.4g (%.4g)\n", m.name.c_str(), m.n,
                  m.k, s.datapath_max_ulp, s.arith_max_ulp, s.e2e_max_ulp, m.model_max_delta, m.scale, m.max_err_blinn,
                  m.max_err_blinn_paper);
    o << b;
  }
  for (const auto& w : plan.warnings) o << "  warning: " << w.text() << "\n";
  o << "\nerror against run time (max |value - Blinn|, CPU ns/eval), Pareto front:\n";
  for (const auto& row : r.error_runtime.rows)
    if (row.pareto) {
      std::snprintf(b, sizeof b, "  %-12s %-8s %-18s %10.3g  %8.1f ns\n", row.material.c_str(), row.evaluator.c_str(),
                    row.variant.c_str(), row.max_err_blinn, row.cpu_ns);
      o << b;
    }
  o << "\nhardware front (max |value - Blinn| against area; the flow's area where it ran, else the model's):\n";
  for (const auto& row : r.error_runtime.rows)
    if (row.hw_pareto) {
      std::snprintf(b, sizeof b, "  %-12s %-8s %-24s %10.3g  %8.4f mm2 (%s), fmax %.1f MHz\n", row.material.c_str(),
                    row.evaluator.c_str(), row.variant.c_str(), row.max_err_blinn, row.area_um2 * 1e-6,
                    row.area_from.c_str(), row.fmax_mhz);
      o << b;
    }
  const auto& cs = r.cosim.result;
  std::snprintf(b, sizeof b,
                "\nRTL co-simulation (the %s's unit, 10%% back-pressure, 5%% input gaps): %llu vectors, "
                "%llu mismatches, %llu lost, %llu extra; latency %llu cycles, %.3f results/cycle\n",
                cs.config.c_str(), static_cast<unsigned long long>(cs.vectors),
                static_cast<unsigned long long>(cs.mismatches), static_cast<unsigned long long>(cs.lost),
                static_cast<unsigned long long>(cs.extra), static_cast<unsigned long long>(cs.latency_cycles),
                cs.throughput);
  o << b;
  if (const auto& cv = r.cosim.coverage) {
    std::snprintf(b, sizeof b,
                  "coverage of the RTL over it (Verilator): line %.6g %%, branch %.6g %%, toggle %.6g %% "
                  "(%zu holes%s; %s)\n",
                  cv->line.pct(), cv->branch.pct(), cv->toggle.pct(), cv->holes.size(),
                  cv->stale_waivers.empty() ? "" : ", waivers that do not hold", cv->html.c_str());
    o << b;
  }
  std::snprintf(b, sizeof b, "\nstability: %zu cases, %zu failed checks, all explained: %s\n", r.stability.rows,
                r.stability.failed, r.stability.unexplained ? "NO" : "yes");
  o << b;
  const FrameInfo& fi = r.frame_info;
  if (fi.source == "asset") {
    std::snprintf(b, sizeof b,
                  "frame: the asset, %d x %d, %d lights: %lld pixels on it, %lld evaluations (N.L > 0) = %lld cycles at "
                  "one per clock plus %d of latency (no stall)\n",
                  fi.width, fi.height, fi.lights, fi.pixels_hit, fi.evaluations, c.cycles_for(r.frame.evaluations),
                  c.latency_cycles);
    o << b << "  " << fi.asset << ": " << fi.view << "\n";
    for (const auto& l : fi.light_text) o << "  " << l << "\n";
    o << "  quantization error on the frame's own pairs, |y - lobe| in output ulps (the sampled e2e max beside):\n";
    for (std::size_t i = 0; i < fi.quant.size(); ++i) {
      const FrameQuant& q = fi.quant[i];
      const double sampled = i < plan.stats.size() ? plan.stats[i].e2e_max_ulp : 0;
      std::snprintf(b, sizeof b, "    %-28s %10zu evals  max %7.3f  p99.9 %7.3f  mean %7.4f", q.material.c_str(),
                    q.evaluations, q.max_ulp, q.p999_ulp, q.mean_ulp);
      o << b;
      if (i < plan.stats.size()) {
        std::snprintf(b, sizeof b, "  (sampled %7.3f)", sampled);
        o << b;
      }
      o << "\n";
    }
    o << "  error against run time and the recommendation judged on:";
    for (std::size_t i = 0; i < fi.judged.size() && i < plan.materials.size(); ++i)
      o << (i ? "; " : " ") << plan.materials[i].name << ": " << fi.judged[i];
    o << "\n";
  } else {
    std::snprintf(b, sizeof b,
                  "frame: %lld pixels x %d lights = %lld evaluations = %lld cycles at one per clock "
                  "plus %d of latency (no stall)\n",
                  r.frame.pixels, r.frame.lights, r.frame.evaluations, c.cycles_for(r.frame.evaluations),
                  c.latency_cycles);
    o << b;
  }
  for (const auto& f : r.frame.runs) {
    std::snprintf(b, sizeof b, "  on the RTL, %s: %lld cycles estimated, %lld counted by Verilator: %s\n",
                  f.stall == 0 ? "downstream always ready" : "downstream refusing 10% of cycles", f.cycles_estimated,
                  f.cycles_verilator, f.match ? "equal" : "DIFFERENT");
    o << b;
  }
  {
    auto diff = [](const ImageDiff& d) {
      char t[160];
      std::snprintf(t, sizeof t, "max %d LSB, %.3f %% of pixels differ, PSNR %s", d.max_lsb, d.pixels_differing_pct,
                    d.psnr_db ? (std::to_string(*d.psnr_db).substr(0, 6) + " dB").c_str() : "infinite (equal)");
      return std::string(t);
    };
    o << "picture (" << r.image.picture << ", 8-bit): the unit against Blinn " << diff(r.image.vs_blinn)
      << "; against its own lobe in double " << diff(r.image.vs_lobe_double) << "\n";
  }
  if (r.synth) {
    const auto& sr = r.synth->report;
    o << "\nsynthesis (Yosys on the co-simulated RTL): " << sr.coarse.multipliers.size() << " multipliers, "
      << sr.coarse.table_bits() << " table bits, " << sr.coarse.register_bits << " register bits; cost model "
      << (r.synth->agrees() ? "agrees on every figure" : "DIFFERS (see summary.json)") << "\n  iCE40: "
      << sr.ice40.lut4 << " LUT4, " << sr.ice40.carry << " carry, " << sr.ice40.dff << " DFF, " << sr.ice40.mac16
      << " MAC16; nextpnr-ice40: ";
    if (sr.pnr.status == "placed")
      o << "placed on " << sr.pnr.device << ", fmax " << sr.pnr.fmax_mhz << " MHz\n";
    else
      o << sr.pnr.status << " (" << sr.pnr.reason << ")\n";
  }
  {
    // The unit's hardware figures: measured by the flow when it ran, else the model's (marked).
    const auto& t = r.plan.timing;
    const bool meas = r.synth && r.synth->asic;
    const double area = meas ? r.synth->asic->area_um2 : t.area_um2, fmax = meas ? r.synth->asic->fmax_mhz : t.fmax_mhz;
    char area_text[120];
    if (t.ice40 && !meas)
      std::snprintf(area_text, sizeof area_text, "%.0f LUT4, %lld SB_MAC16 (%.2f of a UP5K)", t.ice40->lut4,
                    t.ice40->mac16, up5k_share(*t.ice40));
    else
      std::snprintf(area_text, sizeof area_text, "%.3f mm2", area * 1e-6);
    std::snprintf(b, sizeof b, "\nhardware on %s (%s): area %s, fmax %.1f MHz, latency %d cycles",
                  t.target.c_str(), meas ? "Yosys and OpenSTA" : "the delay and area model's estimate, no synthesis",
                  area_text, fmax, c.latency_cycles);
    o << b;
    if (r.plan.pipeline) {
      std::snprintf(b, sizeof b, ", pipelined to %.1f MHz (%s)", r.plan.pipeline->clock_mhz,
                    r.plan.pipeline->met ? "the model meets it" : r.plan.pipeline->miss.c_str());
      o << b;
    }
    if (meas && r.synth->asic->slack_ns) {
      std::snprintf(b, sizeof b, "; slack %.3f ns at %.1f MHz", *r.synth->asic->slack_ns, *r.synth->asic->clock_mhz);
      o << b;
    }
    o << "\n";
  }
  if (r.clock.mhz > 0) {
    std::snprintf(b, sizeof b, "clock %.2f MHz (%s): %.2f ns per evaluation, latency %.1f ns, %.3f ms per frame (no stall)\n",
                  r.clock.mhz, r.clock.from.c_str(), 1e3 / r.clock.mhz, 1e3 * c.latency_cycles / r.clock.mhz,
                  1e3 * static_cast<double>(c.cycles_for(r.frame.evaluations)) / (r.clock.mhz * 1e6));
  } else {
    std::snprintf(b, sizeof b, "clock: no estimate (the unit does not fit an iCE40UP5K; give --clock-mhz)\n");
  }
  o << b;
  o << "\nreports: plan.json config.txt quant.csv error_runtime.csv error_runtime.json"
    << (r.error_runtime.plotted ? " error_runtime.png" : "")
    << (r.error_runtime.plotted_front ? " error_area.png error_frame.png" : "") << " stability.csv spheres.png"
    << (fi.source == "asset" ? " frame.png frame_quant.csv" : "") << " summary.json"
    << (r.cosim.coverage ? " coverage/" : "") << "\n";
  o << "\n" << recommendation_text(r.error_runtime.recommendation);
  return o.str();
}

}  // namespace lobefx::cli
