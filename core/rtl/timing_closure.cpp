#include "timing_closure.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace lobefx {

namespace {

const StageTiming* stage_of(const TimingEstimate& e, PipeStage s) {
  for (const auto& st : e.stages)
    if (st.name == stage_info(s).name) return &st;
  return nullptr;
}

// The worst piece of a stage in the estimate, "from -> to".
std::string worst_piece(const StageTiming& st) {
  const PieceTiming* w = nullptr;
  for (const auto& p : st.pieces)
    if (!w || p.delay_ns > w->delay_ns) w = &p;
  return w ? w->from + " -> " + w->to : st.name;
}

std::string fmt(const char* f, double a, double b, double c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

ClosureResult close_timing(const UnitConfig& cfg, std::size_t materials, const TargetModel& t, double clock_mhz,
                           const MeasurePlan& measure, int max_iterations) {
  if (max_iterations < 1) throw std::invalid_argument("close_timing: max_iterations must be at least 1");
  const double period = 1e3 / clock_mhz;
  // A piece's register overhead, which the measured factor leaves out: it
  // scales the logic only.
  const double reg = (t.t_reg + t.t_enable) * t.delay_scale;
  ClosureResult r;
  r.model = t;
  r.plan = plan_pipeline(cfg, materials, r.model, clock_mhz);
  for (int it = 1;; ++it) {
    UnitConfig c = cfg;
    c.pipeline = r.plan.pipeline;
    const MeasuredTiming m = measure(c, it);
    const TimingEstimate calibrated = estimate_timing(c, materials, t);
    ClosureIteration ci;
    ci.iteration = it;
    ci.slack_ns = period - m.critical_ns;
    ci.pipeline = c.pipeline;
    double worst = -1;
    for (const auto& ms : m.stages) {
      const StageTiming* a = stage_of(calibrated, ms.stage);
      const StageTiming* b = stage_of(r.plan.estimate, ms.stage);
      if (!a || !b) continue;
      ci.stages.push_back({a->name, a->delay_ns, b->delay_ns, ms.delay_ns});
      if (ms.delay_ns > worst) worst = ms.delay_ns, ci.worst_stage = a->name;
    }
    r.iterations.push_back(ci);
    if (ci.slack_ns >= 0) {
      r.met = true;
      return r;
    }
    // The stages that miss: their measured delay in place of the model's.
    bool corrected = false;
    std::string over;  // the stage that misses most, for the limit
    double over_ns = 0;
    for (const auto& ms : m.stages) {
      if (ms.delay_ns <= period) continue;
      const StageTiming* a = stage_of(calibrated, ms.stage);
      const StageTiming* b = stage_of(r.plan.estimate, ms.stage);
      if (!a || !b) continue;
      if (ms.delay_ns - period > over_ns)
        over_ns = ms.delay_ns - period,
        over = b->name + " (" + (ms.from.empty() ? worst_piece(*b) : ms.from + " -> " + ms.to) + ", " +
               fmt("%.3f ns measured, %.3f ns in the calibrated model", ms.delay_ns, a->delay_ns, 0) + ")";
      const double logic_model = b->delay_ns - reg, logic_measured = ms.delay_ns - reg;
      if (logic_model <= 0 || logic_measured <= logic_model) continue;
      double& f = r.model.stage_delay_factor[static_cast<int>(ms.stage)];
      f *= logic_measured / logic_model;
      corrected = true;
    }
    const std::string miss = fmt("misses the %.3f ns period (%.1f MHz) by %.3f ns", period, clock_mhz, -ci.slack_ns);
    const std::string no_cut = "; with the measured delay the planner has no cut left that shortens it";
    if (over.empty()) {
      r.limit = "the worst path " + m.critical_from + " -> " + m.critical_to + " " + miss +
                " and is in no stage the planner cuts";
      return r;
    }
    if (!corrected) {  // the plan was made with the delays measured: it is as cut as it gets
      r.limit = over + " " + miss + no_cut;
      return r;
    }
    if (it >= max_iterations) {
      r.limit = "not met after " + std::to_string(it) + " iterations: the worst path " + m.critical_from + " -> " +
                m.critical_to + " " + miss + ": " + over;
      return r;
    }
    PipelinePlan next = plan_pipeline(cfg, materials, r.model, clock_mhz);
    if (next.pipeline == r.plan.pipeline) {
      r.limit = over + " " + miss + no_cut;
      return r;
    }
    r.plan = std::move(next);
  }
}

}  // namespace lobefx
