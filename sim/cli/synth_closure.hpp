#pragma once
// synth's timing closure on a standard-cell target (core/rtl/timing_closure.hpp
// with the flow as the measurement): the unit planned for the clock, mapped
// and timed, re-cut where a stage misses, until the clock is met or no cut is
// left.
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "asic_flow.hpp"
#include "timing_closure.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {

struct ClosedSynth {
  ChosenUnit unit;                     // with the last plan's pipeline
  synth::AsicReport report;            // the last plan's mapping, timed at the clock
  std::optional<ClosureResult> closure;  // none: no clock (one mapping at the natural depth)
};

// The unit's RTL in out_dir (rewritten by every iteration), its mapping in
// work_dir. clock_mhz 0: no clock, one mapping; close false: the unit's own
// plan mapped once, timed at the clock (no closure).
ClosedSynth synthesise_closed(ChosenUnit u, const std::string& out_dir, const std::string& work_dir,
                              const std::string& target, double clock_mhz, const synth::AsicOptions& opt,
                              bool close = true);

// The flow's stages as the model's (the lut unit's u_lut is the angle
// stage, a Blinn unit's u_exp the cos stage).
bool model_stage_is(const std::string& model_name, const std::string& instance);

// closure: [{iteration, worst_stage, slack_ns, stages: [{name, model_delay_ns,
// corrected_delay_ns, measured_delay_ns}]}]
nlohmann::ordered_json closure_json(const ClosureResult& c);
void print_closure(const ClosureResult& c, double clock_mhz, std::ostream& o);

}  // namespace lobefx::cli
