#pragma once
// The pipeline of a unit: which of the register cuts inside its stages are
// taken (hdl/lobefx_pipe.sv instances in hdl/lobefx_stage_*.sv), which
// registers hold a registered ready (skid buffers: the combinational ready
// chain stops there), and how each multiplier is cut into partial products
// (hdl/lobefx_mul_pp.sv, lobefx_mul_sum.sv). The arithmetic is the same at
// every depth: only the latency grows, one cycle per register taken (the
// power stages' cut once per power stage). The default is the natural
// depth: one register per stage, no cut, every multiplier in one piece.
// The pipeline planner (plan_pipeline, core/rtl/timing_model.hpp) fills it
// for a target clock from the target's delay model.
#include <array>
#include <cstdint>
#include <string>

namespace lobefx {

// The cut points, in datapath order. A register cut carries everything the
// rest of its stage needs (the value, the operands still to come, the
// material fields and flags that travel with a sample).
enum class Cut : std::uint8_t {
  q_operands,      // stage 1: after N - H (chord; dot: the inputs) and the material read
  q_partial,       // after the three products' partial products
  q_sum,           // after their sums in groups (a register level in the sum)
  q_products,      // after the three products
  q_full,          // after q_full, before its rounding and saturation
  angle_tables,    // stage 2: after R[i], R[i+1]
  angle_diff,      // after r1 - r0
  angle_ipartial,  // after (r1 - r0) * f_r's partial products
  angle_isum,      // after their sums in groups
  angle_r,         // after r (interpolated)
  angle_partial,   // after q * r's partial products
  angle_sum,       // after their sums in groups
  angle_product,   // after q * r, before its rounding
  scale_partial,   // stage 3: after s2 * theta2's partial products
  scale_sum,       // after their sums in groups
  scale_product,   // after w_r (rounded), before the cut test
  cos_tables,      // stage 4: after C[i], C[i+1]
  cos_diff,        // after c1 - c0
  cos_ipartial,    // after (c1 - c0) * f_c's partial products
  cos_isum,        // after their sums in groups
  cos_interp,      // after the interpolated value, before its clamp
  power_partial,   // stage 5, in every power stage: after p * c's partial products
  power_sum,       // after their sums in groups, in every power stage
  norm_y,          // stage 6: after y's rounding (the power stage's), before coef * y
  norm_partial,    // after coef * y's partial products
  norm_sum,        // after their sums in groups
};
inline constexpr int kCuts = 26;

// The stages' output registers (always there; a skid buffer or not).
enum class PipeStage : std::uint8_t { q, angle, scale, cos, power, norm };
inline constexpr int kPipeStages = 6;

// The multipliers, each with the operand that is cut into slices.
enum class Mul : std::uint8_t {
  q_square,      // stage 1: d_i * d_i (chord) or N_i * H_i (dot), x3; slices of d_i / H_i
  q_per_pixel,   // stage 1: n * s2_slope, n * coef_slope (per_pixel_n); slices of n
  angle_interp,  // (r1 - r0) * f_r; slices of f_r
  angle_product, // q * r; slices of r
  scale,         // s2 * theta2; slices of theta2
  cos_interp,    // (c1 - c0) * f_c; slices of f_c
  power,         // p * c in every power stage; slices of c
  norm,          // coef * y; slices of y
};
inline constexpr int kMuls = 8;

// The cut after a multiplier's partial products and the one after their
// sums in groups (lobefx_mul_group.sv). q_per_pixel shares q_square's.
constexpr Cut partial_cut(Mul m) {
  switch (m) {
    case Mul::q_square:
    case Mul::q_per_pixel: return Cut::q_partial;
    case Mul::angle_interp: return Cut::angle_ipartial;
    case Mul::angle_product: return Cut::angle_partial;
    case Mul::scale: return Cut::scale_partial;
    case Mul::cos_interp: return Cut::cos_ipartial;
    case Mul::power: return Cut::power_partial;
    case Mul::norm: return Cut::norm_partial;
  }
  return Cut::q_partial;
}
constexpr Cut sum_cut(Mul m) { return static_cast<Cut>(static_cast<int>(partial_cut(m)) + 1); }

// What sits at a cut or a stage's output.
enum class Reg : std::uint8_t { none = 0, reg = 1, skid = 2 };

struct PipelineConfig {
  std::array<Reg, kCuts> cut{};  // none: no register there
  std::array<Reg, kPipeStages> out{Reg::reg, Reg::reg, Reg::reg, Reg::reg, Reg::reg, Reg::reg};
  std::array<int, kMuls> slices{1, 1, 1, 1, 1, 1, 1, 1};
  // The partial products summed in this many groups first (each group's
  // sum is the product by a wider slice), then the groups' sums added: a
  // register at the multiplier's sum cut splits the adder tree there.
  std::array<int, kMuls> groups{1, 1, 1, 1, 1, 1, 1, 1};

  constexpr Reg& at(Cut c) { return cut[static_cast<int>(c)]; }
  constexpr Reg at(Cut c) const { return cut[static_cast<int>(c)]; }
  constexpr Reg& at(PipeStage s) { return out[static_cast<int>(s)]; }
  constexpr Reg at(PipeStage s) const { return out[static_cast<int>(s)]; }
  constexpr int& at(Mul m) { return slices[static_cast<int>(m)]; }
  constexpr int at(Mul m) const { return slices[static_cast<int>(m)]; }
  constexpr int& groups_of(Mul m) { return groups[static_cast<int>(m)]; }
  constexpr int groups_of(Mul m) const { return groups[static_cast<int>(m)]; }

  // Cycles the cuts add to the natural depth (power_stages: the power
  // chain's register stages, each with its own power_partial cut).
  constexpr int extra_cycles(int power_stages) const {
    int n = 0;
    for (int i = 0; i < kCuts; ++i)
      if (cut[i] != Reg::none)
        n += i == static_cast<int>(Cut::power_partial) || i == static_cast<int>(Cut::power_sum) ? power_stages : 1;
    return n;
  }
  // The natural depth: no cut, no skid buffer, no slices.
  constexpr bool natural() const { return *this == PipelineConfig{}; }

  friend constexpr bool operator==(const PipelineConfig&, const PipelineConfig&) = default;
};

// The widths of the slices of a WB-bit operand cut into NB (lobefx_mul_pp.sv):
// ceil(WB / NB) bits each from the bottom, the top one the rest; valid when
// that leaves the top slice at least one bit.
constexpr int slice_width(int wb, int nb) { return (wb + nb - 1) / nb; }
constexpr bool valid_slices(int wb, int nb) {
  return nb >= 1 && nb <= wb && (nb - 1) * slice_width(wb, nb) < wb;
}
constexpr int slice_width(int wb, int nb, int j) {
  return j < nb - 1 ? slice_width(wb, nb) : wb - (nb - 1) * slice_width(wb, nb);
}

// NG groups of NB partial products (lobefx_mul_group.sv): ceil(NB / NG)
// slices each from the bottom, the top group the rest; valid when that
// leaves the top group at least one slice.
constexpr int group_size(int nb, int ng) { return (nb + ng - 1) / ng; }
constexpr bool valid_groups(int nb, int ng) { return ng >= 1 && ng <= nb && (ng - 1) * group_size(nb, ng) < nb; }

// Names, for the package (CUT_Q_D ...), reports and errors ("angle.tables").
struct CutInfo {
  const char* name;     // stage.point
  const char* package;  // the lobefx_cfg_pkg parameter
  PipeStage stage;
  const char* what;
};
const CutInfo& cut_info(Cut c);
struct PipeStageInfo {
  const char* name;     // q, angle, ...
  const char* package;  // OUT_Q ...
};
const PipeStageInfo& stage_info(PipeStage s);
struct MulInfo {
  const char* name;     // stage.what
  const char* package;  // NB_Q ...
  const char* sliced;   // the operand cut into slices
  const char* groups;   // NG_Q ...: the partial products' groups
};
const MulInfo& mul_info(Mul m);

// "none" | "reg" | "skid".
const char* name(Reg r);

}  // namespace lobefx
