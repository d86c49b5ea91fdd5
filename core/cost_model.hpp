#pragma once
// Hardware cost of a unit configuration, counted from the datapath description
// in unit_model.hpp: multipliers by operand width, table and constant bits.
#include <string>
#include <vector>

#include "unit_config.hpp"

namespace lobefx {

struct Multiplier {
  std::string stage;  // where it sits, e.g. "chord square x"
  int a_bits, b_bits; // operand widths
};

struct UnitCost {
  std::vector<Multiplier> multipliers;
  long long r_table_bits = 0, c_table_bits = 0, material_bits = 0;
  long long table_bits() const { return r_table_bits + c_table_bits + material_bits; }
  int latency_cycles = 0;       // input to output handshake, no stall (rtl_latency)
  int initiation_interval = 1;  // the pipeline takes one input per clock
  // Cycles from the first input to the last result (both counted) for
  // `evaluations` offered back to back: one per clock, the last result
  // latency cycles after the last input, and one more for every cycle the
  // downstream refuses a result (the pipeline is full then, so it all waits).
  long long cycles_for(long long evaluations, long long refused_cycles = 0) const {
    return evaluations + latency_cycles + refused_cycles;
  }
};

// materials: how many the unit's table holds (1: constants, no table).
UnitCost unit_cost(const UnitConfig& cfg, std::size_t materials);

}  // namespace lobefx
