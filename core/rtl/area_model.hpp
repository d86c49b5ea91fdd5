#pragma once
// Area of a unit on a standard-cell target, estimated without synthesis,
// stage by stage and by kind of block.
//
// Each stage's blocks are priced by the block fits of the target's
// calibration (sim/synth/calibration/fit.txt: multipliers, tables, adders,
// comparators by width; a register bit its flip-flop and load-enable mux):
// the "block" areas. A whole stage maps to less than the sum of its blocks
// (constants fold across them, the tables' reads share their decoders, a
// signed square's sign logic is shared): each kind's block area is scaled by
// a factor fitted to the stages' measured areas of the named configurations
// and example plans (sim/synth/calibration/units/, fit_units.py).
#include <cstddef>
#include <vector>

#include "pipeline_config.hpp"
#include "unit_config.hpp"

namespace lobefx {

struct TargetModel;

// The kinds of block, each with its own fitted factor.
enum class AreaKind : int {
  mul,       // unsigned multipliers of two varying operands (q * r, the power chain's p * c)
  cmul,      // multipliers with a material constant operand (s2 * theta2, coef * y, the per-pixel slopes)
  smul,      // signed multipliers of two operands: stage 1's dot products N_i H_i
  interp,    // a table's interpolation: (r1 - r0) * f, its rounding and sum
  table,     // the R and C tables' reads, the material table
  adder,     // adders, subtracters and the roundings on the datapath
  compare,   // comparisons with a constant: saturations, clamps, the power chain's select
  reg,       // flip-flops and their load-enable muxes
  square,    // stage 1's chord squares d_i d_i (one operand: a squarer maps to less)
};
inline constexpr int kAreaKinds = 9;
const char* name(AreaKind k);

struct StageArea {
  PipeStage stage = PipeStage::q;
  double block[kAreaKinds] = {};  // the block fits' sum, um^2 (before the kind's factor)
  double area[kAreaKinds] = {};   // scaled by the kind's factor and the target's area scale
  double total = 0;               // sum of area
  long long register_bits = 0;    // the flip-flops the per-stage mapping keeps in this stage
  long long register_bits_declared = 0;  // every flip-flop the RTL declares in it
};

// Every stage of the unit (normalise only when cfg.normalise), in pipeline order.
std::vector<StageArea> stage_areas(const UnitConfig& cfg, std::size_t materials, const TargetModel& t);

}  // namespace lobefx
