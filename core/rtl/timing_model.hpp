#pragma once
// Delay and area of a unit on a synthesis target, estimated without
// synthesis from a model calibrated by static timing of small blocks on the
// target's library (sim/synth/calibration/: the blocks, the flow, the fits),
// and the pipeline planner that cuts the stages to a clock with it.
//
// Every stage is a chain of segments between the cut points of
// pipeline_config.hpp (a table read, a difference, a multiplier's partial
// products, their sums in groups, the groups' sum, a rounding and
// saturation). A segment's delay comes
// from the block fits (multiplier, adder, comparator, table by width); each
// stage's chain is scaled so that at the natural depth it equals the
// stage-level composition of the same fits, which was checked against the
// stages' measured delays. A register piece costs clock-to-Q + setup + the
// load-enable mux. The ready chain (!valid || ready, through every register
// up to a skid buffer or the output) costs a base and a step per register.
#include <optional>
#include <string>
#include <vector>

#include "area_model.hpp"
#include "cost_model.hpp"
#include "unit_config.hpp"

namespace lobefx {

// One target's coefficients. Delays in ns (including clock-to-Q + setup
// where noted), areas in um^2; for the FPGA, LUT-logic delays scaled.
struct TargetModel {
  std::string target;       // asic-osu018, ...
  std::string description;  // what the figures are, where they come from
  bool calibrated = true;   // false: scaled from another library's fits
  double delay_scale = 1;   // times every delay (a library scaled from osu018)
  double area_scale = 1;
  // Delay fits, reg -> reg including t_reg: d = c0 + c1 * log2(...).
  double mul_c0, mul_c1;    // unsigned W1 x W2, W = sqrt(W1 W2)
  double smul_c0, smul_c1;  // signed x unsigned
  double add_c0, add_c1;    // W + W -> W + 1
  double cmpc_c0, cmpc_c1;  // compare with a constant
  double shr_c0, shr_c1;    // W-bit rnd(a, s): a + 2^(s-1), then >> s (s variable; the exp stage's end)
  double rom_c0, rom_ca, rom_cd;  // 2^A + 1 entries x D bits: c0 + ca A + cd log2 D
  double romi_c0, romi_ca, romi_cd;  // a table read with interpolation: c0 + ca A + cd log2 max(D, S)
  double t_reg;             // clock-to-Q + setup
  double t_enable;          // the load-enable mux in front of a pipeline register
  double power_mux;         // a power stage's "k >= j ? product : p" select
  double ctrl_c0, ctrl_c1;  // the ready chain: c0 + c1 * registers in it
  double sum_step;          // a partial product past the second in their sum
  double chain_product = 1; // the part of q * r's delay that adds after the R table's read in one piece
  double plan_margin;
  bool slices = true;       // false: multipliers stay whole (the iCE40's SB_MAC16: a slice is one more DSP)       // the planner cuts to the period less this fraction (the model's error)
  // The iCE40's SB_MAC16: a product of up to 16 x 16 bits and 11 or more
  // (Yosys's mul2dsp for synth_ice40 -dsp) costs dsp_ns (the target's ns,
  // not scaled) whatever its width; 0: multipliers are logic.
  double dsp_ns = 0;
  // The planner always takes the cuts after the table reads and after every
  // product, registers the iCE40 has anyway: synth_ice40's memory_dff moves
  // the register before a LUT ROM past it otherwise, and ice40_dsp packs a
  // register at a product into its SB_MAC16 (without one, the DSP's clock is
  // tied off and nextpnr leaves its paths out of the clock's fmax).
  bool block_regs = false;
  // Area is LUTs and DSPs (an FPGA: area_model.hpp's ice40_resources), the
  // um^2 fits unused (area_scale 0).
  bool fpga_resources = false;
  // Area fits (combinational, um^2).
  double mul_a2, mul_a1;    // a2 W1 W2 + a1 (W1 + W2)
  double smul_a2, smul_a1;
  double add_a1;            // per bit
  double cmpc_a1;           // per bit
  double rom_a0, rom_ae, rom_ad;  // a0 (2^A)^ae D^ad per read
  double romi_a0, romi_aa, romi_ad, romi_as;  // a table read with interpolation: a0 (2^A)^aa D^ad S^as
  double flop_area;         // a register bit: the flip-flop and its load-enable mux
  // Each kind's measured area against its blocks' fits (area_model.hpp),
  // fitted to the stages of the named configurations and example plans.
  double area_factor[kAreaKinds] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  // Timing closure (timing_closure.hpp): each stage's logic delays times
  // this, the measured delay of a stage in place of the model's; 1 in the
  // calibrated model.
  double stage_delay_factor[kPipeStages] = {1, 1, 1, 1, 1, 1};
};

// The targets with a model; std::invalid_argument naming the allowed ones.
const std::vector<TargetModel>& target_models();
const TargetModel& target_model(const std::string& target);

struct PieceTiming {
  std::string from, to;  // the cut or register names bounding it ("in" for the stage input)
  double delay_ns = 0;   // the register-to-register period it needs
};
struct StageTiming {
  std::string name;      // q, angle, scale, cos, power, norm
  double delay_ns = 0;   // its worst piece
  std::vector<PieceTiming> pieces;
  double area_um2 = 0;
  StageArea area;        // its area by kind (area_model.hpp)
};

struct TimingEstimate {
  std::string target;
  std::vector<StageTiming> stages;
  double control_ns = 0;       // the longest ready chain
  int longest_ready_chain = 0; // registers in it
  double critical_ns = 0;      // max of the stages and the control
  std::string critical;        // "angle" (a stage) or "ready chain"
  double fmax_mhz = 0;
  double area_um2 = 0;         // the whole unit
  // Area by kind, for the cross-check against synthesis (multipliers: the
  // tables' interpolations included; adders: the comparisons included).
  double multiplier_area_um2 = 0, table_area_um2 = 0, register_area_um2 = 0, adder_area_um2 = 0;
  int latency_cycles = 0;
  // On an FPGA target (fpga_resources): its LUTs and DSPs, area_um2 0.
  std::optional<Ice40Resources> ice40;
};

TimingEstimate estimate_timing(const UnitConfig& cfg, std::size_t materials, const TargetModel& t);

// The cuts, slices and skid buffers that make every piece and the ready chain
// fit the clock, fewest registers first (the arithmetic is unchanged: only
// cfg.pipeline changes). met false: the clock is out of the unit's reach
// (some piece cannot be cut further); the unit is then pipelined to the
// highest clock the model reaches, and miss names the piece, by how much it
// misses and that clock.
struct PipelinePlan {
  PipelineConfig pipeline;
  double clock_mhz = 0;     // the clock asked for
  bool met = true;
  std::string miss;  // "" when met
  double reachable_mhz = 0;  // met: clock_mhz; else the fmax of the fastest pipeline found
  TimingEstimate estimate;  // of the unit with this pipeline
};
PipelinePlan plan_pipeline(const UnitConfig& cfg, std::size_t materials, const TargetModel& t, double clock_mhz);

}  // namespace lobefx
