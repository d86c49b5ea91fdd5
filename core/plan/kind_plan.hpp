#pragma once
// The unit kinds' registry, plan layer: what the planner reports of a kind's
// unit (its stage list). The kind itself is core/fixed/unit_kind.hpp's.
#include <vector>

#include "plan.hpp"
#include "unit_kind.hpp"

namespace lobefx {

// What a stage list is drawn from: the plan so far (materials, cfg) and the
// figures derive_plan gathered over the materials.
struct StageContext {
  const Plan& plan;
  AngleMode mode;
  int k_max;
  bool any_normalise;
  double n_pp_max;  // the largest per-pixel n (0: none)
};

std::vector<StageDecision> kind_stages(Lobe l, const StageContext& c);

}  // namespace lobefx
