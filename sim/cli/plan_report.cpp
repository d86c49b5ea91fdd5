#include "plan_report.hpp"

#include "bound_json.hpp"
#include "datapath_shape.hpp"

#include <map>

namespace lobefx::cli {

nlohmann::ordered_json cost_json(const UnitCost& c) {
  nlohmann::ordered_json j;
  std::map<std::string, int> by_width;  // "AxB" -> count
  for (const auto& m : c.multipliers)
    ++by_width[std::to_string(std::max(m.a_bits, m.b_bits)) + "x" +
               std::to_string(std::min(m.a_bits, m.b_bits))];
  j["multipliers"] = c.multipliers.size();
  for (const auto& [w, n] : by_width) j["multipliers_by_width"][w] = n;
  for (const auto& m : c.multipliers)
    j["multiplier_list"].push_back(
        {{"stage", m.stage}, {"a_bits", m.a_bits}, {"b_bits", m.b_bits}, {"signed", m.signed_mul},
         {"synth_a_bits", m.synth_a_bits}, {"synth_b_bits", m.synth_b_bits}});
  j["table_bits"] = c.table_bits();
  j["r_table_bits"] = c.r_table_bits;
  j["c_table_bits"] = c.c_table_bits;
  j["material_bits"] = c.material_bits;
  j["table_stored_bits"] = c.table_stored_bits();
  j["register_bits"] = c.register_bits;
  j["latency_cycles"] = c.latency_cycles;
  j["initiation_interval"] = c.initiation_interval;
  return j;
}

nlohmann::ordered_json warnings_json(const Plan& p) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& w : p.warnings)
    a.push_back({{"material", w.material},
                 {"e2e_max_ulp", w.e2e_max_ulp},
                 {"limit_ulp", w.limit_ulp},
                 {"cause", w.cause},
                 {"fix", w.fix},
                 {"fix_angle", w.fix_angle},
                 {"fix_input_bits", w.fix_input_bits},
                 {"fix_e2e_max_ulp", w.fix_e2e_max_ulp},
                 {"fix_goal_ulp", w.goal_ulp},
                 {"text", w.text()}});
  return a;
}

nlohmann::ordered_json plan_json(const Plan& p) {
  nlohmann::ordered_json j;
  j["scene"] = p.scene.file;
  j["k_max"] = p.cfg.k_max;
  j["angle"] = name(p.cfg.mode);
  j["lobe"] = name(p.cfg.lobe);
  j["q_max"] = p.q_max;
  j["r_range_bits"] = p.cfg.r_range_bits;  // the R table covers q < 2^(1 - r_range_bits)
  j["r_addr_bits"] = p.cfg.r_addr_bits;
  j["c_addr_bits"] = p.cfg.c_addr_bits;
  j["guard_bits"] = p.guard_bits;
  j["input_bits"] = p.cfg.input_bits;
  j["output_bits"] = p.cfg.y_frac;
  j["accuracy_ulps"] = p.scene.accuracy_ulps;
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    const auto& m = p.materials[i];
    const auto& s = p.stats[i];
    j["materials"].push_back({{"name", m.name},
                              {"n", m.n},
                              {"k", m.k},
                              {"k_auto", m.k_auto},
                              {"normalise", m.normalise},
                              {"model_max_delta", m.model_max_delta},
                              {"gran", m.gran},
                              {"q_max", m.q_max},
                              {"datapath_max_ulp", s.datapath_max_ulp},
                              {"arith_max_ulp", s.arith_max_ulp},
                              {"e2e_max_ulp", s.e2e_max_ulp},
                              {"norm_max_rel", s.norm_max_rel},
                              {"per_pixel", m.per_pixel},
                              {"n_lo", m.n_lo},
                              {"fit_max_rel", m.fit_max_rel},
                              {"scale", m.scale},
                              {"scale_fit", m.scale_fit.empty() ? "given" : m.scale_fit},
                              {"max_err_blinn", m.max_err_blinn},
                              {"max_err_blinn_paper", m.max_err_blinn_paper}});
    if (i < p.bounds.size() && !p.bounds[i].not_computed.empty()) {
      j["materials"].back()["bound_not_computed"] = p.bounds[i].not_computed;
    } else if (i < p.bounds.size()) {  // beside the sampled maxima: the bounds over every q code
      auto& jm = j["materials"].back();
      jm["datapath_max_ulp_bound"] = p.bounds[i].datapath_max_ulp_bound;
      jm["e2e_max_ulp_bound"] = p.bounds[i].e2e_max_ulp_bound;
      jm["bound"] = error_bound_json<nlohmann::ordered_json>(p.bounds[i]);
    }
  }
  j["warnings"] = warnings_json(p);
  for (const auto& s : p.stages)
    j["stages"].push_back({{"stage", s.stage}, {"kept", s.kept}, {"why", s.why}});
  for (const auto& t : p.trials)
    j["width_search"].push_back({{"input_bits", t.input_bits},
                                 {"guard_bits", t.guard_bits},
                                 {"r_addr_bits", t.r_addr_bits},
                                 {"c_addr_bits", t.c_addr_bits},
                                 {"datapath_max_ulp", t.datapath_max_ulp},
                                 {"arith_max_ulp", t.arith_max_ulp},
                                 {"e2e_max_ulp", t.e2e_max_ulp},
                                 {"meets", t.meets}});
  j["config"] = p.cfg.describe();
  j["cost"] = cost_json(p.cost);
  j["timing"] = timing_json(p.timing);
  j["timing"]["target_description"] = target_model(p.scene.target).description;
  j["pipeline"] = p.pipeline ? pipeline_json(*p.pipeline, p.cfg) : nlohmann::ordered_json(nullptr);
  UnitConfig def = default_config();
  j["default_unit_cost"] = cost_json(unit_cost(def, def.materials.size()));
  return j;
}

}  // namespace lobefx::cli

namespace lobefx::cli {

nlohmann::ordered_json timing_json(const TimingEstimate& e) {
  nlohmann::ordered_json j;
  j["target"] = e.target;
  j["estimated"] = true;  // the delay and area model's, not synthesis
  j["fmax_mhz"] = e.fmax_mhz;
  j["critical_path_ns"] = e.critical_ns;
  j["critical"] = e.critical;
  j["area_um2"] = e.area_um2;
  j["area_by_kind_um2"] = {{"multipliers", e.multiplier_area_um2}, {"tables", e.table_area_um2},
                           {"registers", e.register_area_um2}, {"adders", e.adder_area_um2}};
  // An FPGA target's area: LUTs and DSPs (area_um2 0).
  j["ice40"] = e.ice40 ? nlohmann::ordered_json{{"lut4", e.ice40->lut4}, {"mac16", e.ice40->mac16},
                                                {"dff", e.ice40->dff}, {"up5k_share", up5k_share(*e.ice40)}}
                       : nlohmann::ordered_json(nullptr);
  j["latency_cycles"] = e.latency_cycles;
  j["ready_chain"] = {{"registers", e.longest_ready_chain}, {"delay_ns", e.control_ns}};
  j["stages"] = nlohmann::ordered_json::array();
  for (const auto& s : e.stages) {
    nlohmann::ordered_json st{{"name", s.name}, {"delay_ns", s.delay_ns}};
    for (const auto& p : s.pieces) st["pieces"].push_back({{"from", p.from}, {"to", p.to}, {"delay_ns", p.delay_ns}});
    // The stage's area by kind, and the block fits' sums before each kind's
    // factor (what sim/synth/calibration/fit_units.py fits the factors to).
    st["area_um2"] = s.area_um2;
    st["register_bits"] = s.area.register_bits;
    st["register_bits_declared"] = s.area.register_bits_declared;
    st["area_by_kind_um2"] = nlohmann::ordered_json::object();
    st["area_blocks_um2"] = nlohmann::ordered_json::object();
    for (int k = 0; k < kAreaKinds; ++k) {
      st["area_by_kind_um2"][name(static_cast<AreaKind>(k))] = s.area.area[k];
      st["area_blocks_um2"][name(static_cast<AreaKind>(k))] = s.area.block[k];
    }
    j["stages"].push_back(st);
  }
  return j;
}

nlohmann::ordered_json pipeline_json(const PipelinePlan& p, const UnitConfig& cfg) {
  nlohmann::ordered_json j;
  j["clock_mhz"] = p.clock_mhz;
  j["met"] = p.met;
  j["miss"] = p.miss;
  j["extra_cycles"] = cfg.pipeline.extra_cycles(shape(cfg).power_stages);
  j["cuts"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kCuts; ++i)
    if (p.pipeline.cut[i] != Reg::none) j["cuts"][cut_info(static_cast<Cut>(i)).name] = name(p.pipeline.cut[i]);
  j["skid_outputs"] = nlohmann::ordered_json::array();
  for (int i = 0; i < kPipeStages; ++i)
    if (p.pipeline.out[i] == Reg::skid) j["skid_outputs"].push_back(stage_info(static_cast<PipeStage>(i)).name);
  j["slices"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kMuls; ++i)
    if (p.pipeline.slices[i] > 1) j["slices"][mul_info(static_cast<Mul>(i)).name] = p.pipeline.slices[i];
  return j;
}

}  // namespace lobefx::cli
