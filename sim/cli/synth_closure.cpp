#include "synth_closure.hpp"

#include <algorithm>
#include <cstdio>

namespace lobefx::cli {

bool model_stage_is(const std::string& model_name, const std::string& instance) {
  return instance == "u_" + model_name || (model_name == "angle" && instance == "u_lut") ||
         (model_name == "cos" && instance == "u_exp");
}

namespace {

MeasuredTiming measured(const synth::AsicReport& r) {
  MeasuredTiming m;
  m.critical_ns = r.critical.delay_ns;
  m.critical_from = r.critical.from;
  m.critical_to = r.critical.to;
  for (int i = 0; i < kPipeStages; ++i) {
    const auto s = static_cast<PipeStage>(i);
    std::optional<MeasuredStage> w;
    for (const auto& st : r.stages)
      if (st.registers > 0 && model_stage_is(stage_info(s).name, st.name) && (!w || st.worst.delay_ns > w->delay_ns))
        w = MeasuredStage{s, st.worst.delay_ns, st.worst.from, st.worst.to};
    if (w) m.stages.push_back(*w);
  }
  return m;
}

}  // namespace

ClosedSynth synthesise_closed(ChosenUnit u, const std::string& out_dir, const std::string& work_dir,
                              const std::string& target, double clock_mhz, const synth::AsicOptions& opt,
                              bool close) {
  ClosedSynth c;
  if (!(clock_mhz > 0) || !close) {
    write_rtl_dir(u, out_dir);
    c.report = synth::synthesise_asic(out_dir, work_dir, target,
                                      clock_mhz > 0 ? std::optional<double>(clock_mhz) : std::nullopt, opt);
    c.unit = std::move(u);
    return c;
  }
  const TargetModel& tm = target_model(u.target);
  UnitConfig base = u.cfg;
  auto measure = [&](const UnitConfig& cfg, int) {
    ChosenUnit v = u;
    v.cfg = cfg;
    write_rtl_dir(v, out_dir);
    c.report = synth::synthesise_asic(out_dir, work_dir, target, clock_mhz, opt);
    return measured(c.report);
  };
  c.closure = close_timing(base, u.materials, tm, clock_mhz, measure);
  u.cfg.pipeline = c.closure->plan.pipeline;
  u.pipeline = c.closure->plan;
  u.timing = estimate_timing(u.cfg, u.materials, tm);  // the calibrated model's, beside the flow's
  c.unit = std::move(u);
  return c;
}

nlohmann::ordered_json closure_json(const ClosureResult& c) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& it : c.iterations) {
    nlohmann::ordered_json s = nlohmann::ordered_json::array();
    for (const auto& st : it.stages)
      s.push_back({{"name", st.name},
                   {"model_delay_ns", st.model_ns},
                   {"corrected_delay_ns", st.corrected_ns},
                   {"measured_delay_ns", st.measured_ns}});
    a.push_back({{"iteration", it.iteration}, {"worst_stage", it.worst_stage}, {"slack_ns", it.slack_ns}, {"stages", s}});
  }
  return a;
}

void print_closure(const ClosureResult& c, double clock_mhz, std::ostream& o) {
  char b[256];
  std::snprintf(b, sizeof b, "\ntiming closure at %.1f MHz: %s after %zu iteration%s\n", clock_mhz,
                c.met ? "met" : "not met", c.iterations.size(), c.iterations.size() == 1 ? "" : "s");
  o << b;
  for (const auto& it : c.iterations) {
    std::snprintf(b, sizeof b, "  iteration %d: worst stage %s, slack %+.3f ns;", it.iteration, it.worst_stage.c_str(),
                  it.slack_ns);
    o << b;
    for (const auto& st : it.stages) {
      std::snprintf(b, sizeof b, " %s %.2f/%.2f", st.name.c_str(), st.model_ns, st.measured_ns);
      o << b;
    }
    o << " (model/measured ns)\n";
  }
  if (!c.met) o << "  the limit: " << c.limit << "\n";
}

}  // namespace lobefx::cli
