#include "q_codes.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "unit_model.hpp"

namespace lobefx {

namespace {

// Integer square root: the largest r with r * r <= v (v >= 0).
std::int64_t isqrt(std::int64_t v) {
  if (v <= 0) return 0;
  auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(v)));
  while (r * r > v) --r;
  while ((r + 1) * (r + 1) <= v) ++r;
  return r;
}

// Chord: d0, d1, d2 with d0^2 + d1^2 + d2^2 == t exactly, each <= dmax (d0
// from the largest down, then t - d0^2 as a sum of two squares); a bounded
// search. A multiple of 4 has only even sums (squares are 0 or 1 mod 4): t/4's,
// doubled.
std::optional<std::array<std::int64_t, 3>> three_squares(std::int64_t t, std::int64_t dmax) {
  if (t < 0) return std::nullopt;
  std::int64_t scale = 1;
  while (t > 0 && t % 4 == 0) t /= 4, scale *= 2;
  dmax /= scale;
  std::int64_t budget = 1 << 20;  // inner steps
  for (std::int64_t d0 = std::min(dmax, isqrt(t)), tries = 0; d0 >= 0 && tries < 512; --d0, ++tries) {
    const std::int64_t r0 = t - d0 * d0;
    if (r0 > 2 * dmax * dmax) break;  // smaller d0 leave more
    for (std::int64_t d1 = std::min(dmax, isqrt(r0)); d1 >= 0 && budget > 0; --d1, --budget) {
      const std::int64_t r1 = r0 - d1 * d1;
      if (r1 > dmax * dmax || r1 > d1 * d1 + 2 * d1 + 1) break;  // d2 past its range, or d2 > d1 from here on
      const std::int64_t d2 = isqrt(r1);
      if (d2 * d2 == r1) return std::array<std::int64_t, 3>{d0 * scale, d1 * scale, d2 * scale};
    }
  }
  return std::nullopt;
}

}  // namespace

std::pair<std::int64_t, std::int64_t> q_full_window(const UnitModel& m, std::int64_t q) {
  const DatapathShape& K = m.shape();
  if (K.qs <= 0) {  // an exact left shift: one q_full, if any
    const std::int64_t step = std::int64_t{1} << -K.qs;
    if (q % step != 0) return {1, 0};
    return {q / step, q / step};
  }
  const std::int64_t half = K.q_half;
  return {std::max<std::int64_t>(0, (q << K.qs) - half), (q << K.qs) - half + (std::int64_t{1} << K.qs) - 1};
}

std::optional<InputCodes> codes_for_q_full(const UnitModel& m, std::int64_t lo, std::int64_t hi) {
  if (hi < lo || hi < 0) return std::nullopt;
  lo = std::max<std::int64_t>(lo, 0);
  const fx::Format f = m.config().input_fmt();
  const std::int64_t cmax = f.max_raw(), cmin = f.min_raw();
  auto confirmed = [&](const InputCodes& c) -> std::optional<InputCodes> {
    const std::int64_t q = m.trace(c, 0).q_full;
    if (q >= lo && q <= hi) return c;
    return std::nullopt;
  };
  if (m.config().mode == AngleMode::chord) {
    // d_i = N_i - H_i in 0 .. max - min: N_i = min(d_i, max), H_i = N_i - d_i;
    // q_full = d0^2 + d1^2 + d2^2.
    const std::int64_t dmax = cmax - cmin;
    auto codes = [&](std::int64_t d0, std::int64_t d1, std::int64_t d2) {
      const std::int64_t n0 = std::min(d0, cmax), n1 = std::min(d1, cmax), n2 = std::min(d2, cmax);
      return InputCodes{n0, n1, n2, n0 - d0, n1 - d1, n2 - d2};
    };
    if (f.width <= 7) {  // every d
      for (std::int64_t d0 = 0; d0 <= dmax; ++d0)
        for (std::int64_t d1 = 0; d1 <= dmax; ++d1)
          for (std::int64_t d2 = 0; d2 <= dmax; ++d2) {
            const std::int64_t s = d0 * d0 + d1 * d1 + d2 * d2;
            if (s >= lo && s <= hi) return confirmed(codes(d0, d1, d2));
          }
      return std::nullopt;
    }
    // A greedy sum of three squares aimed at hi: its shortfall is tiny
    // against any window of a rounding's width; a few starts find one.
    const std::int64_t start = std::min(dmax, isqrt(hi));
    for (std::int64_t j = 0; j < 4096 && start - j >= 0; ++j) {
      const std::int64_t d0 = start - j;
      const std::int64_t r0 = hi - d0 * d0;
      for (std::int64_t e = 0; e < 4; ++e) {
        const std::int64_t d1 = std::min(dmax, isqrt(r0)) - e;
        if (d1 < 0) break;
        const std::int64_t r1 = r0 - d1 * d1;
        const std::int64_t d2 = std::min(dmax, isqrt(r1));
        const std::int64_t s = d0 * d0 + d1 * d1 + d2 * d2;
        if (s >= lo && s <= hi) return confirmed(codes(d0, d1, d2));
      }
    }
    // A narrow window (one value, for an exact q_full): exact sums, from hi down.
    for (std::int64_t t = hi, n = 0; t >= lo && n < 16; --t, ++n)
      if (const auto d = three_squares(t, dmax)) return confirmed(codes((*d)[0], (*d)[1], (*d)[2]));
    return std::nullopt;
  }
  // Dot: q_full = max(0, 2 - 2p) with p = N.H at 2F fraction bits; a p in
  // the window's range, exactly.
  const std::int64_t two = m.shape().two;
  const std::int64_t p_lo = (two - hi + 1) / 2;                      // 2 - 2p <= hi
  const std::int64_t p_hi = lo == 0 ? p_lo + cmax : (two - lo) / 2;  // 2 - 2p >= lo
  for (const std::int64_t p : {p_lo, p_lo + (p_hi - p_lo) / 2, p_hi}) {
    if (p < p_lo || p > p_hi) continue;
    if (const auto c = dot_codes_for_p(m, p))
      if (auto ok = confirmed(*c)) return ok;
  }
  return std::nullopt;
}

std::optional<InputCodes> dot_codes_for_p(const UnitModel& m, std::int64_t p) {
  const fx::Format f = m.config().input_fmt();
  const std::int64_t cmax = f.max_raw(), cmin = f.min_raw();
  // N = (max, max, 1), H = (h0, h1, h2): p = max (h0 + h1) + h2.
  const std::int64_t h0 = std::clamp<std::int64_t>(p / cmax, cmin, cmax);
  const std::int64_t r0 = p - cmax * h0;
  const std::int64_t h1 = std::clamp<std::int64_t>(r0 / cmax, cmin, cmax);
  const std::int64_t h2 = std::clamp<std::int64_t>(r0 - cmax * h1, cmin, cmax);
  if (cmax * (h0 + h1) + h2 != p) return std::nullopt;
  return InputCodes{cmax, cmax, 1, h0, h1, h2};
}

std::optional<InputCodes> codes_for_q(const UnitModel& m, std::int64_t q) {
  const auto [lo, hi] = q_full_window(m, q);
  auto c = codes_for_q_full(m, lo, std::min(hi, m.shape().two - 1));
  if (c && m.trace(*c, 0).q_full < m.shape().two) return c;
  return std::nullopt;  // (q >= 2 is t_le0's, not this q's)
}

}  // namespace lobefx
