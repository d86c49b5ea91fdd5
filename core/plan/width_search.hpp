#pragma once
// The planner's width search (plan.hpp's derive_plan): the unit's input
// width, guard bits and R and C tables, measured with the model's own error
// analysis on every material of the scene.
//
// In order: the smallest guard that meets the datapath target (against F(a)
// of the angle the unit's exact q implies: the quantized inputs' length
// error is the upstream's, no internal width removes it) at the widest input
// allowed, with the input width free also twice the target end to end; then
// the narrowest input that keeps both; then the smallest R and C tables.
// The result is confirmed on kConfirmFactor times as many fresh samples (a
// datapath miss grows the tables back, then costs a guard bit; an end-to-end
// miss an input bit).
//
// Where that finds nothing, the search goes on rather than fail: tables at
// the most address bits the model takes (the sized ones stop at 12), and,
// where no input up to 30 bits brings the end-to-end error within twice the
// target (dot mode's length error at a large n, a 24-bit output), the widest
// input with the datapath target alone (the plan's warnings then name the
// materials, the cause and the fix). Widths the model cannot build count as
// a miss. It fails (PlanError) only where no width meets the datapath target.
#include <cstddef>
#include <functional>
#include <vector>

#include "plan.hpp"

namespace lobefx {

struct Widths {
  int in_bits = 0, guard = 0;
  int r_addr = 0, c_addr = 0;  // table address bits; 0: as sized
  bool wide = false;           // sized tables at the most address bits the model takes
};

struct WidthSearch {
  Widths widths;
  std::vector<WidthTrial> trials;  // in order tried
  std::vector<QuantStats> stats;   // per material, at the widths (on the confirmation's samples)
  // The input width free, no input up to its widest met twice the target end
  // to end: widths.in_bits is the widest, chosen for the datapath target alone.
  bool e2e_unmet = false;
};

// The most guard bits the search tries.
inline constexpr int kGuardMax = 12;

// config_for: the unit at some widths (no materials); materials: the scene's,
// in order. PlanError names the scene's file (and the material where one fails).
WidthSearch search_widths(const Scene& scene, const std::vector<PlannedMaterial>& materials,
                          const std::function<UnitConfig(const Widths&)>& config_for, const PlanOptions& opt);

}  // namespace lobefx
