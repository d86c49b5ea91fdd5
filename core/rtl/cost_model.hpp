#pragma once
// Hardware cost of a unit configuration, counted from the datapath description
// in unit_model.hpp and the RTL (hdl/): multipliers by operand width, table and
// constant bits, pipeline register bits.
#include <string>
#include <vector>

#include "unit_config.hpp"

namespace lobefx {

struct Multiplier {
  std::string stage;  // where it sits, e.g. "chord square x" ("... [slice 2/3]" when cut)
  int a_bits, b_bits; // operand widths (b: this slice's, when the pipeline cuts b in slices)
  // The RTL multiplies (r1 - r0) and (c1 - c0) as signed values: there the
  // unsigned fraction operand b carries a zero sign bit, b_bits + 1 wide.
  bool signed_mul = false;
  // The widths synthesis is left with (Yosys $mul after opt/wreduce): b + 1
  // when signed_mul; a material constant operand (s2, coef) spans only the
  // columns between its lowest and its highest bit set in some material
  // (the zero columns above go, those below become a shift).
  int synth_a_bits = 0, synth_b_bits = 0;
  // A multiplier the pipeline cuts into partial products (pipeline_config.hpp,
  // hdl/lobefx_mul_pp.sv) is one entry per slice of b, each a multiplier of
  // its own in the RTL: slice (0-based) of slices.
  int slice = 0, slices = 1;
  Mul mul = Mul::q_square;  // which of the datapath's multipliers (pipeline_config.hpp)
};

// The flip-flops of one register of the RTL (hdl/lobefx_pipe.sv): a cut the
// pipeline takes or a stage's output register.
struct RegisterGroup {
  std::string where;          // "angle.tables" (a cut), "angle.out" (the output register)
  PipeStage stage = PipeStage::q;
  Reg kind = Reg::reg;        // reg, or skid: the data held twice and two valid bits
  int copies = 1;             // the power stages' registers: one per power stage
  long long declared = 0;     // data bits the RTL declares, per copy
  long long kept = 0;         // of those, the bits that vary and are read (synthesis keeps these)
  long long flops() const { return (kept + 1) * copies * (kind == Reg::skid ? 2 : 1); }
  long long flops_declared() const { return (declared + 1) * copies * (kind == Reg::skid ? 2 : 1); }
};

struct UnitCost {
  std::vector<Multiplier> multipliers;
  long long r_table_bits = 0, c_table_bits = 0, material_bits = 0;
  long long table_bits() const { return r_table_bits + c_table_bits + material_bits; }
  // The same tables without their constant columns (a bit equal in every
  // entry is a constant, not storage; one material: all of its word): what a
  // ROM has to hold, and what synthesis keeps (Yosys opt_mem).
  long long r_table_stored_bits = 0, c_table_stored_bits = 0, material_stored_bits = 0;
  long long table_stored_bits() const {
    return r_table_stored_bits + c_table_stored_bits + material_stored_bits;
  }
  // Pipeline flip-flop bits of the RTL (hdl/*.sv, valid bits included) that
  // hold a value which varies: the declared registers less the ones never
  // read (the last power stage's c and k) and less the constant ones (the
  // material fields' bits equal in every material, in every stage they pass;
  // q's low bits when it is an exact left shift of q_full, one of which
  // stays: they are all 1 when q saturates).
  long long register_bits = 0;
  long long register_bits_declared = 0;  // every flip-flop bit the RTL declares
  std::vector<RegisterGroup> registers;  // in datapath order; their flops() sum to register_bits
  int latency_cycles = 0;       // input to output handshake, no stall (DatapathShape::latency)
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
