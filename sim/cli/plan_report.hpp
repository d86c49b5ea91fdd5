#pragma once
// A plan as JSON: what `lobefx plan --json` prints and `lobefx run` writes.
#include <nlohmann/json.hpp>

#include "plan.hpp"

namespace lobefx::cli {

nlohmann::ordered_json cost_json(const UnitCost& c);
nlohmann::ordered_json plan_json(const Plan& p);
// The plan's warnings (materials it does not serve) as an array of objects
// {material, e2e_max_ulp, limit_ulp, cause, fix, fix_angle, fix_input_bits,
// fix_e2e_max_ulp, fix_goal_ulp, text}; plan_json carries it as "warnings".
nlohmann::ordered_json warnings_json(const Plan& p);

}  // namespace lobefx::cli
