#pragma once
// Toggle bits that cannot toggle, proven by Yosys on the unit's RTL (the
// cache entry's rtl/): the design is flattened with its tables mapped to
// logic (memory_map) and optimised (opt, no use of undefined values). A bit
// is constant when its net is tied to a constant there (a register's
// output when its input is); or when a SAT proof shows it equal to 0, or to
// 1, for every input vector: sat -seq 1 over the bit's input cone with
// lobefx_pipe's data registers (d_q, s_d) mapped onto wires (each holds a
// value its input had, and a stage reads the registers of one vector) and
// the handshake's state (v_q, s_q) free. These are constants of the unit: a
// padding bit, a sign that a square cannot have, a field equal in every
// material, a difference that the table's slope bounds, a top bit that a
// saturation upstream keeps 0. Only toggle points that simulation left
// uncovered are tried.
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
