#pragma once
// A plan as JSON: what `lobefx plan --json` prints and `lobefx run` writes.
#include <nlohmann/json.hpp>

#include "plan.hpp"

namespace lobefx::cli {

nlohmann::ordered_json cost_json(const UnitCost& c);
nlohmann::ordered_json plan_json(const Plan& p);
// The delay and area model's estimate (timing_model.hpp): target, fmax_mhz,
// critical_path_ns, critical, area_um2, latency_cycles, stages [{name,
// delay_ns, pieces}], ready_chain {registers, delay_ns}, estimated: true.
nlohmann::ordered_json timing_json(const TimingEstimate& e);
// A pipeline plan: clock_mhz, met, miss, and the registers it takes.
nlohmann::ordered_json pipeline_json(const PipelinePlan& p, const UnitConfig& cfg);
// The plan's warnings (materials it does not serve) as an array of objects
// {material, e2e_max_ulp, limit_ulp, cause, fix, fix_angle, fix_input_bits,
// fix_e2e_max_ulp, fix_goal_ulp, text}; plan_json carries it as "warnings".
nlohmann::ordered_json warnings_json(const Plan& p);

}  // namespace lobefx::cli
