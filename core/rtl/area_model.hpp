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

// The unit on an iCE40 (synth_ice40 -dsp), where area is LUTs and DSPs, not
// um^2. SB_MAC16 counted as Yosys's mul2dsp cuts each product (16 x 16 bits
// a DSP, a wider one in 16-bit pieces, a piece with fewer than 11 product
// bits in logic); SB_LUT4 estimated: the adders' and comparisons' bits (a
// LUT and a carry a bit), the pieces' sums, the products left in logic
// (a LUT a partial product bit) and the tables' reads (a LUT per 16 stored
// bits a read), each kind scaled by its fit to synth_ice40's counts of
// named configurations and example plans.
struct Ice40Resources {
  long long mac16 = 0;  // SB_MAC16
  double lut4 = 0;      // SB_LUT4 (estimated)
  long long dff = 0;    // flip-flops the unit keeps
};
Ice40Resources ice40_resources(const UnitConfig& cfg, std::size_t materials);
// The same rules for one a x b product (a + b bits), and the LUT4 of counted
// logic, for blocks that are no unit (the table peer's estimate).
struct Ice40Logic {
  double adder_bits = 0;  // adders and comparisons
  double soft_bits = 0;   // partial product bits of products left in logic
  double sum_bits = 0;    // the sums of a cut product's pieces
  double table_luts = 0;  // table reads: stored bits a read / 16
  double lut4() const;
};
long long ice40_mac16(int a, int b, Ice40Logic& logic);
// The iCE40UP5K's 5280 LUT4 and 8 SB_MAC16; a unit's share of it: the larger
// of its LUT4 and SB_MAC16 shares (over 1: it does not fit).
inline constexpr double kUp5kLuts = 5280, kUp5kDsps = 8;
double up5k_share(const Ice40Resources& r);

}  // namespace lobefx
