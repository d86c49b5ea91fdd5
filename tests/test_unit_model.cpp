// The bit-accurate unit model (core/fixed/unit_model.hpp): its configuration and
// material constants, the datapath re-derived independently from the header's
// description with the fx primitives, trace/scalar/batch agreement, the
// corners (x = 0, t <= 0, the cutoff) and the argument checks.
#include <gtest/gtest.h>

#include <cstdint>

#include <cmath>
#include <numbers>
#include <random>

#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "rtl_emit.hpp"
#include "unit_model.hpp"

namespace {

using namespace lobefx;
using fx::i128;

TEST(UnitConfig, DefaultIsValidAndDescribed) {
  const UnitConfig c = default_config();
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.input_bits, 24);
  EXPECT_EQ(c.mode, AngleMode::chord);
  EXPECT_EQ(c.k_max, 5);
  EXPECT_EQ(c.k_bits(), 3);
  EXPECT_EQ(c.input_fmt().str(), "s24.23");
  EXPECT_EQ(c.q_fmt().str(), "u35.34");
  EXPECT_EQ(c.y_fmt().str(), "u17.16");
  EXPECT_EQ(c.s2_fmt().str(), "u36.22");
  const std::string d = c.describe();
  for (const char* key : {"input_bits = 24", "mode = chord", "k_max = 5", "normalise = on"})
    EXPECT_NE(d.find(key), std::string::npos) << key;
}

TEST(UnitConfig, ValidateNamesTheBadField) {
  auto expect_field = [](UnitConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "no error for " << field;
    } catch (const DomainError& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  UnitConfig c = default_config();
  c.input_bits = 3;
  expect_field(c, "input_bits");
  c = default_config();
  c.input_bits = 31;
  expect_field(c, "input_bits");
  c = default_config();
  c.r_addr_bits = 40;
  expect_field(c, "r_addr_bits");
  c = default_config();
  c.n_max = 1e5;  // 0.95e5 does not fit s2 u36.22
  expect_field(c, "n_max");
  c = default_config();
  c.y_frac = 40;
  expect_field(c, "y_frac");
  c = default_config();
  c.materials.push_back({50, 6});
  expect_field(c, "k");
  EXPECT_THROW(parse_angle_mode("acos"), DomainError);
  EXPECT_EQ(parse_angle_mode("dot"), AngleMode::dot);
}

TEST(UnitConfig, MaterialConstantsRoundedOnce) {
  const UnitConfig c = default_config();
  const MaterialConsts m = quantize_material(c, 100, 2);
  EXPECT_EQ(m.s2, static_cast<std::int64_t>(47.5 * (1 << 22)));  // exact
  const MaterialConsts m3 = quantize_material(c, 1000, 3);
  // 950/3 * 2^22 = 1328196266.67 -> 1328196267
  EXPECT_EQ(m3.s2, 1328196267);
  for (auto [n, k] : std::vector<std::pair<double, int>>{{2, 1}, {20, 1}, {1000, 3}, {10000, 1}, {10000, 5}}) {
    const MaterialConsts q = quantize_material(c, n, k);
    EXPECT_LE(std::fabs(fx::to_double(q.coef, c.coef_frac) - coef(n, k)), std::ldexp(0.5, -c.coef_frac));
    EXPECT_LE(std::fabs(fx::to_double(q.s2, c.s2_frac) - 0.95 * n / k), std::ldexp(0.5, -c.s2_frac) * 1.0001);
  }
  EXPECT_THROW(quantize_material(c, 100, 6), DomainError);        // k > k_max
  EXPECT_THROW(quantize_material(c, 20000, 1), DomainError);      // n > n_max
  EXPECT_THROW(quantize_material(c, 5.2, 5), DomainError);        // 0.95 n < k
  EXPECT_THROW(quantize_material(c, 3, 3), DomainError);          // k >= n
  EXPECT_THROW(quantize_material(c, std::nan(""), 1), DomainError);
  EXPECT_THROW(quantize_material(c, 10, 0), DomainError);
}

// The datapath of unit_model.hpp transcribed literally with the fx
// primitives: an independent reading of the specification.
struct SpecOut {
  std::int64_t q, r, theta2, w, c, y, out;
};
SpecOut spec(const UnitModel& m, const InputCodes& in, std::uint32_t mat) {
  const UnitConfig& c = m.config();
  const fx::Rounding rm = c.rounding;
  const auto sat = fx::Overflow::saturate;
  const int F = c.input_bits - 1;
  i128 q_full = 0;
  if (c.mode == AngleMode::chord) {
    for (int i = 0; i < 3; ++i) {
      const std::int64_t d = fx::sub(in[i], F, in[i + 3], F, fx::sfmt(c.input_bits + 1, F), rm, sat);
      q_full += i128{d} * d;
    }
  } else {
    i128 p = 0;
    for (int i = 0; i < 3; ++i) p += i128{in[i]} * in[i + 3];
    q_full = (i128{2} << (2 * F)) - 2 * p;
    if (q_full < 0) q_full = 0;
  }
  const bool t_le0 = q_full >= (i128{2} << (2 * F));
  SpecOut o{};
  o.q = fx::convert(q_full, 2 * F, c.q_fmt(), rm, sat);
  // R(q): linear interpolation between the two entries around q.
  const Table& R = m.r_table();
  const int rs = c.q_frac + 1 - c.r_addr_bits;
  const std::int64_t ir = o.q >> rs, fr = o.q - (ir << rs);
  o.r = R.entries[ir] + fx::mul(R.entries[ir + 1] - R.entries[ir], 0, fr, rs, fx::sfmt(62, 0), rm, sat);
  o.theta2 = fx::mul(o.q, c.q_frac, o.r, c.r_frac, c.theta2_fmt(), rm, sat);
  const MaterialConsts& mc = m.materials()[mat];
  const std::int64_t w_r = fx::mul(mc.s2, c.s2_frac, o.theta2, c.theta2_frac, fx::ufmt(62, c.w_frac), rm, sat);
  const bool cut = w_r >= m.w_cut();
  o.w = cut ? 0 : w_r;
  const Table& C = m.c_table();
  const int cs = c.w_frac + 2 - c.c_addr_bits;
  const std::int64_t ic = o.w >> cs, fc = o.w - (ic << cs);
  std::int64_t ci = C.entries[ic] + fx::mul(C.entries[ic + 1] - C.entries[ic], 0, fc, cs, fx::sfmt(62, 0), rm, sat);
  o.c = std::clamp<std::int64_t>(ci, 0, std::int64_t{1} << c.c_frac);
  std::int64_t p = o.c;
  for (int j = 2; j <= mc.k; ++j) p = fx::mul(p, c.c_frac, o.c, c.c_frac, c.c_fmt(), rm, sat);
  o.y = (t_le0 || cut) ? 0 : fx::convert(p, c.c_frac, c.y_fmt(), rm, sat);
  o.out = c.normalise ? fx::mul(mc.coef, c.coef_frac, o.y, c.y_frac, c.out_fmt(), rm, sat) : 0;
  return o;
}

UnitConfig config_with_materials(AngleMode mode, fx::Rounding r = fx::Rounding::half_up) {
  UnitConfig c = default_config();
  c.mode = mode;
  c.rounding = r;
  c.materials = {{2, 1}, {20, 1}, {100, 2}, {1000, 3}, {10000, 5}, {10000, 1}, {7.5, 4}};
  return c;
}

// Random unit-ish pairs near each other plus arbitrary codes.
std::vector<InputCodes> random_codes(const UnitModel& m, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<InputCodes> out;
  const fx::Format f = m.config().input_fmt();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 N{nd(g), nd(g), nd(g)};
    N = (1 / norm(N)) * N;
    const double s = std::pow(10.0, -4 * u(g) - 1);
    Vec3 H{N.x + s * nd(g), N.y + s * nd(g), N.z + s * nd(g)};
    H = (1 / norm(H)) * H;
    if (i % 7 == 0) {  // arbitrary codes anywhere in the range, lengths far from 1
      InputCodes c;
      for (auto& v : c) v = f.min_raw() + static_cast<std::int64_t>(g() % static_cast<std::uint64_t>(f.max_raw() - f.min_raw() + 1));
      out.push_back(c);
    } else {
      out.push_back(m.quantize(N, H));
    }
  }
  return out;
}

TEST(UnitModel, MatchesTheWrittenSpecificationInEveryMode) {
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
    for (fx::Rounding r : {fx::Rounding::half_up, fx::Rounding::truncate}) {
      const UnitModel m(config_with_materials(mode, r));
      for (const InputCodes& in : random_codes(m, 20000, 3)) {
        for (std::uint32_t mat = 0; mat < m.materials().size(); ++mat) {
          const SpecOut s = spec(m, in, mat);
          const StageTrace t = m.trace(in, mat);
          ASSERT_EQ(t.q, s.q);
          ASSERT_EQ(t.r, s.r);
          ASSERT_EQ(t.theta2, s.theta2);
          ASSERT_EQ(t.w, s.w);
          ASSERT_EQ(t.c, s.c);
          ASSERT_EQ(t.y, s.y) << name(mode) << " " << fx::name(r) << "\n" << to_string(t);
          ASSERT_EQ(t.out, s.out);
        }
      }
    }
}

// Batch (its AVX2 path where the CPU and the widths allow it, the scalar
// block path otherwise) against scalar eval, in several configurations.
TEST(UnitModel, BatchEqualsScalarInEveryConfiguration) {
  std::vector<UnitConfig> cfgs;
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
    for (fx::Rounding r : {fx::Rounding::half_up, fx::Rounding::truncate}) cfgs.push_back(config_with_materials(mode, r));
  UnitConfig narrow = config_with_materials(AngleMode::chord);
  narrow.input_bits = 16;  // q_full has fewer fraction bits than q: exact left shift
  cfgs.push_back(narrow);
  UnitConfig wide_coef = config_with_materials(AngleMode::chord);
  wide_coef.coef_frac = 24;  // coef u36.24: too wide for the AVX2 lanes
  cfgs.push_back(wide_coef);
  for (const UnitConfig& c : cfgs) {
    const UnitModel m(c);
    if (__builtin_cpu_supports("avx2")) {
      EXPECT_EQ(m.batch_uses_avx2(), c.coef_frac == 20) << name(c.mode);
    }
    const auto codes = random_codes(m, 1003, 21);
    std::vector<std::int32_t> a[6];
    std::vector<std::uint16_t> mats;
    for (std::size_t i = 0; i < codes.size(); ++i) {
      for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>(codes[i][j]));
      mats.push_back(static_cast<std::uint16_t>((i * 7) % m.materials().size()));
    }
    InputBatch b{a[0].data(), a[1].data(), a[2].data(), a[3].data(), a[4].data(), a[5].data(), mats.data(), codes.size()};
    std::vector<std::int64_t> y(codes.size()), out(codes.size());
    m.eval_batch(b, y.data(), out.data());
    for (std::size_t i = 0; i < codes.size(); ++i) {
      const UnitOutput o = m.eval(codes[i], mats[i]);
      ASSERT_EQ(o.y, y[i]) << name(c.mode) << " B " << c.input_bits << " sample " << i;
      ASSERT_EQ(o.out, out[i]) << name(c.mode) << " B " << c.input_bits << " sample " << i;
    }
  }
}

// Every named configuration: batch against scalar over random codes and a
// corner grid (extreme, zero and unit codes in every component), for batch
// lengths that leave every tail size of the AVX2 path, from an unaligned start.
TEST(UnitModel, BatchEqualsScalarForNamedConfigurationsAndLengths) {
  for (const std::string& name : rtl_config_names()) {
    const UnitModel m(rtl_config(name));
    if (name == "default" && __builtin_cpu_supports("avx2")) {
      EXPECT_TRUE(m.batch_uses_avx2());
    }
    std::vector<InputCodes> codes = random_codes(m, 20000, 97);
    const fx::Format f = m.config().input_fmt();
    const std::int64_t v[5] = {f.min_raw(), -1, 0, 1, f.max_raw()};
    for (int i = 0; i < 5 * 5 * 5 * 5 * 5 * 5; ++i) {
      InputCodes c;
      for (int j = 0, r = i; j < 6; ++j, r /= 5) c[j] = v[r % 5];
      codes.push_back(c);
    }
    std::vector<std::int32_t> a[6];
    std::vector<std::uint16_t> mats;
    for (std::size_t i = 0; i < codes.size(); ++i) {
      for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>(codes[i][j]));
      mats.push_back(static_cast<std::uint16_t>((i * 5 + i / 3) % m.materials().size()));
    }
    std::vector<UnitOutput> want(codes.size());
    for (std::size_t i = 0; i < codes.size(); ++i) want[i] = m.eval(codes[i], mats[i]);
    for (std::size_t len : {std::size_t{1}, std::size_t{3}, std::size_t{5}, std::size_t{7}, std::size_t{8},
                            std::size_t{9}, std::size_t{15}, std::size_t{127}, std::size_t{128}, std::size_t{129},
                            std::size_t{1001}, codes.size() - 1}) {
      const std::size_t at = 1;  // odd start: no alignment assumed
      const std::size_t n = std::min(len, codes.size() - at);
      InputBatch b{a[0].data() + at, a[1].data() + at, a[2].data() + at, a[3].data() + at,
                   a[4].data() + at, a[5].data() + at, mats.data() + at, n};
      std::vector<std::int64_t> y(n + 1, -7), out(n + 1, -7);
      m.eval_batch(b, y.data(), out.data());
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(y[i], want[at + i].y) << name << " length " << n << " sample " << at + i;
        ASSERT_EQ(out[i], want[at + i].out) << name << " length " << n << " sample " << at + i;
      }
      EXPECT_EQ(y[n], -7);  // nothing written past the end
      EXPECT_EQ(out[n], -7);
    }
  }
}

TEST(UnitModel, TraceScalarAndBatchAgree) {
  const UnitModel m(config_with_materials(AngleMode::chord));
  const auto codes = random_codes(m, 5000, 11);
  std::vector<std::int32_t> a[6];
  std::vector<std::uint16_t> mats;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>(codes[i][j]));
    mats.push_back(static_cast<std::uint16_t>(i % m.materials().size()));
  }
  InputBatch b{a[0].data(), a[1].data(), a[2].data(), a[3].data(), a[4].data(), a[5].data(), mats.data(), codes.size()};
  std::vector<std::int64_t> y(codes.size()), out(codes.size());
  m.eval_batch(b, y.data(), out.data());
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const UnitOutput o = m.eval(codes[i], mats[i]);
    const StageTrace t = m.trace(codes[i], mats[i]);
    ASSERT_EQ(o.y, y[i]);
    ASSERT_EQ(o.out, out[i]);
    ASSERT_EQ(t.y, o.y);
    ASSERT_EQ(t.out, o.out);
    ASSERT_EQ(t.p[t.k - 1], t.p[t.k_max - 1]);  // the chain holds once j > k
  }
  // Batch input is checked like scalar input.
  a[2][17] = 1 << 23;  // one past s24.23's largest code
  EXPECT_THROW(m.eval_batch(b, y.data()), DomainError);
  a[2][17] = 0;
  mats[5] = 99;
  EXPECT_THROW(m.eval_batch(b, y.data()), DomainError);
}

TEST(UnitModel, CornerXZeroGivesExactlyOne) {
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot}) {
    const UnitModel m(config_with_materials(mode));
    for (const Vec3& N : {Vec3{0, 0, 1}, Vec3{1, 0, 0}, Vec3{0, -1, 0}, Vec3{0.6, 0.8, 0}, Vec3{0.48, 0.6, 0.64}}) {
      const InputCodes in = m.quantize(N, N);
      for (std::uint32_t mat = 0; mat < m.materials().size(); ++mat) {
        const StageTrace t = m.trace(in, mat);
        if (mode == AngleMode::chord) {
          EXPECT_EQ(t.q, 0);
          EXPECT_EQ(t.y, std::int64_t{1} << m.config().y_frac) << to_string(t);
        } else {
          // Dot mode sees the length error: 2 - 2 N.N is not 0 for |N| != 1.
          EXPECT_GE(t.y, (std::int64_t{1} << m.config().y_frac) - 400) << to_string(t);
        }
      }
    }
  }
}

TEST(UnitModel, CornerBehindTheSurfaceIsZero) {
  const UnitModel m(config_with_materials(AngleMode::chord));
  const Vec3 N{0, 0, 1};
  for (double x : {std::numbers::pi / 2, 2.0, 3.0, std::numbers::pi}) {
    const Vec3 H{std::sin(x), 0, std::cos(x)};
    const StageTrace t = m.trace(m.quantize(N, H), 0);  // n = 2, k = 1: the widest lobe
    EXPECT_EQ(t.y, 0);
    if (x > std::numbers::pi / 2) {
      EXPECT_TRUE(t.t_le0) << x;
    }
  }
}

TEST(UnitModel, CornerTheCutoff) {
  const UnitModel m(config_with_materials(AngleMode::chord));
  for (std::uint32_t mat = 0; mat < m.materials().size(); ++mat) {
    const double n = m.materials()[mat].n;
    const int k = m.materials()[mat].k;
    const double g = gran(n, k);
    const Vec3 N{0.6, 0, 0.8};
    auto at = [&](double x) {
      const Vec3 P{0.8, 0, -0.6};
      return Vec3{std::cos(x) * N.x + std::sin(x) * P.x, 0, std::cos(x) * N.z + std::sin(x) * P.z};
    };
    const StageTrace past = m.trace(m.quantize(N, at(g * 1.01)), mat);
    EXPECT_TRUE(past.cut) << n << "," << k;
    EXPECT_EQ(past.y, 0);
    const StageTrace inside = m.trace(m.quantize(N, at(g * 0.9)), mat);
    EXPECT_FALSE(inside.cut);
    const double want = f_mod(g * 0.9, n, k);
    EXPECT_NEAR(m.y_value(inside.y), want, 2 * std::ldexp(1.0, -m.config().y_frac) + 1e-4 * std::sqrt(n)) << n;
  }
}

TEST(UnitModel, QuantizeRoundsHalfUpAndSaturates) {
  const UnitModel m(default_config());
  const fx::Format f = m.config().input_fmt();
  EXPECT_EQ(m.quantize_component(1.0), f.max_raw());
  EXPECT_EQ(m.quantize_component(-1.0), f.min_raw());
  EXPECT_EQ(m.quantize_component(2.5), f.max_raw());
  EXPECT_EQ(m.quantize_component(0.5), 1 << 22);
  EXPECT_EQ(m.quantize_component(std::ldexp(1.5, -23)), 2);   // tie -> up
  EXPECT_EQ(m.quantize_component(-std::ldexp(1.5, -23)), -1); // tie -> up
  EXPECT_THROW(m.quantize_component(std::nan("")), DomainError);
  EXPECT_THROW(m.quantize_component(INFINITY), DomainError);
}

TEST(UnitModel, RejectsCodesOutsideTheInputFormatAndBadMaterials) {
  const UnitModel m(default_config());
  InputCodes in{0, 0, (1 << 23) - 1, 0, 0, (1 << 23) - 1};
  EXPECT_NO_THROW(m.eval(in, 0));
  in[4] = 1 << 23;
  try {
    m.eval(in, 0);
    ADD_FAILURE();
  } catch (const DomainError& e) {
    EXPECT_EQ(e.field(), "hy code");
  }
  in[4] = 0;
  EXPECT_THROW(m.eval(in, 4), DomainError);
  EXPECT_THROW(m.trace(in, 77), DomainError);
}

// The batch finds a bad code or material wherever it sits (the AVX2 path
// checks inside its first pass): every position of a 300-sample batch, from
// odd offsets, every kind of out-of-range value; a good batch never throws.
TEST(UnitModel, BatchRejectsABadCodeAtEveryPosition) {
  const UnitModel m(default_config());
  constexpr std::size_t kN = 300;
  std::vector<std::int32_t> a[6];
  std::vector<std::uint16_t> mats(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>((i * 7919 + j * 104729) % (1 << 22)) - (1 << 21));
    mats[i] = static_cast<std::uint16_t>(i % 4);
  }
  std::vector<std::int64_t> y(kN), out(kN);
  auto batch = [&](std::size_t at) {
    return InputBatch{a[0].data() + at, a[1].data() + at, a[2].data() + at, a[3].data() + at,
                      a[4].data() + at, a[5].data() + at, mats.data() + at, kN - at};
  };
  for (std::size_t at : {0u, 1u, 3u}) EXPECT_NO_THROW(m.eval_batch(batch(at), y.data(), out.data()));
  const std::int32_t bad[] = {1 << 23, -(1 << 23) - 1, INT32_MAX, INT32_MIN, (1 << 24), -(1 << 30)};
  for (std::size_t at : {0u, 1u, 3u})
    for (std::size_t pos = at; pos < kN; pos += 7) {
      for (std::int32_t v : bad) {
        const int comp = static_cast<int>(pos % 6);
        const std::int32_t keep = a[comp][pos];
        a[comp][pos] = v;
        EXPECT_THROW(m.eval_batch(batch(at), y.data(), out.data()), DomainError) << pos << " " << v;
        a[comp][pos] = keep;
      }
      const std::uint16_t keep = mats[pos];
      mats[pos] = 4;  // four materials
      EXPECT_THROW(m.eval_batch(batch(at), y.data(), out.data()), DomainError) << pos;
      mats[pos] = keep;
    }
}

TEST(UnitModel, NormaliseStageScalesY) {
  UnitConfig c = config_with_materials(AngleMode::chord);
  const UnitModel m(c);
  const InputCodes in = m.quantize({0, 0, 1}, {0.001, 0, 1});
  for (std::uint32_t mat = 0; mat < m.materials().size(); ++mat) {
    const UnitOutput o = m.eval(in, mat);
    const double want = coef(m.materials()[mat].n, m.materials()[mat].k) * m.y_value(o.y);
    EXPECT_NEAR(m.out_value(o.out), want, want * 1e-5 + std::ldexp(1.0, -c.out_frac));
  }
  c.normalise = false;
  const UnitModel off(c);
  EXPECT_EQ(off.eval(in, 1).out, 0);
  EXPECT_EQ(off.eval(in, 1).y, m.eval(in, 1).y);
}

TEST(UnitModel, ImpliedAngleOfTheExactQ) {
  const UnitModel m(default_config());
  const InputCodes in = m.quantize({0, 0, 1}, {0.6, 0, 0.8});
  const Vec3 Nq = m.component_values(in, false), Hq = m.component_values(in, true);
  // For these nearly unit vectors both readings agree to the input resolution.
  EXPECT_NEAR(m.implied_angle(in), angle_between(Nq, Hq), 1e-6);
  EXPECT_NEAR(m.q_exact(in), dot(Nq - Hq, Nq - Hq), 1e-15);
}

}  // namespace
