#pragma once
// Stage 1 of unit_model.hpp as written, in plain 128-bit integers: the part
// the Blinn and lut specification tests share (q_full, t <= 0, q rounded and
// clamped, the range cut), and the rounding they all use.
#include <cstdint>

#include "fixed_point.hpp"
#include "unit_model.hpp"

namespace lobefx::testing_spec {

using i128 = __int128;

// v / 2^s rounded as the unit rounds (s <= 0: an exact left shift).
inline i128 rnd(i128 v, int s, fx::Rounding r) {
  if (s <= 0) return v << -s;
  return (v + (r == fx::Rounding::half_up ? i128(1) << (s - 1) : 0)) >> s;
}

struct SpecQ {
  i128 q;      // q after the range cut, uQB.q_frac
  bool t_le0;  // N.H <= 0
  bool q_hi;   // q past the R table's range
  int qb;      // q's bits below the range cut
};

inline SpecQ spec_stage_q(const UnitConfig& c, const InputCodes& in) {
  const int F = c.input_bits - 1;
  i128 qf = 0;
  if (c.mode == AngleMode::chord) {
    for (int i = 0; i < 3; ++i) qf += i128(in[i] - in[i + 3]) * (in[i] - in[i + 3]);
  } else {
    i128 p = 0;
    for (int i = 0; i < 3; ++i) p += i128(in[i]) * in[i + 3];
    qf = (i128(1) << (2 * F + 1)) - 2 * p;
    if (qf < 0) qf = 0;
  }
  SpecQ s{};
  s.t_le0 = qf >= (i128(1) << (2 * F + 1));
  i128 q = rnd(qf, 2 * F - c.q_frac, c.rounding);
  const i128 qmax = (i128(1) << (c.q_frac + 1)) - 1;
  if (q > qmax) q = qmax;
  s.qb = c.q_frac + 1 - c.r_range_bits;
  s.q_hi = q > (i128(1) << s.qb) - 1;
  if (s.q_hi) q = (i128(1) << s.qb) - 1;
  s.q = q;
  return s;
}

}  // namespace lobefx::testing_spec
