// Fixed-point primitives (core/fixed/fixed_point.hpp) at their edges, in every
// rounding and overflow mode, and cross-checked against SystemC's sc_fix /
// sc_ufix (SC_TRN, SC_RND; SC_SAT, SC_WRAP) as an independent implementation.
#define SC_INCLUDE_FX
#include <gtest/gtest.h>

#include <random>
#include <systemc>
#include <vector>

#include "fixed_point.hpp"

// libsystemc references sc_main; GoogleTest's main runs the tests.
int sc_main(int, char**) { return 0; }

namespace {

using namespace lobefx::fx;
using sc_dt::sc_fxval;
using u128 = unsigned __int128;

constexpr Rounding kRoundings[] = {Rounding::truncate, Rounding::half_up};
constexpr Overflow kOverflows[] = {Overflow::saturate, Overflow::wrap};

sc_dt::sc_q_mode q_mode(Rounding r) { return r == Rounding::truncate ? sc_dt::SC_TRN : sc_dt::SC_RND; }
sc_dt::sc_o_mode o_mode(Overflow o) { return o == Overflow::saturate ? sc_dt::SC_SAT : sc_dt::SC_WRAP; }

// An exact SystemC value raw * 2^-frac, raw given as a 128-bit integer.
sc_fxval exact(i128 raw, int frac) {
  const bool neg = raw < 0;
  u128 u = neg ? static_cast<u128>(-raw) : static_cast<u128>(raw);
  sc_fxval hi(static_cast<sc_dt::int64>(static_cast<std::uint64_t>(u >> 62)));
  sc_fxval lo(static_cast<sc_dt::int64>(static_cast<std::uint64_t>(u & ((u128{1} << 62) - 1))));
  hi <<= 62;
  sc_fxval v = hi + lo;
  if (neg) v = -v;
  if (frac > 0) v >>= frac;
  if (frac < 0) v <<= -frac;
  return v;
}

// SystemC's quantization of an exact value into f, as a raw integer.
std::int64_t sc_quantize(const sc_fxval& v, Format f, Rounding r, Overflow o) {
  sc_fxval out;
  if (f.is_signed) {
    sc_dt::sc_fix x(f.width, f.iwl(), q_mode(r), o_mode(o));
    x = v;
    out = x;
  } else {
    sc_dt::sc_ufix x(f.width, f.iwl(), q_mode(r), o_mode(o));
    x = v;
    out = x;
  }
  out <<= f.frac;
  // SystemC 2.3.4's to_int64 returns 0 when the value's low 32-bit mantissa
  // word is zero (e.g. 2^32). At most one of out, out+1, out+2 has that
  // property, so the majority of the three readings is the true raw.
  const std::int64_t r0 = out.to_int64();
  const std::int64_t r1 = sc_fxval(out + sc_fxval(1)).to_int64() - 1;
  const std::int64_t r2 = sc_fxval(out + sc_fxval(2)).to_int64() - 2;
  return r0 == r1 ? r0 : r2;
}

// Formats from narrow to the widest supported, signed and unsigned, with the
// binary point inside, left of and right of the word.
std::vector<Format> formats() {
  std::vector<Format> fs;
  for (int w : {1, 2, 3, 8, 16, 17, 31, 32, 33, 47, 61, 62})
    for (int f : {0, w / 2, w - 1, w, w + 3, -2})
      for (bool s : {true, false}) fs.push_back({w, f, s});
  return fs;
}

TEST(FixedPoint, ShiftRoundTruncateIsFloor) {
  EXPECT_EQ(shift_round(7, 1, Rounding::truncate), 3);
  EXPECT_EQ(shift_round(-7, 1, Rounding::truncate), -4);
  EXPECT_EQ(shift_round(-1, 10, Rounding::truncate), -1);
  EXPECT_EQ(shift_round(1, 10, Rounding::truncate), 0);
  EXPECT_EQ(shift_round(-8, 3, Rounding::truncate), -1);
}

TEST(FixedPoint, ShiftRoundHalfUpTiesTowardPlusInfinity) {
  EXPECT_EQ(shift_round(3, 1, Rounding::half_up), 2);    // 1.5 -> 2
  EXPECT_EQ(shift_round(5, 1, Rounding::half_up), 3);    // 2.5 -> 3
  EXPECT_EQ(shift_round(-3, 1, Rounding::half_up), -1);  // -1.5 -> -1
  EXPECT_EQ(shift_round(-5, 1, Rounding::half_up), -2);  // -2.5 -> -2
  EXPECT_EQ(shift_round(-7, 2, Rounding::half_up), -2);  // -1.75 -> -2
  EXPECT_EQ(shift_round(6, 2, Rounding::half_up), 2);    // 1.5 -> 2
  EXPECT_EQ(shift_round(5, 2, Rounding::half_up), 1);    // 1.25 -> 1
}

TEST(FixedPoint, ShiftLeftIsExact) {
  for (Rounding r : kRoundings) {
    EXPECT_EQ(shift_round(-3, -4, r), -48);
    EXPECT_EQ(shift_round(i128{1} << 60, -60, r), i128{1} << 120);
    EXPECT_EQ(shift_round(5, 0, r), 5);
  }
}

TEST(FixedPoint, FitSaturateAndWrapAtEveryWidth) {
  for (int w = 1; w <= kMaxWidth; ++w) {
    const Format s = sfmt(w, 0), u = ufmt(w, 0);
    const i128 smax = (i128{1} << (w - 1)) - 1, smin = -(i128{1} << (w - 1));
    const i128 umax = (i128{1} << w) - 1;
    EXPECT_EQ(fit(smax, s, Overflow::saturate), smax);
    EXPECT_EQ(fit(smax + 1, s, Overflow::saturate), smax);
    EXPECT_EQ(fit(smin, s, Overflow::saturate), smin);
    EXPECT_EQ(fit(smin - 1, s, Overflow::saturate), smin);
    EXPECT_EQ(fit(smax + 1, s, Overflow::wrap), smin);
    EXPECT_EQ(fit(smin - 1, s, Overflow::wrap), smax);
    EXPECT_EQ(fit(-1, s, Overflow::wrap), -1);
    EXPECT_EQ(fit(umax, u, Overflow::saturate), umax);
    EXPECT_EQ(fit(umax + 1, u, Overflow::saturate), umax);
    EXPECT_EQ(fit(-1, u, Overflow::saturate), 0);
    EXPECT_EQ(fit(umax + 1, u, Overflow::wrap), 0);
    EXPECT_EQ(fit(-1, u, Overflow::wrap), umax);
    EXPECT_EQ(fit(i128{1} << 100, u, Overflow::wrap), 0);
    EXPECT_EQ(s.max_raw(), smax);
    EXPECT_EQ(s.min_raw(), smin);
    EXPECT_EQ(u.max_raw(), umax);
    EXPECT_FALSE(overflows(smax, s));
    EXPECT_TRUE(overflows(smax + 1, s));
  }
}

TEST(FixedPoint, FormatNames) {
  EXPECT_EQ(sfmt(24, 23).str(), "s24.23");
  EXPECT_EQ(ufmt(17, 16).str(), "u17.16");
  EXPECT_EQ(sfmt(24, 23).iwl(), 1);
}

// Edge raws of a source format: both ends, around zero, around every output
// rounding boundary that the shift creates.
std::vector<i128> edge_raws(Format src, int shift) {
  std::vector<i128> v = {src.min_raw(), src.min_raw() + 1, -1, 0, 1, src.max_raw() - 1, src.max_raw()};
  if (shift > 0 && shift < 62) {
    const i128 h = i128{1} << (shift - 1);
    for (i128 base : {i128{0}, i128{1} << shift, -(i128{1} << shift), i128{3} << shift})
      for (i128 d : {-h - 1, -h, -h + 1, h - 1, h, h + 1}) v.push_back(base + d);
  }
  std::vector<i128> out;
  for (i128 x : v)
    if (x >= src.min_raw() && x <= src.max_raw()) out.push_back(x);
  return out;
}

TEST(FixedPoint, ConvertMatchesSystemCAtEdges) {
  int checked = 0;
  for (const Format& to : formats()) {
    for (int extra : {0, 1, 2, 7}) {
      // A wider source with `extra` more fraction bits and 2 more integer bits.
      const Format src{std::min(kMaxWidth, to.width + extra + 2), to.frac + extra, true};
      for (i128 raw : edge_raws(src, extra))
        for (Rounding r : kRoundings)
          for (Overflow o : kOverflows) {
            const std::int64_t got = convert(raw, src.frac, to, r, o);
            const std::int64_t want = sc_quantize(exact(raw, src.frac), to, r, o);
            ASSERT_EQ(got, want) << "to " << to.str() << " from " << src.str() << " raw "
                                 << static_cast<long long>(raw) << " " << name(r) << " " << name(o);
            ++checked;
          }
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(FixedPoint, MulAddSubMatchSystemCRandom) {
  std::mt19937_64 g(7);
  const auto fs = formats();
  for (int it = 0; it < 20000; ++it) {
    const Format to = fs[g() % fs.size()];
    const int wa = 1 + static_cast<int>(g() % 40), wb = 1 + static_cast<int>(g() % 40);
    const Format fa{wa, static_cast<int>(g() % 44) - 2, true}, fb{wb, static_cast<int>(g() % 44) - 2, (g() & 1) != 0};
    auto draw = [&](Format f) -> std::int64_t {
      switch (g() % 4) {
        case 0: return f.max_raw();
        case 1: return f.min_raw();
        default: {
          const auto span = static_cast<std::uint64_t>(f.max_raw() - f.min_raw()) + 1;
          return f.min_raw() + static_cast<std::int64_t>(g() % span);
        }
      }
    };
    const std::int64_t a = draw(fa), b = draw(fb);
    const sc_fxval xa = exact(a, fa.frac), xb = exact(b, fb.frac);
    for (Rounding r : kRoundings)
      for (Overflow o : kOverflows) {
        ASSERT_EQ(mul(a, fa.frac, b, fb.frac, to, r, o), sc_quantize(xa * xb, to, r, o))
            << "mul " << a << "/" << fa.str() << " * " << b << "/" << fb.str() << " -> " << to.str();
        ASSERT_EQ(add(a, fa.frac, b, fb.frac, to, r, o), sc_quantize(xa + xb, to, r, o))
            << "add " << a << "/" << fa.str() << " + " << b << "/" << fb.str() << " -> " << to.str();
        ASSERT_EQ(sub(a, fa.frac, b, fb.frac, to, r, o), sc_quantize(xa - xb, to, r, o))
            << "sub " << a << "/" << fa.str() << " - " << b << "/" << fb.str() << " -> " << to.str();
      }
  }
}

TEST(FixedPoint, WidestProductIsExactBeforeRounding) {
  const Format f62 = sfmt(62, 61);
  const std::int64_t a = f62.max_raw(), b = f62.min_raw();
  for (Rounding r : kRoundings)
    for (Overflow o : kOverflows)
      EXPECT_EQ(mul(a, 61, b, 61, f62, r, o), sc_quantize(exact(a, 61) * exact(b, 61), f62, r, o));
}

TEST(FixedPoint, FromDoubleMatchesSystemC) {
  const std::vector<double> vals = {0.0, -0.0, 0.5, -0.5, 0.25, 1.0, -1.0, 0.999999, -0.999999,
                                    1.5, -1.5, 3.75, -3.75, 1e-9, -1e-9, 123.456, -123.456, 1e30, -1e30,
                                    0.1, -0.1, 0.7071067811865476};
  for (const Format& f : {sfmt(16, 15), ufmt(17, 16), sfmt(24, 23), sfmt(8, 2), ufmt(36, 22), sfmt(3, 0)})
    for (double v : vals)
      for (Rounding r : kRoundings)
        for (Overflow o : kOverflows) {
          if (std::fabs(v) > 1e20 && o == Overflow::wrap) continue;  // SystemC wraps from a 64-bit cast
          const sc_fxval x(v);
          ASSERT_EQ(from_double(v, f, r, o), sc_quantize(x, f, r, o))
              << v << " -> " << f.str() << " " << name(r) << " " << name(o);
        }
  EXPECT_THROW(from_double(std::nan(""), sfmt(16, 15), Rounding::half_up, Overflow::saturate),
               std::invalid_argument);
}

TEST(FixedPoint, ValueWrappers) {
  const Fixed a = Fixed::from_double(0.75, sfmt(8, 6), Rounding::half_up, Overflow::saturate);
  const Fixed b = Fixed::from_double(-0.5, sfmt(8, 6), Rounding::half_up, Overflow::saturate);
  EXPECT_DOUBLE_EQ(mul(a, b, sfmt(8, 6), Rounding::half_up, Overflow::saturate).to_double(), -0.375);
  EXPECT_DOUBLE_EQ(add(a, a, sfmt(8, 6), Rounding::half_up, Overflow::saturate).to_double(), 1.5);
  EXPECT_DOUBLE_EQ(add(a, a, sfmt(7, 6), Rounding::half_up, Overflow::saturate).to_double(), 63.0 / 64);
  EXPECT_DOUBLE_EQ(add(a, a, sfmt(7, 6), Rounding::half_up, Overflow::wrap).to_double(), -0.5);
  EXPECT_DOUBLE_EQ(sub(b, a, sfmt(8, 6), Rounding::truncate, Overflow::saturate).to_double(), -1.25);
  EXPECT_DOUBLE_EQ(convert(a, sfmt(4, 1), Rounding::half_up, Overflow::saturate).to_double(), 1.0);
  EXPECT_DOUBLE_EQ(convert(a, sfmt(4, 1), Rounding::truncate, Overflow::saturate).to_double(), 0.5);
}

}  // namespace
