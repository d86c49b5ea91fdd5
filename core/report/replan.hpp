#pragma once
// The plan's scene planned once more as another whole unit, for the
// recommendation's candidates (hardware_front.hpp) and error_runtime's rows:
// as each kind with a candidate row (kind_report.hpp: "Blinn", cos^n itself,
// no model error against Blinn; "lut unit", the table peer as a real unit,
// with its RTL and the calibrated delay and area model) and "F(a) minimax"
// (every material's scale = "minimax", the scale fitted against Blinn over
// the lobe). plan is empty, with why, where the scene is that unit already or
// the planner refuses it.
#include <optional>
#include <string>
#include <vector>

#include "plan.hpp"

namespace lobefx {

struct Replanned {
  std::string unit;     // the candidate's name
  std::string variant;  // error_runtime's row: "blinn", "minimax", "lut"
  std::optional<Plan> plan;
  std::string why;
};
Replanned replan_kind(const Plan& plan, Lobe kind);
Replanned replan_minimax(const Plan& plan);
// Every re-plan in the candidates' order (kind_report.hpp's ranks).
std::vector<Replanned> replans(const Plan& plan);
inline constexpr int kMinimaxRank = 3;

bool all_minimax(const Scene& s);  // every material has scale = "minimax"

}  // namespace lobefx
