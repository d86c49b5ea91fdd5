// Tables R(q), C(w) (core/fixed/tables.hpp) and the interpolating stages that read
// them: entries against an independent long-double computation, the stages
// exhaustively over every input code of a narrow configuration and over every
// interval of the default one, and the $readmemh files.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "domain.hpp"
#include "tables.hpp"
#include "unit_model.hpp"

namespace {

using namespace lobefx;

long double r_ld(long double q) {
  if (q == 0) return 1;
  const long double t = 2 * std::asin(std::sqrt(q) / 2);
  return t * t / q;
}
long double c_ld(long double w) { return std::cos(std::sqrt(w)); }

// Each entry is the half-up rounding of the function value; ties within 1e-6
// of an ulp (long double cannot settle them) are accepted either way.
template <class F>
void expect_correctly_rounded(const Table& t, F f) {
  for (std::size_t i = 0; i < t.entries.size(); ++i) {
    const long double x = static_cast<long double>(i) * t.step;
    const long double scaled = std::ldexp(f(x), t.fmt.frac);
    const long double fl = std::floor(scaled + 0.5L);
    if (std::fabs(scaled - std::floor(scaled) - 0.5L) < 1e-6L) continue;
    ASSERT_EQ(t.entries[i], static_cast<std::int64_t>(fl)) << t.name << "[" << i << "]";
  }
}

TEST(Tables, DefaultREntriesCorrectlyRounded) {
  const UnitConfig cfg = default_config();
  const Table r = make_r_table(cfg);
  ASSERT_EQ(r.entries.size(), (1u << cfg.r_addr_bits) + 1);
  EXPECT_EQ(r.entries.front(), std::int64_t{1} << cfg.r_frac);  // R(0) = 1
  expect_correctly_rounded(r, r_ld);
  for (std::size_t i = 1; i < r.entries.size(); ++i) EXPECT_GT(r.entries[i], r.entries[i - 1]);
  EXPECT_LE(r.entries.back(), r.fmt.max_raw());
}

TEST(Tables, DefaultCEntriesCorrectlyRoundedAndCoverTheCutoff) {
  const UnitConfig cfg = default_config();
  const Table c = make_c_table(cfg);
  EXPECT_EQ(c.entries.front(), std::int64_t{1} << cfg.c_frac);  // C(0) = 1
  expect_correctly_rounded(c, c_ld);
  for (std::size_t i = 1; i < c.entries.size(); ++i) EXPECT_LT(c.entries[i], c.entries[i - 1]);
  // The last entry lies past (pi/2)^2 (negative), the one before it not.
  const double cut = std::numbers::pi * std::numbers::pi / 4;
  EXPECT_LT(c.entries.back(), 0);
  EXPECT_GE(c.entries[c.entries.size() - 2], 0);
  EXPECT_GT((c.entries.size() - 1) * c.step, cut);
  EXPECT_LE((c.entries.size() - 2) * c.step, cut);
}

TEST(Tables, WCutIsTheRoundedSquaredQuarterTurn) {
  const UnitConfig cfg = default_config();
  const long double pi2 = std::numbers::pi_v<long double> / 2;
  EXPECT_EQ(w_cut_code(cfg), static_cast<std::int64_t>(std::floor(std::ldexp(pi2 * pi2, cfg.w_frac) + 0.5L)));
}

TEST(Tables, MpfrHelpersAgreeWithLongDouble) {
  for (double q : {0.0, 1e-9, 0.01, 0.5, 1.0, 1.999, 2.0, 3.5})
    EXPECT_NEAR(r_exact(q), static_cast<double>(r_ld(q)), 1e-15) << q;
  for (double w : {0.0, 1e-9, 0.3, 1.0, 2.4674})
    EXPECT_NEAR(c_exact(w), static_cast<double>(c_ld(w)), 1e-15) << w;
}

// A narrow configuration whose q and w codes can all be enumerated.
UnitConfig narrow_config() {
  UnitConfig c = default_config();
  c.materials.clear();
  c.q_frac = 16;       // 2^17 q codes
  c.r_addr_bits = 6;
  c.r_frac = 20;
  c.theta2_frac = 16;
  c.w_frac = 16;       // ~162k w codes below the cutoff
  c.c_addr_bits = 7;
  c.c_frac = 20;
  c.y_frac = 12;
  return c;
}

// Bound of linear interpolation between correctly rounded entries, rounded
// once: h^2/8 max|f''| + 1 ulp (half an ulp from the entries, half from the
// rounding of the interpolated value). max|f''| from the table's own second
// differences, padded by 10 % plus the rounding noise they carry.
double interp_bound(const Table& t) {
  double m2 = 0;
  for (std::size_t i = 1; i + 1 < t.entries.size(); ++i)
    m2 = std::max(m2, std::fabs(static_cast<double>(t.entries[i + 1] - 2 * t.entries[i] + t.entries[i - 1])));
  const double ulp = std::ldexp(1.0, -t.fmt.frac);
  const double d2 = (m2 + 2) * ulp / (t.step * t.step);
  return t.step * t.step / 8 * d2 * 1.1 + ulp;
}

TEST(Tables, NarrowRStageExhaustiveOverEveryQCode) {
  const UnitModel m(narrow_config());
  const double bound = interp_bound(m.r_table());
  const std::int64_t last = m.config().q_fmt().max_raw();
  double worst = 0;
  for (std::int64_t q = 0; q <= last; ++q) {
    const double qv = std::ldexp(static_cast<double>(q), -m.config().q_frac);
    const double err = std::fabs(std::ldexp(static_cast<double>(m.r_interp(q)), -m.config().r_frac) -
                                 static_cast<double>(r_ld(qv)));
    worst = std::max(worst, err);
    ASSERT_LE(err, bound) << "q code " << q;
  }
  RecordProperty("r_worst", std::to_string(worst));
}

TEST(Tables, NarrowCStageExhaustiveOverEveryWCode) {
  const UnitModel m(narrow_config());
  const double bound = interp_bound(m.c_table());
  double worst = 0;
  for (std::int64_t w = 0; w < m.w_cut(); ++w) {
    const double wv = std::ldexp(static_cast<double>(w), -m.config().w_frac);
    const double want = std::max(0.0, static_cast<double>(c_ld(wv)));
    const double err = std::fabs(std::ldexp(static_cast<double>(m.c_interp(w)), -m.config().c_frac) - want);
    worst = std::max(worst, err);
    ASSERT_LE(err, bound) << "w code " << w;
  }
  EXPECT_THROW(m.c_interp(m.w_cut()), DomainError);
  EXPECT_THROW(m.c_interp(-1), DomainError);
}

// Default widths: every interval, at 257 points each (both ends, the middle,
// the last code before the next entry, and a stride between).
TEST(Tables, DefaultStagesOverEveryInterval) {
  UnitConfig cfg = default_config();
  const UnitModel m(cfg);
  const double rb = interp_bound(m.r_table()), cb = interp_bound(m.c_table());
  const int rs = cfg.q_frac + 1 - cfg.r_addr_bits, cs = cfg.w_frac + 2 - cfg.c_addr_bits;
  double rw = 0, cw = 0;
  for (std::int64_t i = 0; i < (std::int64_t{1} << cfg.r_addr_bits); ++i)
    for (std::int64_t j = 0; j <= 256; ++j) {
      const std::int64_t f = j == 256 ? (std::int64_t{1} << rs) - 1 : (j << rs) / 256;
      const std::int64_t q = (i << rs) + f;
      const double err = std::fabs(std::ldexp(static_cast<double>(m.r_interp(q)), -cfg.r_frac) -
                                   static_cast<double>(r_ld(std::ldexp(static_cast<double>(q), -cfg.q_frac))));
      rw = std::max(rw, err);
      ASSERT_LE(err, rb) << "q code " << q;
    }
  for (std::int64_t i = 0; (i << cs) < m.w_cut(); ++i)
    for (std::int64_t j = 0; j <= 256; ++j) {
      const std::int64_t f = j == 256 ? (std::int64_t{1} << cs) - 1 : (j << cs) / 256;
      const std::int64_t w = (i << cs) + f;
      if (w >= m.w_cut()) break;
      const double want = std::max(0.0, static_cast<double>(c_ld(std::ldexp(static_cast<double>(w), -cfg.w_frac))));
      const double err = std::fabs(std::ldexp(static_cast<double>(m.c_interp(w)), -cfg.c_frac) - want);
      cw = std::max(cw, err);
      ASSERT_LE(err, cb) << "w code " << w;
    }
  // Measured 1.57e-7 (R) and 1.61e-7 (C): both below 2^-22, so at most
  // k_max * 2^-22 = 0.08 output ulp (2^-16) from C, far less from R.
  EXPECT_LT(rw, std::ldexp(1.0, -22));
  EXPECT_LT(cw, std::ldexp(1.0, -22));
  RecordProperty("r_worst", std::to_string(rw));
  RecordProperty("c_worst", std::to_string(cw));
}

std::int64_t parse_word(const std::string& hex, int width) {
  const std::uint64_t u = std::stoull(hex, nullptr, 16);
  if (u >> (width - 1) & 1) return static_cast<std::int64_t>(u) - (std::int64_t{1} << (width - 1)) * 2;
  return static_cast<std::int64_t>(u);
}

void expect_readmemh_roundtrip(const Table& t, bool is_signed) {
  std::ostringstream os;
  write_readmemh(os, t);
  std::istringstream is(os.str());
  std::string line;
  std::size_t n = 0;
  while (std::getline(is, line)) {
    if (line.rfind("//", 0) == 0) continue;
    ASSERT_EQ(line.size(), static_cast<std::size_t>((t.fmt.width + 3) / 4)) << line;
    ASSERT_LT(n, t.entries.size());
    const std::int64_t v = is_signed ? parse_word(line, t.fmt.width)
                                     : static_cast<std::int64_t>(std::stoull(line, nullptr, 16));
    EXPECT_EQ(v, t.entries[n]) << t.name << "[" << n << "]";
    ++n;
  }
  EXPECT_EQ(n, t.entries.size());
}

// A lut table's entries come from double pow where its error bound settles
// the rounding: every entry equals MPFR's alone, over narrow and wide
// ranges, low and high n (large n: entries that underflow to 0) and ties
// (n = 2: (1 - q/2)^2 is exact in few bits).
TEST(Tables, LutEntriesEqualMpfrs) {
  for (double n : {2.0, 2.5, 7.0, 300.0, 1234.567, 4e4, 1e6})
    for (auto [addr, range, frac] : {std::array{10, 0, 16}, std::array{12, 3, 24}, std::array{8, 14, 40},
                                     std::array{14, 20, 30}, std::array{6, 1, 13}}) {
      UnitConfig c;
      c.r_addr_bits = addr, c.r_range_bits = range, c.r_frac = frac;
      const std::vector<std::int64_t> e = make_lut_entries(c, n);
      const int sh = addr + range - 1;
      ASSERT_EQ(e.size(), (std::size_t{1} << addr) + 1);
      for (std::size_t i = 0; i < e.size(); ++i)
        ASSERT_EQ(e[i], lut_entry_mpfr(static_cast<long>(i), sh, n, frac)) << n << " " << addr << " " << range << " " << i;
    }
}

TEST(Tables, ReadmemhRoundTrips) {
  const UnitConfig cfg = default_config();
  expect_readmemh_roundtrip(make_r_table(cfg), false);
  expect_readmemh_roundtrip(make_c_table(cfg), true);
  EXPECT_EQ(hex_word(-1, 30), "3fffffff");
  EXPECT_EQ(hex_word(0x1234, 17), "01234");
}

TEST(Tables, MaterialTablePacksKS2Coef) {
  const UnitConfig cfg = default_config();
  std::vector<MaterialConsts> mats;
  for (const auto& s : cfg.materials) mats.push_back(quantize_material(cfg, s.n, s.k));
  std::ostringstream os;
  write_material_readmemh(os, cfg, mats);
  std::istringstream is(os.str());
  std::string line;
  std::size_t i = 0;
  const int sb = cfg.s2_fmt().width, cb = cfg.coef_fmt().width;
  while (std::getline(is, line)) {
    if (line.rfind("//", 0) == 0) continue;
    ASSERT_LT(i, mats.size());
    // {k, s2, coef}: 3 + 36 + 32 = 71 bits = 18 hex digits.
    ASSERT_EQ(line.size(), 18u);
    const std::string lo = line.substr(line.size() - 16), hi = line.substr(0, line.size() - 16);
    const unsigned __int128 word =
        (static_cast<unsigned __int128>(std::stoull(hi, nullptr, 16)) << 64) | std::stoull(lo, nullptr, 16);
    EXPECT_EQ(static_cast<std::int64_t>(word & ((std::uint64_t{1} << cb) - 1)), mats[i].coef);
    EXPECT_EQ(static_cast<std::int64_t>((word >> cb) & ((std::uint64_t{1} << sb) - 1)), mats[i].s2);
    EXPECT_EQ(static_cast<int>(word >> (cb + sb)), mats[i].k);
    ++i;
  }
  EXPECT_EQ(i, mats.size());
}

}  // namespace
