#pragma once
// Toggle bits that cannot toggle, proven by Yosys on the unit's RTL (the
// cache entry's rtl/): the design is flattened with its tables mapped to
// logic (memory_map) and optimised (opt, no use of undefined values). A bit
// is constant when its net is tied to a constant there; or when a SAT proof
// (sat -seq 1 over the bit's input cone, stopping at registers, whose
// outputs are then free: every state, not only the reachable ones) shows it
// equal to 0, or to 1, for every input. A register bit is proven through
// its data input (a data register holds an earlier value of it). These are
// constants of the unit: a padding bit, a sign that a square cannot have, a
// field equal in every material, a difference that the table's slope bounds.
// Only toggle points that simulation left uncovered are tried.
#include <string>
#include <vector>

#include "coverage.hpp"

namespace lobefx::cosim {

// The toggle points of `toggles` that simulation left uncovered: each one's
// net, and those proven constant with how ("tied to 0 (Yosys ...)", "1 for
// every input vector (Yosys SAT)", with ", through registers" when it is).
// `toggles` are all of the unit's (the covered ones give the struct fields'
// widths). rtl_dir holds the unit's lobefx.f (the package first); Yosys's
// scripts and logs go into work_dir. std::runtime_error naming Yosys's log
// when it fails.
ToggleNets analyse_toggles(const std::string& rtl_dir, const std::string& top, const std::vector<CoveragePoint>& toggles,
                           const std::string& work_dir);

}  // namespace lobefx::cosim
