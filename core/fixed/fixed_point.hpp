#pragma once
// Integer-backed fixed-point formats and operations, each naming its rounding
// and overflow rule: the vocabulary in which the datapath (unit_model.hpp) is
// specified and its formats declared. The model's paths (unit_stages.hpp,
// unit_avx2.cpp) write the same operations out on raw integers for speed;
// test_fixed_point checks these primitives against SystemC's sc_fix.
//
// A value is a raw two's-complement integer `raw` read as raw * 2^-frac. A
// Format names the total width in bits (sign included), the number of fraction
// bits and the signedness; its range is
//   signed:   [-2^(width-1), 2^(width-1) - 1] raw
//   unsigned: [0, 2^width - 1] raw
// Every operation that can lose bits names its rounding, and every operation
// whose result may not fit names its overflow rule:
//   Rounding::truncate  drop the low bits: floor toward -infinity
//                       (an arithmetic right shift; SystemC SC_TRN)
//   Rounding::half_up   add half an output ulp, then truncate: round to
//                       nearest, ties toward +infinity (SystemC SC_RND)
//   Overflow::saturate  clamp to the nearest end of the range (SC_SAT)
//   Overflow::wrap      keep the low `width` bits, two's complement (SC_WRAP)
// Intermediates are held in 128 bits, so products of two 62-bit operands are
// exact before they are rounded. Widths are limited to 1..62 bits.
//
// from_double/to_double convert at the edges (upstream quantization, reports,
// tests); they are not part of any datapath.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lobefx::fx {

using i128 = __int128;

enum class Rounding : std::uint8_t { truncate, half_up };
enum class Overflow : std::uint8_t { saturate, wrap };

inline const char* name(Rounding r) { return r == Rounding::truncate ? "truncate" : "half_up"; }
inline const char* name(Overflow o) { return o == Overflow::saturate ? "saturate" : "wrap"; }

inline constexpr int kMaxWidth = 62;

struct Format {
  int width = 16;
  int frac = 15;
  bool is_signed = true;

  constexpr std::int64_t max_raw() const {
    return is_signed ? (std::int64_t{1} << (width - 1)) - 1 : (std::int64_t{1} << width) - 1;
  }
  constexpr std::int64_t min_raw() const {
    return is_signed ? -(std::int64_t{1} << (width - 1)) : 0;
  }
  // Integer bits including the sign bit, as SystemC's iwl counts them.
  constexpr int iwl() const { return width - frac; }
  constexpr bool valid() const { return width >= 1 && width <= kMaxWidth; }
  std::string str() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%c%d.%d", is_signed ? 's' : 'u', width, frac);
    return buf;
  }
  friend constexpr bool operator==(const Format&, const Format&) = default;
};

constexpr Format sfmt(int width, int frac) { return {width, frac, true}; }
constexpr Format ufmt(int width, int frac) { return {width, frac, false}; }

// v * 2^-shift, rounded: shift > 0 drops `shift` bits with rounding r;
// shift <= 0 scales up exactly (no bits lost; the caller keeps v * 2^-shift
// within 127 bits, as convert() does).
constexpr i128 shift_round(i128 v, int shift, Rounding r) {
  if (shift <= 0) return v * (i128{1} << -shift);
  if (r == Rounding::half_up) v += i128{1} << (shift - 1);
  return v >> shift;  // arithmetic: floor
}

// Fit an exact integer into fmt under overflow rule o.
constexpr std::int64_t fit(i128 v, Format f, Overflow o) {
  if (o == Overflow::saturate) {
    if (v > f.max_raw()) return f.max_raw();
    if (v < f.min_raw()) return f.min_raw();
    return static_cast<std::int64_t>(v);
  }
  using u128 = unsigned __int128;
  const u128 mask = (u128{1} << f.width) - 1;
  u128 u = static_cast<u128>(v) & mask;
  if (f.is_signed && ((u >> (f.width - 1)) & 1)) return static_cast<std::int64_t>(u) - (std::int64_t{1} << (f.width - 1)) * 2;
  return static_cast<std::int64_t>(u);
}

constexpr bool overflows(i128 v, Format f) { return v > f.max_raw() || v < f.min_raw(); }

// raw with from_frac fraction bits, requantized into `to`. Scaling up is
// checked against the range before it is done, so no intermediate overflows.
constexpr std::int64_t convert(i128 raw, int from_frac, Format to, Rounding r, Overflow o) {
  const int shift = from_frac - to.frac;
  if (shift > 0) return fit(shift_round(raw, shift, r), to, o);
  const int s = -shift;
  if (raw == 0) return 0;
  if (o == Overflow::saturate) {
    const i128 hi = s >= 126 ? 0 : i128{to.max_raw()} >> s;
    const i128 lo = s >= 126 ? 0 : -((-i128{to.min_raw()}) >> s);
    if (raw > hi) return to.max_raw();
    if (raw < lo) return to.min_raw();
    return fit(raw * (i128{1} << s), to, o);
  }
  using u128 = unsigned __int128;
  const u128 u = s >= 128 ? 0 : static_cast<u128>(raw) << s;
  return fit(static_cast<i128>(u), to, o);
}

// a * b (fraction bits fa, fb), exact product then one rounding into `to`.
constexpr std::int64_t mul(std::int64_t a, int fa, std::int64_t b, int fb, Format to, Rounding r,
                           Overflow o) {
  return convert(i128{a} * b, fa + fb, to, r, o);
}

// a + b and a - b: aligned exactly at max(fa, fb), then one rounding into `to`.
constexpr std::int64_t add(std::int64_t a, int fa, std::int64_t b, int fb, Format to, Rounding r,
                           Overflow o) {
  const int f = fa > fb ? fa : fb;
  const i128 s = shift_round(a, fa - f, r) + shift_round(b, fb - f, r);
  return convert(s, f, to, r, o);
}
constexpr std::int64_t sub(std::int64_t a, int fa, std::int64_t b, int fb, Format to, Rounding r,
                           Overflow o) {
  const int f = fa > fb ? fa : fb;
  const i128 s = shift_round(a, fa - f, r) - shift_round(b, fb - f, r);
  return convert(s, f, to, r, o);
}

// Edge conversions (not datapath). from_double throws on NaN.
inline std::int64_t from_double(double v, Format f, Rounding r, Overflow o) {
  if (std::isnan(v)) throw std::invalid_argument("fx::from_double: NaN");
  const double x = std::ldexp(v, f.frac);  // exact unless it leaves the double range
  const double lim = std::ldexp(1.0, 100);
  if (!(std::fabs(x) < lim)) {
    if (o == Overflow::saturate) return x > 0 ? f.max_raw() : f.min_raw();
    if (std::isinf(x)) throw std::invalid_argument("fx::from_double: infinite value wrapped");
  }
  double fl = std::floor(x);
  if (r == Rounding::half_up && x - fl >= 0.5) fl += 1;  // x - fl is exact
  if (std::fabs(fl) >= lim) {
    // Only the low bits matter for wrap; saturate was handled above.
    fl = std::fmod(fl, std::ldexp(1.0, f.width + 1));
  }
  return fit(static_cast<i128>(fl), f, o);
}
inline double to_double(std::int64_t raw, int frac) { return std::ldexp(static_cast<double>(raw), -frac); }
inline double to_double(std::int64_t raw, Format f) { return to_double(raw, f.frac); }

// A value together with its format, for code that is clearer with one.
struct Fixed {
  std::int64_t raw = 0;
  Format fmt;
  double to_double() const { return fx::to_double(raw, fmt); }
  static Fixed from_double(double v, Format f, Rounding r, Overflow o) {
    return {fx::from_double(v, f, r, o), f};
  }
};

inline Fixed convert(Fixed a, Format to, Rounding r, Overflow o) {
  return {convert(a.raw, a.fmt.frac, to, r, o), to};
}
inline Fixed mul(Fixed a, Fixed b, Format to, Rounding r, Overflow o) {
  return {mul(a.raw, a.fmt.frac, b.raw, b.fmt.frac, to, r, o), to};
}
inline Fixed add(Fixed a, Fixed b, Format to, Rounding r, Overflow o) {
  return {add(a.raw, a.fmt.frac, b.raw, b.fmt.frac, to, r, o), to};
}
inline Fixed sub(Fixed a, Fixed b, Format to, Rounding r, Overflow o) {
  return {sub(a.raw, a.fmt.frac, b.raw, b.fmt.frac, to, r, o), to};
}

}  // namespace lobefx::fx
