#pragma once
// Timing closure: plan a unit for a clock with the delay model, measure the
// plan (synthesis and static timing, given as a callback: this layer runs no
// tool), and where a stage misses the clock put its measured delay in place
// of the model's (TargetModel::stage_delay_factor) and plan again, until the
// measured slack is met or the planner has no cut left that would change
// the pipeline.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "timing_model.hpp"
#include "unit_config.hpp"

namespace lobefx {

// What the flow measured of one planned unit.
struct MeasuredStage {
  PipeStage stage = PipeStage::q;
  double delay_ns = 0;     // its worst register-to-register path
  std::string from, to;    // that path's ends, as the flow names them
};
struct MeasuredTiming {
  std::vector<MeasuredStage> stages;
  double critical_ns = 0;  // the unit's worst path (any stage, the control, the outputs)
  std::string critical_from, critical_to;
};

struct ClosureStage {
  std::string name;           // q, angle, ... (the model's stage names)
  double model_ns = 0;        // the calibrated model's worst piece of the stage
  double corrected_ns = 0;    // the same with the measured factors the plan was made with
  double measured_ns = 0;     // the flow's
};
struct ClosureIteration {
  int iteration = 0;          // 1, 2, ...
  std::string worst_stage;    // the stage with the worst measured delay
  double slack_ns = 0;        // the period less the unit's measured worst path
  PipelineConfig pipeline;    // the plan this iteration measured
  std::vector<ClosureStage> stages;
};
struct ClosureResult {
  bool met = false;
  std::string limit;          // "" when met: the piece that cannot be cut further and by how much it misses
  std::vector<ClosureIteration> iterations;
  PipelinePlan plan;          // the last plan measured
  TargetModel model;          // the model with the measured factors the last plan was made with
};

using MeasurePlan = std::function<MeasuredTiming(const UnitConfig& cfg, int iteration)>;

// cfg's pipeline is replaced by the plans; measure gets each plan's unit.
// At most max_iterations plans are measured.
ClosureResult close_timing(const UnitConfig& cfg, std::size_t materials, const TargetModel& t, double clock_mhz,
                           const MeasurePlan& measure, int max_iterations = 6);

}  // namespace lobefx
