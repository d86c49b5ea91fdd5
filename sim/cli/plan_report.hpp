#pragma once
// A plan as JSON: what `lobefx plan --json` prints and `lobefx run` writes.
#include <nlohmann/json.hpp>

#include "plan.hpp"

namespace lobefx::cli {

nlohmann::ordered_json cost_json(const UnitCost& c);
nlohmann::ordered_json plan_json(const Plan& p);

}  // namespace lobefx::cli
