// The batch path of Blinn units (lobe = blinn: the L/q table, the exp stage,
// no power stage) against the scalar spec, bit for bit: the Blinn scene's
// plan, per-pixel n over its whole range, narrow and odd widths, both modes
// and roundings, random and directed inputs (every shift e of the exp stage,
// both sides of the zero cut, N.H <= 0, q past the table's range); and bad
// inputs named as eval names them, wherever they sit in the batch. Every
// kernel the machine has: the AVX2 one (where the CPU and the unit's widths
// allow it; the planned units' always) and the blocked one (the units it
// does not fit, and every batch's last n % 8 samples).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <set>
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

UnitConfig blinn_config() {
  UnitConfig c = default_config();
  c.lobe = Lobe::blinn;
  c.k_max = 1;
  c.materials = {{2, 1}, {20, 1}, {1000, 1}, {10000, 1}};
  return c;
}

// A per-pixel Blinn unit: n codes over [0, 2^14 - 1], one per-pixel material
// over [2, 1e4] (normalised), one without normalisation and two fixed ones.
UnitConfig per_pixel_config() {
  UnitConfig c = blinn_config();
  c.per_pixel_n = true;
  c.n_int_bits = 14;
  c.materials = {{10000, 1, true, true, 2}, {40, 1}, {500, 1, false, true, 3}, {2, 1}};
  return c;
}

Scene scene_file(const std::string& name) { return load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + name); }

using Inputs = testing_batch::BatchInputs;

// The n code a sample of material m carries: per pixel, the n range's ends
// and their neighbours, the n input's ends, or random in the input's range; a
// fixed material's (ignored) anything.
std::uint32_t n_code_for(const UnitModel& u, std::uint16_t m, std::mt19937_64& g) {
  const auto n_max = static_cast<std::uint32_t>(u.config().n_fmt().max_raw());
  const MaterialConsts& mc = u.materials()[m];
  if (!mc.per_pixel) return static_cast<std::uint32_t>(g());
  const auto lo = static_cast<std::uint32_t>(u.quantize_n(mc.n_lo)), hi = static_cast<std::uint32_t>(u.quantize_n(mc.n));
  const std::uint32_t ends[] = {0, 1, lo, lo + 1, hi - 1, hi, n_max - 1, n_max};
  if (g() % 3 == 0) return ends[g() % 8];
  return g() % 2 ? lo + static_cast<std::uint32_t>(g() % (hi - lo + 1))
                 : static_cast<std::uint32_t>(g() % (std::uint64_t{n_max} + 1));
}

// The n a sample sees (its material's, or its per-pixel code's).
double n_of(const UnitModel& u, std::uint16_t m, std::uint32_t nc) {
  return u.materials()[m].per_pixel ? u.n_value(nc) : u.materials()[m].n;
}

// Random pairs (angles from 0 to past 90 degrees, lengths off 1, arbitrary
// codes), the corner grid (extreme, zero and unit codes in every component),
// and directed pairs: for each material the angles where w = n L(q) is
// e + 1/2 for every shift e and just either side of the zero cut W_CUT =
// y_frac + 2, each with its neighbouring codes.
Inputs blinn_inputs(const UnitModel& u, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> un(0, 1);
  const fx::Format f = u.config().input_fmt();
  const std::size_t nm = u.materials().size();
  Inputs in;
  for (std::size_t i = 0; i < count; ++i) {
    const auto m = static_cast<std::uint16_t>((i * 5 + i / 3) % nm);
    const std::uint32_t nc = n_code_for(u, m, g);
    InputCodes c;
    if (i % 9 == 0) {
      for (auto& v : c)
        v = f.min_raw() + static_cast<std::int64_t>(g() % static_cast<std::uint64_t>(f.max_raw() - f.min_raw() + 1));
    } else {
      Vec3 N{nd(g), nd(g), nd(g)};
      N = (1 / norm(N)) * N;
      // angles over the lobe of this n (a few times its width) or anywhere
      const double n = std::max(2.0, n_of(u, m, nc));
      const double x = i % 4 == 0 ? 2 * un(g) : 4 * un(g) / std::sqrt(n);
      Vec3 T{nd(g), nd(g), nd(g)};
      T = T - dot(T, N) * N;
      T = (1 / norm(T)) * T;
      Vec3 H = std::cos(x) * N + std::sin(x) * T;
      if (i % 5 == 0) H = (1 + 1e-3 * nd(g)) * H;
      c = u.quantize(N, H);
    }
    in.push(c, m, nc);
  }
  const std::vector<std::int64_t> v{f.min_raw(), -1, 0, 1, f.max_raw()};
  for (int i = 0; i < 5 * 5 * 5 * 5 * 5 * 5; ++i) {
    InputCodes c;
    for (int j = 0, r = i; j < 6; ++j, r /= 5) c[j] = v[static_cast<std::size_t>(r % 5)];
    const auto m = static_cast<std::uint16_t>(i % nm);
    in.push(c, m, n_code_for(u, m, g));
  }
  const int yf = u.config().y_frac;
  for (std::uint16_t m = 0; m < nm; ++m)
    for (int rep = 0; rep < 3; ++rep) {
      const std::uint32_t nc = n_code_for(u, m, g);
      const double n = n_of(u, m, nc);
      if (!(n > 0)) continue;
      std::vector<double> ws;
      for (int e = 0; e <= yf + 1; ++e) ws.push_back(e + 0.5);
      for (double d : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) ws.push_back(yf + 2 + d);
      for (const double w : ws) {
        const double cx = std::exp2(-w / n);  // cos theta
        const double x = std::acos(std::clamp(cx, -1.0, 1.0));
        const InputCodes c0 = u.quantize({0, 0, 1}, {std::sin(x), 0, cx});
        for (std::int64_t d = -2; d <= 2; ++d) {
          InputCodes c = c0;
          c[3] = std::clamp(c[3] + d, f.min_raw(), f.max_raw());
          in.push(c, m, nc);
        }
      }
    }
  return in;
}

// eval_batch against eval for batch lengths across the 128-sample blocks,
// from odd starts, y alone and with out, nothing written past the end, and
// without n codes (n = 0 everywhere); the inputs reach every shift e, both
// sides of the zero cut and N.H <= 0 (and q past the table where it is cut).
void expect_batch_equals_scalar(const UnitModel& u, const Inputs& in, const std::string& label) {
  ASSERT_TRUE(u.config().exp_stage()) << label;
  const std::size_t total = in.codes.size();
  std::vector<UnitOutput> want(total);
  std::set<std::int64_t> es;
  int cut = 0, kept = 0, le0 = 0, hi = 0;
  for (std::size_t i = 0; i < total; ++i) {
    want[i] = u.eval(in.codes[i], in.mats[i], in.n[i]);
    const StageTrace t = u.trace(in.codes[i], in.mats[i], in.n[i]);
    ASSERT_EQ(t.y, want[i].y);
    cut += t.cut;
    le0 += t.t_le0;
    hi += t.q_hi;
    if (!t.cut && !t.t_le0 && !t.q_hi) {
      ++kept;
      es.insert(t.e);
    }
  }
  EXPECT_GT(cut, 0) << label;
  EXPECT_GT(kept, 0) << label;
  EXPECT_GT(le0, 0) << label;
  if (u.config().r_range_bits > 0) {
    EXPECT_GT(hi, 0) << label;
  }
  for (std::int64_t e = 0; e <= u.config().y_frac + 1; ++e) EXPECT_TRUE(es.count(e)) << label << ": e = " << e;
  const auto lens = testing_batch::batch_lengths(20, {63, 127, 128, 129, 255, 256, 257, 1001}, total);
  testing_batch::expect_batch_slices_equal(u, in, want, lens, true, label);
  testing_batch::expect_batch_without_n_equals(u, in, label);
}

bool cpu_avx2() { return __builtin_cpu_supports("avx2"); }

TEST(BlinnBatch, EqualsScalarForTheBlinnScenesPlan) {
  const UnitModel u(derive_plan(scene_file("blinn.toml")).cfg);
  EXPECT_GT(u.config().r_range_bits, 0);
  EXPECT_EQ(u.batch_uses_avx2(), cpu_avx2());
  expect_batch_equals_scalar(u, blinn_inputs(u, 6000, 7), "blinn.toml");
}

// glossmap.toml as a Blinn unit: the plan's per-pixel n input and its n range.
TEST(BlinnBatch, EqualsScalarForAPlannedPerPixelNUnit) {
  Scene s = scene_file("glossmap.toml");
  s.lobe = Lobe::blinn;
  const UnitModel u(derive_plan(s).cfg);
  ASSERT_TRUE(u.config().per_pixel_n);
  EXPECT_EQ(u.batch_uses_avx2(), cpu_avx2());  // its l saturates past the lobe: the kernel clamps it
  expect_batch_equals_scalar(u, blinn_inputs(u, 6000, 8), "glossmap.toml as blinn");
}

// Per-pixel n at the ends of its range (n = 2 and 1e4, the input's 0 and
// 2^14 - 1), with fixed materials beside it; chord and dot, both roundings.
TEST(BlinnBatch, EqualsScalarForPerPixelNOverItsRange) {
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
    for (fx::Rounding r : {fx::Rounding::half_up, fx::Rounding::truncate}) {
      UnitConfig c = per_pixel_config();
      c.mode = mode;
      c.rounding = r;
      const UnitModel u(c);
      EXPECT_EQ(u.batch_uses_avx2(), cpu_avx2());
      const std::string label = std::string("per-pixel ") + (mode == AngleMode::chord ? "chord" : "dot") +
                                 (r == fx::Rounding::half_up ? " half_up" : " truncate");
      expect_batch_equals_scalar(u, blinn_inputs(u, 4000, 9), label);
    }
}

// Narrow units: the scenes' smallest output width as a Blinn plan, and hand
// narrowed widths (small tables, few fraction bits, no normalise stage).
TEST(BlinnBatch, EqualsScalarForNarrowWidths) {
  Scene s = scene_file("blinn.toml");
  s.output_bits = SceneLimits::kOutputBitsMin;
  const UnitModel planned(derive_plan(s).cfg);
  EXPECT_EQ(planned.batch_uses_avx2(), cpu_avx2());
  expect_batch_equals_scalar(planned, blinn_inputs(planned, 3000, 10), "blinn.toml at 8 output bits");

  UnitConfig c = blinn_config();
  c.input_bits = 12;
  c.q_frac = 16;
  c.r_addr_bits = 4;
  c.r_frac = 12;
  c.theta2_frac = 14;
  c.s2_frac = 8;
  c.w_frac = 12;
  c.c_addr_bits = 3;
  c.c_frac = 11;
  c.y_frac = 8;
  c.coef_frac = 8;
  c.out_frac = 8;
  c.materials = {{2, 1}, {50, 1}, {3000, 1, false}};
  for (bool normalise : {true, false}) {
    c.normalise = normalise;
    std::optional<UnitModel> u;
    try {
      u.emplace(c);
    } catch (const DomainError& e) {
      FAIL() << "narrow Blinn unit refused: " << e.what();
    }
    expect_batch_equals_scalar(*u, blinn_inputs(*u, 3000, 11), std::string("narrow") + (normalise ? "" : " unnormalised"));
  }
}

// Random Blinn configurations around the planner's widths: the batch against
// eval, bit for bit.
TEST(BlinnBatch, EqualsScalarForRandomConfigurations) {
  std::mt19937_64 g(77);
  auto ri = [&](int lo, int hi) { return lo + static_cast<int>(g() % static_cast<unsigned>(hi - lo + 1)); };
  int built = 0, avx2 = 0;
  for (int r = 0; r < 60; ++r) {
    UnitConfig c = blinn_config();
    c.input_bits = ri(10, 28);
    c.mode = g() % 3 ? AngleMode::chord : AngleMode::dot;
    const int f = ri(10, 28);
    c.s2_int = ri(5, 15);
    c.n_max = std::min(std::ldexp(1.0, c.s2_int) - 1, 1e4);
    c.y_frac = ri(6, 20);
    c.c_frac = std::min(30, c.y_frac + ri(2, 10));
    c.w_frac = f + ri(-3, 3);
    c.theta2_frac = f + c.s2_int + ri(-4, 4);
    c.q_frac = std::clamp(c.theta2_frac + ri(-3, 3), 8, 58);
    c.r_frac = std::min(58, f + ri(0, 4));
    c.s2_frac = f + ri(0, 6);
    c.r_addr_bits = ri(3, 10);
    c.r_range_bits = g() % 2 ? std::min(ri(0, 6), c.q_frac - c.r_addr_bits) : 0;
    c.c_addr_bits = ri(3, std::min(12, c.w_frac));
    c.normalise = g() % 4 != 0;
    c.out_frac = std::max(1, c.y_frac - ri(0, 4));
    c.rounding = g() % 3 ? fx::Rounding::half_up : fx::Rounding::truncate;
    c.per_pixel_n = g() % 2;
    c.n_int_bits = ri(std::max(3, static_cast<int>(std::ceil(std::log2(c.n_max + 1)))), 16);
    c.materials.clear();
    for (int i = 0; i < 5; ++i) {
      MaterialSpec s{2 + (c.n_max - 2) * std::pow(static_cast<double>(g() >> 11) * 0x1p-53, 2), 1, g() % 4 != 0};
      if (c.per_pixel_n && g() % 2) {
        s.per_pixel = true;
        s.n_lo = 2 + (s.n - 2) * 0.2;
        if (!(s.n_lo < s.n)) continue;
      }
      c.materials.push_back(s);
    }
    std::optional<UnitModel> u;
    try {
      u.emplace(c);
    } catch (const DomainError&) {  // widths that do not make a unit
      continue;
    }
    ++built;
    avx2 += u->batch_uses_avx2();
    const std::string label = "random Blinn configuration " + std::to_string(r) + "\n" + c.describe();
    testing_batch::expect_whole_batch_equal(*u, blinn_inputs(*u, 700, 200 + static_cast<std::uint64_t>(r)), true, label);
  }
  EXPECT_GE(built, 30);
  if (cpu_avx2()) {  // both kernels over whole blocks
    EXPECT_GE(avx2, 10);
    EXPECT_GE(built - avx2, 5);
  }
  RecordProperty("built", built);
  RecordProperty("avx2", avx2);
}

// A bad code, material or per-pixel n code anywhere in a 300-sample batch,
// from odd offsets: the batch throws the DomainError eval throws for that
// sample (same field, same message); a good batch never throws, and a fixed
// material's n code is ignored, as eval ignores it.
TEST(BlinnBatch, RejectsABadInputAsEvalNamesIt) {
  for (const UnitConfig& cfg : {blinn_config(), per_pixel_config()}) {
    const UnitModel m(cfg);
    const std::string label = cfg.per_pixel_n ? "per-pixel Blinn" : "Blinn";
    const auto n_max = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
    constexpr std::size_t kN = 300;
    std::vector<std::int32_t> a[6];
    std::vector<std::uint16_t> mats(kN);
    std::vector<std::uint32_t> n(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      for (int j = 0; j < 6; ++j) a[j].push_back(static_cast<std::int32_t>((i * 7919 + j * 104729) % (1 << 22)) - (1 << 21));
      mats[i] = static_cast<std::uint16_t>(i % 4);
      n[i] = static_cast<std::uint32_t>(i * 7919) % (n_max + 1);
    }
    std::vector<std::int64_t> y(kN), out(kN);
    auto codes = [&](std::size_t i) { return InputCodes{a[0][i], a[1][i], a[2][i], a[3][i], a[4][i], a[5][i]}; };
    auto eval_error = [&](std::size_t i) -> std::string {
      try {
        m.eval(codes(i), mats[i], n[i]);
        return "";
      } catch (const DomainError& e) {
        return e.field() + ": " + e.what();
      }
    };
    auto batch_error = [&](std::size_t at) -> std::string {
      try {
        m.eval_batch(InputBatch{a[0].data() + at, a[1].data() + at, a[2].data() + at, a[3].data() + at,
                                a[4].data() + at, a[5].data() + at, mats.data() + at, kN - at, n.data() + at},
                     y.data(), out.data());
        return "";
      } catch (const DomainError& e) {
        return e.field() + ": " + e.what();
      }
    };
    for (std::size_t at : {0u, 1u, 3u}) EXPECT_EQ(batch_error(at), "") << label;
    const std::int32_t bad[] = {1 << 23, -(1 << 23) - 1, INT32_MAX, INT32_MIN};
    const std::uint32_t bad_n[] = {n_max + 1, std::uint32_t{1} << 24, std::numeric_limits<std::uint32_t>::max()};
    for (std::size_t at : {0u, 3u})
      for (std::size_t pos = at; pos < kN; pos += (pos < 140 ? 1 : 7)) {
        for (std::int32_t v : bad) {
          const int comp = static_cast<int>((pos + static_cast<std::size_t>(v & 7)) % 6);
          const std::int32_t keep = a[comp][pos];
          a[comp][pos] = v;
          const std::string want = eval_error(pos);
          ASSERT_NE(want, "") << label << " " << pos << " " << v;
          ASSERT_EQ(batch_error(at), want) << label << " at " << at << " position " << pos;
          a[comp][pos] = keep;
        }
        const std::uint16_t keep = mats[pos];
        mats[pos] = 4;  // four materials
        ASSERT_EQ(batch_error(at), eval_error(pos)) << label << " at " << at << " position " << pos;
        ASSERT_EQ(batch_error(at).rfind("material: ", 0), 0u) << label << " at " << at << " position " << pos;
        mats[pos] = keep;
        if (!m.config().per_pixel_n) continue;
        const std::uint32_t keep_n = n[pos];
        n[pos] = bad_n[pos % 3];
        const bool per_pixel = m.materials()[mats[pos]].per_pixel;
        ASSERT_EQ(eval_error(pos).rfind("n code: ", 0) == 0, per_pixel) << label << " " << pos;
        ASSERT_EQ(batch_error(at), eval_error(pos)) << label << " at " << at << " position " << pos;
        n[pos] = keep_n;
      }
  }
}

}  // namespace
}  // namespace lobefx
