#pragma once
// The stages of the datapath (unit_model.hpp's description) as inline
// integer functions of a DatapathShape: the one definition that the spec
// (unit_model.cpp) and the scalar batch path (unit_batch.cpp) both run.
// Internal to the model: not included outside core/fixed.
//
// Every rounding is (v + half) >> s with half = 2^(s-1) (half_up) or 0
// (truncate); >> on signed values is arithmetic (floor), as C++20 defines it.
#include <cstdint>

#include "datapath_shape.hpp"

namespace lobefx::detail {

using u128 = unsigned __int128;

inline std::int64_t stage1(const DatapathShape& K, std::int64_t n0, std::int64_t n1, std::int64_t n2,
                           std::int64_t h0, std::int64_t h1, std::int64_t h2) {
  if (K.chord) {
    const std::int64_t d0 = n0 - h0, d1 = n1 - h1, d2 = n2 - h2;
    return d0 * d0 + d1 * d1 + d2 * d2;
  }
  const std::int64_t q = K.two - 2 * (n0 * h0 + n1 * h1 + n2 * h2);
  return q < 0 ? 0 : q;
}
inline std::int64_t stage_q(const DatapathShape& K, std::int64_t q_full) {
  const std::int64_t q = K.qs >= 0 ? (q_full + K.q_half) >> K.qs : q_full << -K.qs;
  return q > K.q_max ? K.q_max : q;
}
// q past the R table's range (r_range_bits > 0): clamped to it; returns the flag.
inline bool clamp_q_range(const DatapathShape& K, std::int64_t& q) {
  const bool hi = q > K.q_lim;
  if (hi) q = K.q_lim;
  return hi;
}
inline std::int64_t interp(std::int64_t e0, std::int64_t e1, std::int64_t f, int s,
                           std::int64_t half) {
  return e0 + (((e1 - e0) * f + half) >> s);
}
inline std::int64_t stage_r(const DatapathShape& K, const std::int64_t* R, std::int64_t q) {
  const std::int64_t i = q >> K.rs;
  return interp(R[i], R[i + 1], q & K.r_mask, K.rs, K.r_half);
}
// The 128-bit products are shifted by less than 64 (shape() checks it);
// telling the compiler so spares a branch per shift.
inline void assume_small(int s) {
  if (s < 0 || s > 63) __builtin_unreachable();
}
inline std::int64_t stage_theta2(const DatapathShape& K, std::int64_t q, std::int64_t r) {
  assume_small(K.ts);
  const auto t = static_cast<std::int64_t>((static_cast<u128>(q) * static_cast<u128>(r) + K.t_half) >> K.ts);
  return t > K.t_max ? K.t_max : t;
}
inline std::int64_t stage_w(const DatapathShape& K, std::int64_t s2, std::int64_t theta2) {
  assume_small(K.ws);
  return static_cast<std::int64_t>((static_cast<u128>(s2) * static_cast<u128>(theta2) + K.w_half) >> K.ws);
}
inline std::int64_t stage_c_interp(const DatapathShape& K, const std::int64_t* C, std::int64_t w) {
  const std::int64_t i = w >> K.cs;
  return interp(C[i], C[i + 1], w & K.c_mask, K.cs, K.c_half);
}
inline std::int64_t clamp_c(const DatapathShape& K, std::int64_t c) {
  return c < 0 ? 0 : (c > K.one ? K.one : c);
}
inline std::int64_t power_step(const DatapathShape& K, std::int64_t p, std::int64_t c) {
  return (p * c + K.p_half) >> K.pf;
}
inline std::int64_t stage_y(const DatapathShape& K, std::int64_t p) { return (p + K.y_half) >> K.ys; }
// Blinn stage 4: 2^-f interpolated from the table at w's fraction (no clamp:
// the entries fall monotonically within [1/2, 1]), then y_pre = rnd(c, ys + e)
// with e = w >> wf <= y_frac + 1, so the shift is at most c_frac + 1.
inline std::int64_t stage_exp_c(const DatapathShape& K, const std::int64_t* E, std::int64_t w) {
  return stage_c_interp(K, E, w & K.f_mask);
}
inline std::int64_t stage_exp_y(const DatapathShape& K, std::int64_t c, std::int64_t w) {
  const int s = K.ys + static_cast<int>(w >> K.wf);
  const std::int64_t half = K.half_up && s > 0 ? std::int64_t{1} << (s - 1) : 0;
  return (c + half) >> s;
}
// lut stage 2: y_full interpolated from the material's table (its base in
// the s2 field) at i_r and i_r + 1, then rounded to y (ys = r_frac - y_frac >= 0).
inline std::int64_t stage_lut(const DatapathShape& K, const std::int64_t* R, std::int64_t base,
                              std::int64_t q) {
  const std::int64_t a = base + (q >> K.rs);
  return interp(R[a], R[a + 1], q & K.r_mask, K.rs, K.r_half);
}
inline std::int64_t stage_lut_y(const DatapathShape& K, std::int64_t y_full) {
  return K.ys > 0 ? (y_full + K.y_half) >> K.ys : y_full;
}
inline std::int64_t stage_out(const DatapathShape& K, std::int64_t coef, std::int64_t y) {
  assume_small(K.os);
  const auto o = static_cast<std::int64_t>((static_cast<u128>(coef) * static_cast<u128>(y) + K.o_half) >> K.os);
  return o > K.o_max ? K.o_max : o;
}

}  // namespace lobefx::detail
