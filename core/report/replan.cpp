#include "replan.hpp"

#include <algorithm>
#include <utility>

#include "kind_report.hpp"

namespace lobefx {

bool all_minimax(const Scene& s) {
  return std::all_of(s.materials.begin(), s.materials.end(),
                     [](const SceneMaterial& m) { return m.scale_fit == "minimax"; });
}

Replanned replan_kind(const Plan& plan, Lobe kind) {
  const KindCandidate& k = kind_candidate(kind);
  Replanned r{k.unit ? k.unit : name(kind), k.variant, std::nullopt, ""};
  if (plan.cfg.lobe == kind) {
    r.why = std::string("the plan's unit is ") + k.self;
    return r;
  }
  // The scene's own check (parse_scene refuses a per-pixel n for a kind with
  // a table per fixed n), as a Scene built here does not pass through it.
  if (datapath_of(kind).table_lobe)
    for (const auto& m : plan.scene.materials)
      if (m.per_pixel) {
        r.why = "material '" + m.name + "': n: a number with lobe = \"" + name(kind) +
                "\" (one table per fixed n: no per-pixel n)";
        return r;
      }
  Scene s = plan.scene;
  s.lobe = kind;
  try {
    r.plan = derive_plan(s);
  } catch (const std::exception& e) {  // e.g. a clock the planner cannot pipeline the unit to
    r.why = e.what();
  }
  return r;
}

Replanned replan_minimax(const Plan& plan) {
  Replanned r{"F(a) minimax", "minimax", std::nullopt, ""};
  if (const char* why = kind_candidate(plan.cfg.lobe).no_minimax) {
    r.why = why;
    return r;
  }
  if (all_minimax(plan.scene)) {
    r.why = "every material has scale = \"minimax\" already (F(a) tuned)";
    return r;
  }
  Scene s = plan.scene;
  for (auto& m : s.materials) m.scale_fit = "minimax";
  try {
    r.plan = derive_plan(s);
  } catch (const std::exception& e) {
    r.why = e.what();
  }
  return r;
}

std::vector<Replanned> replans(const Plan& plan) {
  std::vector<std::pair<int, Replanned>> v{{kMinimaxRank, replan_minimax(plan)}};
  for (const Lobe l : all_kinds())
    if (kind_candidate(l).unit) v.emplace_back(kind_candidate(l).rank, replan_kind(plan, l));
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Replanned> out;
  for (auto& [rank, r] : v) out.push_back(std::move(r));
  return out;
}

}  // namespace lobefx
