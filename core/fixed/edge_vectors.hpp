#pragma once
// Directed vectors at the datapath's edges, derived from its shape
// (datapath_shape.hpp) and tables, for every material (and, for a per-pixel
// material, at the ends of its n range and at n = 0):
//   rounding  each rounding's dropped bits exactly at one half (the tie, where
//             half-up and floor part) and at one below it; where no input
//             reaches that value exactly (a square's dropped bits are never
//             2^(s-1), say), the nearest reached at or above the half and
//             below it;
//   interval  each table interval's two ends (R, L/q or the lut's table over
//             q; C over w; the 2^-f table over w's fraction and each step of
//             the Blinn shift), or the nearest value inside that input
//             reaches;
//   clamp     each saturation and clamp from both sides: the last value that
//             passes and the first that is clamped (q's saturation, t <= 0,
//             the R table's range cut, the cut w >= W_CUT, C's clamps,
//             theta2's and out's saturation, a per-pixel s2 and coef);
//   corner    the hand-picked corners (corner_vectors.cpp): x = 0, around the
//             cutoff, t <= 0, the largest |N - H|, extreme codes.
// Every vector is confirmed with UnitModel::trace: its label is what the
// model computes on it, not what was aimed at.
#include <cstdint>
#include <string>
#include <vector>

#include "unit_io.hpp"
#include "unit_model.hpp"

namespace lobefx {

enum class EdgeKind : std::uint8_t {
  corner,
  rounding_half,           // dropped bits == 2^(s-1)
  rounding_below_half,     // dropped bits == 2^(s-1) - 1
  rounding_nearest_above,  // no exact half reached: the nearest above it
  rounding_nearest_below,  // no exact one-below reached: the nearest below
  interval_start,          // a table interval's first input (or the nearest reached inside)
  interval_end,            // its last
  clamp_inside,            // the last value a saturation or clamp lets through
  clamp_outside,           // the first it clamps
};
inline constexpr int kEdgeKinds = 9;
const char* name(EdgeKind k);  // "corner", "rounding_half", ...

// Where in the datapath (unit_model.hpp's names).
enum class EdgePoint : std::uint8_t {
  none,          // corners
  q_round,       // q = rnd(q_full, qs)
  r_interp,      // rnd((r1 - r0) f_r, rs) (lut: its table's interpolation)
  theta2_round,  // theta2 = rnd(q r, ts)
  w_round,       // w_r = rnd(s2 theta2, ws)
  c_interp,      // rnd((c1 - c0) f_c, cs) (Blinn: the 2^-f table's)
  power_round,   // p_j = rnd(p_(j-1) c, c_frac), j = EdgeVector::j
  y_round,       // y_pre = rnd(p_k_max, ys) (Blinn: rnd(c, ys + e); lut: rnd(y_full, ys))
  out_round,     // out = rnd(coef y, os)
  s2_round,      // per pixel: s2 = rnd(n s2_slope, ps)
  coef_round,    // per pixel: coef = rnd(n coef_slope, ps) + coef_offset
  r_table,       // interval ends: R (L/q, lut) over q
  c_table,       // C over w (Blinn: 2^-f over w's fraction)
  exp_shift,     // Blinn: the steps of e = w >> w_frac
  q_sat,         // q saturates below 2
  t_le0,         // q_full >= 2
  q_range,       // q past the R table's range
  theta2_sat,
  w_cut,         // w_r >= W_CUT
  c_low,         // C's interpolation below 0
  c_high,        // above 1
  out_sat,
  s2_sat,        // per pixel
  coef_low,      // per pixel: coef below 0
  coef_high,     // per pixel: coef above its maximum
  q_full_zero,   // dot: 2 - 2 N.H below 0
};
const char* name(EdgePoint p);

struct EdgeVector {
  InputCodes in{};
  std::uint32_t material = 0;
  std::uint32_t n = 0;  // per-pixel n code
  EdgeKind kind = EdgeKind::corner;
  EdgePoint point = EdgePoint::none;
  int j = 0;               // power_round: the power stage j (2..k_max)
  std::int64_t index = 0;  // interval ends: the interval's number
};

// The rounding at `point` of the traced vector t: its dropped bits and their
// width s (0: no such rounding in this unit or for this vector; for
// power_round, j gives the stage).
struct Dropped {
  std::int64_t bits = 0;
  int width = 0;
};
Dropped dropped_bits(const UnitModel& m, const StageTrace& t, EdgePoint point, int j = 0);

// Every stage after stage 1 for the q code q (0..q_lim) and a material's
// constants as stage 1 gives them (pixel_consts): the trace without inputs
// (its flags t_le0 and q_hi low). The same integers as UnitModel::trace of
// inputs that give q (tested).
StageTrace stages_of_q(const UnitModel& m, const MaterialConsts& px, std::int64_t q);

// The edges (every kind but corner) and the corners, each material's.
std::vector<EdgeVector> edge_vectors(const UnitModel& m);
std::vector<EdgeVector> corner_vectors(const UnitModel& m);
// Both: the corners first (directed_vectors of the co-simulation).
std::vector<EdgeVector> directed_edge_vectors(const UnitModel& m);

// The material contexts the edges are built for: (material, n code).
struct EdgeContext {
  std::uint32_t material = 0;
  std::uint32_t n = 0;
};
std::vector<EdgeContext> edge_contexts(const UnitModel& m);

}  // namespace lobefx
