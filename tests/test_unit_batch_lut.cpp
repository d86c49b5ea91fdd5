// The batch path of lut units (lobe = lut: stage 1, one read of the
// material's cos^n table, the rounding to y, no stages 3 to 5) against the
// scalar spec, bit for bit: the lut scene's plan, narrow and random widths,
// both modes and roundings, random and directed inputs (q at the table's
// interval ends and beside them, q past the table's range, N.H <= 0); and bad
// inputs named as eval names them, wherever they sit in the batch. Every
// kernel the machine has: the AVX2 one (where the CPU and the unit's widths
// allow it; the planned unit's always) and the blocked one (the units it
// does not fit, and every batch's last n % 8 samples).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "batch_check.hpp"
#include "domain.hpp"
#include "plan.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace lobefx {
namespace {

UnitConfig lut_config() {
  UnitConfig c = default_config();
  c.lobe = Lobe::lut;
  c.k_max = 1;
  c.r_addr_bits = 10;
  c.r_frac = 24;
  c.materials = {{2, 1}, {20, 1}, {100, 1}, {1000, 1, false}};
  return c;
}

Scene scene_file(const std::string& name) { return load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + name); }

using Inputs = testing_batch::BatchInputs;

// Random pairs (angles from 0 to past 90 degrees, lengths off 1, arbitrary
// codes), the corner grid, and directed pairs: q at the table's interval
// ends i 2^rs (a stride of them for large tables, the last ones always), the
// table's range end and past it, each with its neighbouring codes.
Inputs lut_inputs(const UnitModel& u, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> un(0, 1);
  const fx::Format f = u.config().input_fmt();
  const std::size_t nm = u.materials().size();
  Inputs in;
  for (std::size_t i = 0; i < count; ++i) {
    const auto m = static_cast<std::uint16_t>((i * 5 + i / 3) % nm);
    InputCodes c;
    if (i % 9 == 0) {
      for (auto& v : c)
        v = f.min_raw() + static_cast<std::int64_t>(g() % static_cast<std::uint64_t>(f.max_raw() - f.min_raw() + 1));
    } else {
      Vec3 N{nd(g), nd(g), nd(g)};
      N = (1 / norm(N)) * N;
      const double n = std::max(2.0, u.materials()[m].n);
      const double x = i % 4 == 0 ? 2 * un(g) : 4 * un(g) / std::sqrt(n);
      Vec3 T{nd(g), nd(g), nd(g)};
      T = T - dot(T, N) * N;
      T = (1 / norm(T)) * T;
      Vec3 H = std::cos(x) * N + std::sin(x) * T;
      if (i % 5 == 0) H = (1 + 1e-3 * nd(g)) * H;
      c = u.quantize(N, H);
    }
    in.push(c, m);
  }
  const std::vector<std::int64_t> v{f.min_raw(), -1, 0, 1, f.max_raw()};
  for (int i = 0; i < 5 * 5 * 5 * 5 * 5 * 5; ++i) {
    InputCodes c;
    for (int j = 0, r = i; j < 6; ++j, r /= 5) c[j] = v[static_cast<std::size_t>(r % 5)];
    in.push(c, static_cast<std::uint16_t>(i % nm));
  }
  const DatapathShape& K = u.shape();
  const double step = std::ldexp(1.0, K.rs - u.config().q_frac);  // one table interval in q
  const std::int64_t intervals = (K.q_lim >> K.rs) + 1;
  const std::int64_t stride = std::max<std::int64_t>(1, intervals / 64);
  std::vector<double> qs;
  for (std::int64_t i = 0; i <= intervals; i += stride) qs.push_back(static_cast<double>(i) * step);
  for (std::int64_t i = std::max<std::int64_t>(0, intervals - 3); i <= intervals; ++i)
    qs.push_back(static_cast<double>(i) * step);
  for (double d : {1e-6, 1e-3, 0.1}) qs.push_back(static_cast<double>(intervals) * step * (1 + d));
  for (std::uint16_t m = 0; m < nm; ++m)
    for (const double q : qs) {
      const double cx = 1 - std::min(q, 4.0) / 2;  // cos theta: q = 2 - 2 cos theta
      const double x = std::acos(std::clamp(cx, -1.0, 1.0));
      const InputCodes c0 = u.quantize({0, 0, 1}, {std::sin(x), 0, cx});
      for (std::int64_t d = -2; d <= 2; ++d) {
        InputCodes c = c0;
        c[3] = std::clamp(c[3] + d, f.min_raw(), f.max_raw());
        in.push(c, m);
      }
    }
  // Exact interval ends: power-of-two codes make q_full a multiple of 2^(qs+rs)
  // (chord: d = 2^k or 2^(k+1) in one component; dot: q_full = two - 2^(k+j+1)
  // and, below, N.H near 1),
  // each with its neighbours by one code.
  const int F = u.config().input_bits - 1;
  for (int k = 0; k < F; ++k)
    for (int j = std::max(0, k - 2); j <= std::min(F - 1, k + 2); ++j) {
      const std::int64_t pk = std::int64_t{1} << k, pj = std::int64_t{1} << j;
      for (const InputCodes& c0 : {InputCodes{pk, 0, 0, 0, 0, 0}, InputCodes{pk, 0, 0, -pk, 0, 0},
                                   InputCodes{pk, 0, 0, pj, 0, 0}, InputCodes{pk, 0, 0, 0, pj, 0}})
        for (std::int64_t d = -1; d <= 1; ++d) {
          InputCodes c = c0;
          c[0] = std::clamp(c[0] + d, f.min_raw(), f.max_raw());
          in.push(c, static_cast<std::uint16_t>((k + j + d + 1) % static_cast<int>(nm)));
        }
    }
  // dot near N.H = 1: N = H = (2^F - 2^m, 0, 0) gives q_full = 2^(F+m+2) - 2^(2m+1).
  for (int m = 0; m < F; ++m) {
    const std::int64_t x = (std::int64_t{1} << F) - (std::int64_t{1} << m);
    for (std::int64_t d = -1; d <= 1; ++d)
      in.push({std::clamp(x + d, f.min_raw(), f.max_raw()), 0, 0, x, 0, 0},
              static_cast<std::uint16_t>((m + d + 1) % static_cast<int>(nm)));
  }
  return in;
}

// eval_batch against eval for batch lengths across the 128-sample blocks,
// from odd starts, y alone and with out, nothing written past the end; the
// inputs reach the interval ends (f_r = 0) and N.H <= 0 (and q past the
// table where it is cut).
void expect_batch_equals_scalar(const UnitModel& u, const Inputs& in, const std::string& label) {
  ASSERT_TRUE(u.config().table_lobe()) << label;
  const std::size_t total = in.codes.size();
  std::vector<UnitOutput> want(total);
  int ends = 0, kept = 0, le0 = 0, hi = 0;
  for (std::size_t i = 0; i < total; ++i) {
    want[i] = u.eval(in.codes[i], in.mats[i]);
    const StageTrace t = u.trace(in.codes[i], in.mats[i]);
    ASSERT_EQ(t.y, want[i].y);
    ASSERT_TRUE(t.lut);
    le0 += t.t_le0;
    hi += t.q_hi;
    if (!t.t_le0 && !t.q_hi) {
      ++kept;
      ends += t.f_r == 0 && t.i_r > 0;
    }
  }
  EXPECT_GT(kept, 0) << label;
  EXPECT_GT(ends, 0) << label;
  EXPECT_GT(le0, 0) << label;
  if (u.config().r_range_bits > 0) {
    EXPECT_GT(hi, 0) << label;
  }
  const auto lens = testing_batch::batch_lengths(20, {63, 127, 128, 129, 255, 256, 257, 1001}, total);
  testing_batch::expect_batch_slices_equal(u, in, want, lens, false, label);
}

bool cpu_avx2() { return __builtin_cpu_supports("avx2"); }

TEST(LutBatch, EqualsScalarForTheLutScenesPlan) {
  const UnitModel u(derive_plan(scene_file("lut.toml")).cfg);
  EXPECT_EQ(u.batch_uses_avx2(), cpu_avx2());
  expect_batch_equals_scalar(u, lut_inputs(u, 6000, 7), "lut.toml");
}

// Chord and dot, both roundings, the range cut and not, with and without
// the normalise stage.
TEST(LutBatch, EqualsScalarForBothModesAndRoundings) {
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
    for (fx::Rounding r : {fx::Rounding::half_up, fx::Rounding::truncate})
      for (int range : {0, 2}) {
        UnitConfig c = lut_config();
        c.mode = mode;
        c.rounding = r;
        c.r_range_bits = range;
        c.normalise = range == 0;
        const UnitModel u(c);
        EXPECT_EQ(u.batch_uses_avx2(), cpu_avx2());
        const std::string label = std::string(mode == AngleMode::chord ? "chord" : "dot") +
                                   (r == fx::Rounding::half_up ? " half_up" : " truncate") + " range " +
                                   std::to_string(range);
        expect_batch_equals_scalar(u, lut_inputs(u, 3000, 9), label);
      }
}

// Narrow units: the lut scene at its smallest output width, and hand narrowed
// widths (a small table, few fraction bits, r_frac = y_frac: no rounding).
TEST(LutBatch, EqualsScalarForNarrowWidths) {
  Scene s = scene_file("lut.toml");
  s.output_bits = SceneLimits::kOutputBitsMin;
  const UnitModel planned(derive_plan(s).cfg);
  expect_batch_equals_scalar(planned, lut_inputs(planned, 3000, 10), "lut.toml at the smallest output width");

  UnitConfig c = lut_config();
  c.input_bits = 12;
  c.q_frac = 16;
  c.theta2_frac = 16;
  c.r_addr_bits = 4;
  c.y_frac = 8;
  c.coef_frac = 8;
  c.out_frac = 8;
  c.materials = {{2, 1}, {50, 1}, {300, 1, false}};
  for (int rf : {8, 12})
    for (bool normalise : {true, false}) {
      c.r_frac = rf;
      c.normalise = normalise;
      std::optional<UnitModel> u;
      try {
        u.emplace(c);
      } catch (const DomainError& e) {
        FAIL() << "narrow lut unit refused: " << e.what();
      }
      expect_batch_equals_scalar(*u, lut_inputs(*u, 3000, 11),
                                 "narrow r_frac " + std::to_string(rf) + (normalise ? "" : " unnormalised"));
    }
}

// Random lut configurations around the planner's widths: the batch against
// eval, bit for bit.
TEST(LutBatch, EqualsScalarForRandomConfigurations) {
  std::mt19937_64 g(78);
  auto ri = [&](int lo, int hi) { return lo + static_cast<int>(g() % static_cast<unsigned>(hi - lo + 1)); };
  int built = 0, avx2 = 0;
  for (int r = 0; r < 60; ++r) {
    UnitConfig c = lut_config();
    c.input_bits = ri(10, 28);
    c.mode = g() % 3 ? AngleMode::chord : AngleMode::dot;
    c.y_frac = ri(6, 20);
    c.r_frac = std::min(40, c.y_frac + ri(0, 12));
    c.q_frac = ri(12, 40);
    c.r_addr_bits = ri(3, 11);
    c.r_range_bits = g() % 2 ? std::min(ri(0, 6), c.q_frac - c.r_addr_bits) : 0;
    c.normalise = g() % 4 != 0;
    c.out_frac = std::max(1, c.y_frac - ri(0, 4));
    c.rounding = g() % 3 ? fx::Rounding::half_up : fx::Rounding::truncate;
    c.materials.clear();
    for (int i = 0; i < 4; ++i)
      c.materials.push_back({2 + 2000 * std::pow(static_cast<double>(g() >> 11) * 0x1p-53, 2), 1, g() % 4 != 0});
    std::optional<UnitModel> u;
    try {
      u.emplace(c);
    } catch (const DomainError&) {  // widths that do not make a unit
      continue;
    }
    ++built;
    avx2 += u->batch_uses_avx2();
    const std::string label = "random lut configuration " + std::to_string(r) + "\n" + c.describe();
    testing_batch::expect_whole_batch_equal(*u, lut_inputs(*u, 700, 200 + static_cast<std::uint64_t>(r)), false, label);
  }
  EXPECT_GE(built, 30);
  if (cpu_avx2()) {  // the AVX2 kernel over whole blocks, the blocked one for the tails
    EXPECT_GE(avx2, 10);
  }
  RecordProperty("built", built);
  RecordProperty("avx2", avx2);
}

// A bad code or material anywhere in a 300-sample batch, from odd offsets:
// the batch throws the DomainError eval throws for that sample (same field,
// same message); a good batch never throws.
TEST(LutBatch, RejectsABadInputAsEvalNamesIt) {
  const UnitModel m(lut_config());
  constexpr std::size_t kN = 300;
  std::vector<std::int32_t> a[6];
  std::vector<std::uint16_t> mats(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>((i * 7919 + j * 104729) % (1 << 22)) - (1 << 21));
    mats[i] = static_cast<std::uint16_t>(i % 4);
  }
  std::vector<std::int64_t> y(kN), out(kN);
  auto codes = [&](std::size_t i) { return InputCodes{a[0][i], a[1][i], a[2][i], a[3][i], a[4][i], a[5][i]}; };
  auto eval_error = [&](std::size_t i) -> std::string {
    try {
      m.eval(codes(i), mats[i]);
      return "";
    } catch (const DomainError& e) {
      return e.field() + ": " + e.what();
    }
  };
  auto batch_error = [&](std::size_t at) -> std::string {
    try {
      m.eval_batch(InputBatch{a[0].data() + at, a[1].data() + at, a[2].data() + at, a[3].data() + at,
                              a[4].data() + at, a[5].data() + at, mats.data() + at, kN - at, nullptr},
                   y.data(), out.data());
      return "";
    } catch (const DomainError& e) {
      return e.field() + ": " + e.what();
    }
  };
  for (std::size_t at : {0u, 1u, 3u}) EXPECT_EQ(batch_error(at), "");
  const std::int32_t bad[] = {1 << 23, -(1 << 23) - 1, INT32_MAX, INT32_MIN};
  for (std::size_t at : {0u, 3u})
    for (std::size_t pos = at; pos < kN; pos += (pos < 140 ? 1 : 7)) {
      for (std::int32_t v : bad) {
        const int comp = static_cast<int>((pos + static_cast<std::size_t>(v & 7)) % 6);
        const std::int32_t keep = a[comp][pos];
        a[comp][pos] = v;
        const std::string want = eval_error(pos);
        ASSERT_NE(want, "") << pos << " " << v;
        ASSERT_EQ(batch_error(at), want) << "at " << at << " position " << pos;
        a[comp][pos] = keep;
      }
      const std::uint16_t keep = mats[pos];
      mats[pos] = 4;  // four materials
      ASSERT_EQ(batch_error(at), eval_error(pos)) << "at " << at << " position " << pos;
      ASSERT_EQ(batch_error(at).rfind("material: ", 0), 0u) << "at " << at << " position " << pos;
      mats[pos] = keep;
    }
}

}  // namespace
}  // namespace lobefx
