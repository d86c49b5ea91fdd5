// The bit-accurate unit model (core/fixed/unit_model.hpp): its configuration and
// material constants, the datapath re-derived independently from the header's
// description with the fx primitives, trace/scalar/batch agreement, the
// corners (x = 0, t <= 0, the cutoff) and the argument checks.
#include <gtest/gtest.h>

#include <cstdint>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include "batch_check.hpp"
#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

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
  wide_coef.coef_frac = 24;  // coef u36.24: the AVX2 path multiplies y by its two halves
  cfgs.push_back(wide_coef);
  UnitConfig wide_r = config_with_materials(AngleMode::chord);
  wide_r.r_frac = 34;  // R entries u35.34: too wide for the AVX2 lanes
  cfgs.push_back(wide_r);
  for (const UnitConfig& c : cfgs) {
    const UnitModel m(c);
    if (__builtin_cpu_supports("avx2")) {
      EXPECT_EQ(m.batch_uses_avx2(), c.r_frac != 34) << name(c.mode) << " r_frac " << c.r_frac;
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

using testing_batch::BatchInputs;

// Random and corner codes (random_codes, then extreme, zero and unit codes in
// every component; with few_corners the extreme and zero codes only) over
// every material; per-pixel n codes random in the n
// input's range with its ends and their neighbours; a fixed material's n (which
// the unit ignores) anything, out of range too.
BatchInputs batch_inputs(const UnitModel& m, std::size_t count, std::uint64_t seed, bool few_corners = false) {
  std::vector<InputCodes> codes = random_codes(m, count, seed);
  const fx::Format f = m.config().input_fmt();
  const std::vector<std::int64_t> v = few_corners ? std::vector<std::int64_t>{f.min_raw(), 0, f.max_raw()}
                                                  : std::vector<std::int64_t>{f.min_raw(), -1, 0, 1, f.max_raw()};
  const int nv = static_cast<int>(v.size());
  for (int i = 0; i < nv * nv * nv * nv * nv * nv; ++i) {
    InputCodes c;
    for (int j = 0, r = i; j < 6; ++j, r /= nv) c[j] = v[static_cast<std::size_t>(r % nv)];
    codes.push_back(c);
  }
  const auto n_max = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
  const std::uint32_t n_corner[] = {0, 1, 2, n_max / 2, n_max - 1, n_max};
  std::mt19937_64 g(seed + 1);
  BatchInputs in;
  const std::size_t nm = m.materials().size();
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const auto mat = static_cast<std::uint16_t>((i * 5 + i / 3 + g() % 2) % nm);
    std::uint32_t nc;
    if (m.materials()[mat].per_pixel)
      nc = i % 5 == 0 ? n_corner[g() % 6] : static_cast<std::uint32_t>(g() % (std::uint64_t{n_max} + 1));
    else
      nc = i % 3 == 0 ? std::numeric_limits<std::uint32_t>::max() - static_cast<std::uint32_t>(g() % 7)
                      : static_cast<std::uint32_t>(g());
    in.push(codes[i], mat, nc);
  }
  return in;
}

// eval_batch against eval, bit for bit, for batch lengths that leave every
// tail size of the AVX2 path and cross its blocks, from odd starts (no
// alignment assumed); y alone and with out; nothing written past the end; a
// batch without n codes as n = 0 everywhere.
void expect_batch_equals_scalar(const UnitModel& m, const BatchInputs& in, const std::string& label) {
  const std::size_t total = in.codes.size();
  std::vector<UnitOutput> want(total);
  for (std::size_t i = 0; i < total; ++i) want[i] = m.eval(in.codes[i], in.mats[i], in.n[i]);
  testing_batch::expect_batch_slices_equal(
      m, in, want, testing_batch::batch_lengths(40, {63, 64, 65, 127, 128, 129, 135, 255, 256, 257, 1001}, total),
      true, label);
  testing_batch::expect_batch_without_n_equals(m, in, label);
}

// Every example scene's plan and the built-in scene's: each has the R table's
// range cut, the gloss maps per-pixel n as well; the batch serves them all on
// its AVX2 path but the asset scene's (too wide for its lanes).
TEST(UnitModel, BatchEqualsScalarForTheScenePlans) {
  std::vector<std::filesystem::path> scenes;
  for (const auto& e : std::filesystem::directory_iterator(LOBEFX_SCENE_DIR))
    if (e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 4u);
  scenes.insert(scenes.begin(), "built-in");
  int cut = 0, per_pixel = 0;
  for (const auto& path : scenes) {
    const std::string name = path.stem().string();
    const Plan plan = derive_plan(name == "built-in" ? default_scene() : load_scene(path.string()));
    const UnitModel m(plan.cfg);
    cut += m.config().r_range_bits > 0;
    per_pixel += m.config().per_pixel_n;
    if (name == "mixed" || name == "extreme") {
      EXPECT_GT(m.config().r_range_bits, 0) << name;
    }
    if (name == "glossmap" || name == "glossmap-mixed") {
      EXPECT_TRUE(m.config().per_pixel_n) << name;
    }
    // Every planned unit on the AVX2 path, the lut one too, but the asset
    // scene's: its n up to 1e6 (the clear coat) widens the datapath (N, H
    // s27.26, s2 u41.21, theta2 u41.39) past what simd_fits admits for the
    // kernel's 64-bit lanes, so its batch is the scalar one, checked equal
    // below like the others'.
    if (__builtin_cpu_supports("avx2")) {
      EXPECT_EQ(m.batch_uses_avx2(), name != "asset-clearcoat") << name;
    }
    expect_batch_equals_scalar(m, batch_inputs(m, 6000, 41), name);
  }
  EXPECT_EQ(cut, static_cast<int>(scenes.size()));
  EXPECT_GE(per_pixel, 2);
}

// Edge configurations of the range cut and of per-pixel n: the widest cut (one
// q code per R interval), both modes and roundings, n with fraction bits, the
// slopes wider than 32 bits, w_r's shift past 32, coef wider than 32 bits
// (coef * y past 63 bits, its shift below and past 32); and ones whose
// operands do not fit the AVX2 lanes (the scalar block path).
TEST(UnitModel, BatchEqualsScalarForRangeCutAndPerPixelEdges) {
  struct Edge {
    std::string name;
    UnitConfig cfg;
    bool avx2;  // whether the AVX2 path serves it (on an AVX2 CPU)
  };
  std::vector<Edge> edges;
  auto with = [](AngleMode mode, fx::Rounding r, int range) {
    UnitConfig c = config_with_materials(mode, r);
    c.r_range_bits = range;
    return c;
  };
  edges.push_back({"cut 1", with(AngleMode::chord, fx::Rounding::half_up, 1), true});
  edges.push_back({"cut 3 dot truncate", with(AngleMode::dot, fx::Rounding::truncate, 3), true});
  UnitConfig widest = with(AngleMode::chord, fx::Rounding::half_up, 0);
  widest.r_range_bits = widest.q_frac - widest.r_addr_bits;  // rs = 0: no f_r bits
  edges.push_back({"widest cut", widest, true});
  UnitConfig narrow_cut = with(AngleMode::chord, fx::Rounding::half_up, 2);
  narrow_cut.input_bits = 16;  // q = q_full << 4: an exact left shift
  edges.push_back({"cut 2 B 16", narrow_cut, true});
  UnitConfig wide_coef = with(AngleMode::chord, fx::Rounding::half_up, 2);
  wide_coef.coef_frac = 24;  // coef u36.24
  edges.push_back({"cut 2 coef u36.24", wide_coef, true});
  UnitConfig wider_coef = with(AngleMode::chord, fx::Rounding::half_up, 2);
  wider_coef.coef_frac = 40;  // coef u52.40: coef * y past 63 bits, shifted by 40
  edges.push_back({"cut 2 coef u52.40", wider_coef, true});
  UnitConfig wide_out = with(AngleMode::dot, fx::Rounding::truncate, 0);
  wide_out.coef_frac = 40;
  wide_out.out_frac = 40;  // out u52.40: coef * y past 63 bits, shifted by 16
  edges.push_back({"coef u52.40 out u52.40 dot truncate", wide_out, true});
  UnitConfig wide_w = with(AngleMode::chord, fx::Rounding::half_up, 1);
  wide_w.s2_frac = 30;  // s2 u44.30: w_r = rnd(s2 theta2, 36), both high dwords non-zero
  wide_w.w_frac = 28;
  edges.push_back({"cut 1 w_r shift 36", wide_w, true});
  UnitConfig wide_r = with(AngleMode::chord, fx::Rounding::half_up, 2);
  wide_r.r_frac = 34;  // R entries past 32 bits
  edges.push_back({"cut 2 r u35.34", wide_r, false});

  auto per_pixel = [](AngleMode mode, fx::Rounding r, int range, int n_int, int n_frac) {
    UnitConfig c = default_config();
    c.mode = mode;
    c.rounding = r;
    c.r_range_bits = range;
    c.per_pixel_n = true;
    c.n_int_bits = n_int;
    c.n_frac_bits = n_frac;
    const double top = std::ldexp(1.0, n_int) - 1;
    c.materials = {{std::min(1e4, top), 5, true, true, 20},  {std::min(500.0, top), 2, true, true, 3},
                   {100, 2},                                  {std::min(300.0, top), 1, false, true, 10},
                   {20, 1, false},                            {std::min(9000.0, top), 3, true, true, std::min(4000.0, top / 2)}};
    return c;
  };
  edges.push_back({"per-pixel n u14.0", per_pixel(AngleMode::chord, fx::Rounding::half_up, 0, 14, 0), true});
  edges.push_back({"per-pixel n u10.0 cut 1", per_pixel(AngleMode::chord, fx::Rounding::half_up, 1, 10, 0), true});
  edges.push_back({"per-pixel n u24.10 dot truncate",
                   per_pixel(AngleMode::dot, fx::Rounding::truncate, 2, 14, 10), true});
  edges.push_back({"per-pixel n u24.16", per_pixel(AngleMode::chord, fx::Rounding::half_up, 0, 8, 16), true});
  UnitConfig pp_off = per_pixel(AngleMode::chord, fx::Rounding::half_up, 1, 14, 0);
  pp_off.normalise = false;
  edges.push_back({"per-pixel n, no normalise stage", pp_off, true});
  UnitConfig pp_wide = per_pixel(AngleMode::chord, fx::Rounding::half_up, 1, 14, 0);
  pp_wide.s2_frac = 40;  // s2 u54.40, s2_slope u54.54; w_r = rnd(s2 theta2, 34)
  pp_wide.w_frac = 40;
  edges.push_back({"per-pixel n, s2 u54.40", pp_wide, true});
  UnitConfig pp_wide_coef = per_pixel(AngleMode::chord, fx::Rounding::half_up, 1, 14, 0);
  pp_wide_coef.coef_frac = 40;  // coef u52.40, coef_slope u54.54
  edges.push_back({"per-pixel n, coef u52.40", pp_wide_coef, true});
  UnitConfig pp_wide_r = per_pixel(AngleMode::chord, fx::Rounding::half_up, 1, 14, 0);
  pp_wide_r.r_frac = 34;
  edges.push_back({"per-pixel n, r u35.34", pp_wide_r, false});

  for (const Edge& e : edges) {
    const UnitModel m(e.cfg);
    if (__builtin_cpu_supports("avx2")) {
      EXPECT_EQ(m.batch_uses_avx2(), e.avx2) << e.name;
    }
    expect_batch_equals_scalar(m, batch_inputs(m, 4000, 43), e.name);
  }
}

// Random valid configurations, widths drawn around those a plan picks (the
// range cut and per-pixel n in many of them): batch against eval bit for
// bit, wherever simd_fits() lets the AVX2 path serve the unit and wherever it
// does not.
TEST(UnitModel, BatchEqualsScalarForRandomConfigurations) {
  std::mt19937_64 g(2024);
  auto ri = [&](int lo, int hi) { return lo + static_cast<int>(g() % static_cast<unsigned>(hi - lo + 1)); };
  int built = 0, avx2 = 0, avx2_cut = 0, avx2_pp = 0;
  for (int r = 0; r < 150; ++r) {
    UnitConfig c;
    c.input_bits = ri(8, 30);
    c.mode = g() % 3 ? AngleMode::chord : AngleMode::dot;
    const int f = ri(8, 30);  // the precision carried, as sized_config() calls it
    c.s2_int = ri(4, 15);
    c.n_max = std::min(std::ldexp(1.0, c.s2_int) / 0.96, 1e5);
    c.w_frac = f + ri(-3, 3);
    c.theta2_frac = f + c.s2_int + ri(-4, 4);
    c.q_frac = std::clamp(c.theta2_frac + ri(-3, 3), 8, 58);
    c.r_frac = f + ri(0, 4);
    c.s2_frac = f + ri(0, 6);
    c.c_frac = std::min(30, f + ri(-2, 2));
    c.y_frac = std::max(1, c.c_frac - ri(0, 6));
    c.r_addr_bits = ri(2, 12);
    c.r_range_bits = g() % 3 ? std::min(ri(0, 14), c.q_frac - c.r_addr_bits) : 0;
    c.c_addr_bits = ri(4, 12);
    c.k_max = ri(1, 8);
    c.normalise = g() % 4 != 0;
    c.coef_int = ri(6, 18);
    c.coef_frac = ri(4, std::min(44, 62 - c.coef_int));
    c.out_frac = g() % 4 ? std::max(1, c.y_frac - ri(0, 4)) : std::min(c.y_frac + c.coef_frac, 62 - c.coef_int);
    c.rounding = g() % 3 ? fx::Rounding::half_up : fx::Rounding::truncate;
    c.per_pixel_n = g() % 2;
    c.n_int_bits = ri(5, 17);
    c.n_frac_bits = ri(0, 24 - c.n_int_bits);
    const double n_top = std::min(c.n_max, std::ldexp(1.0, c.n_int_bits) - 1);
    for (int i = 0; i < 6; ++i) {
      const int k = ri(1, c.k_max);
      const double lo = k / 0.95 + 1;
      if (lo >= n_top) continue;
      MaterialSpec s{lo + (n_top - lo) * std::ldexp(static_cast<double>(g() >> 11), -53), k, g() % 4 != 0};
      if (c.per_pixel_n && g() % 2) {
        s.per_pixel = true;
        s.n_lo = lo + (s.n - lo) * 0.3;
        if (!(s.n_lo < s.n)) continue;
      }
      c.materials.push_back(s);
    }
    if (c.materials.empty()) continue;
    std::optional<UnitModel> m;
    try {
      m.emplace(c);
    } catch (const DomainError&) {  // widths that do not make a unit
      continue;
    }
    ++built;
    avx2 += m->batch_uses_avx2();
    avx2_cut += m->batch_uses_avx2() && c.r_range_bits > 0;
    avx2_pp += m->batch_uses_avx2() && c.per_pixel_n;
    const std::string label = "random configuration " + std::to_string(r) + "\n" + c.describe();
    testing_batch::expect_whole_batch_equal(*m, batch_inputs(*m, 1000, 100 + static_cast<std::uint64_t>(r), true), true,
                                            label);
  }
  EXPECT_GE(built, 100);
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_GE(avx2, 50);
    EXPECT_GE(avx2_cut, 25);
    EXPECT_GE(avx2_pp, 25);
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

// The batch finds a bad code, material or per-pixel n code wherever it sits
// (the AVX2 path checks inside its passes, before writing): every position of a
// 300-sample batch, from odd offsets, every kind of out-of-range value, in a
// unit without and with the R range cut and with per-pixel n; the error names
// what eval names for that sample. A good batch never throws, and a fixed
// material's n code is ignored, as eval ignores it.
TEST(UnitModel, BatchRejectsABadCodeAtEveryPosition) {
  UnitConfig cut = default_config();
  cut.r_range_bits = 2;
  UnitConfig pp = default_config();
  pp.r_range_bits = 1;
  pp.per_pixel_n = true;
  pp.n_int_bits = 14;
  pp.materials = {{1e4, 5, true, true, 20}, {100, 2}, {500, 2, true, true, 3}, {20, 1}};
  for (const UnitConfig& cfg : {default_config(), cut, pp}) {
    const UnitModel m(cfg);
    const std::string label = cfg.per_pixel_n ? "per-pixel" : cfg.r_range_bits ? "range cut" : "default";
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
    auto batch = [&](std::size_t at) {
      return InputBatch{a[0].data() + at, a[1].data() + at, a[2].data() + at, a[3].data() + at,
                        a[4].data() + at, a[5].data() + at, mats.data() + at, kN - at, n.data() + at};
    };
    auto codes = [&](std::size_t i) {
      return InputCodes{a[0][i], a[1][i], a[2][i], a[3][i], a[4][i], a[5][i]};
    };
    // The field eval names for sample i ("" for none) and the batch's from at.
    auto eval_field = [&](std::size_t i) -> std::string {
      try {
        m.eval(codes(i), mats[i], n[i]);
        return "";
      } catch (const DomainError& e) {
        return e.field();
      }
    };
    auto batch_field = [&](std::size_t at) -> std::string {
      try {
        m.eval_batch(batch(at), y.data(), out.data());
        return "";
      } catch (const DomainError& e) {
        return e.field();
      }
    };
    for (std::size_t at : {0u, 1u, 3u}) EXPECT_EQ(batch_field(at), "") << label;
    const std::int32_t bad[] = {1 << 23, -(1 << 23) - 1, INT32_MAX, INT32_MIN, (1 << 24), -(1 << 30)};
    const std::uint32_t bad_n[] = {n_max + 1, std::uint32_t{1} << 24, std::uint32_t{1} << 31,
                                   std::numeric_limits<std::uint32_t>::max()};
    for (std::size_t at : {0u, 1u, 3u})
      for (std::size_t pos = at; pos < kN; ++pos) {
        for (std::int32_t v : bad) {
          const int comp = static_cast<int>((pos + static_cast<std::size_t>(v & 7)) % 6);
          const std::int32_t keep = a[comp][pos];
          a[comp][pos] = v;
          const std::string want = eval_field(pos);
          ASSERT_NE(want, "") << label << " " << pos << " " << v;
          ASSERT_EQ(batch_field(at), want) << label << " at " << at << " position " << pos << " code " << v;
          a[comp][pos] = keep;
        }
        const std::uint16_t keep = mats[pos];
        mats[pos] = 4;  // four materials
        ASSERT_EQ(batch_field(at), "material") << label << " at " << at << " position " << pos;
        mats[pos] = keep;
        if (!m.config().per_pixel_n) continue;
        const std::uint32_t keep_n = n[pos];
        n[pos] = bad_n[pos % 4];
        const bool per_pixel = m.materials()[mats[pos]].per_pixel;
        ASSERT_EQ(eval_field(pos), per_pixel ? "n code" : "") << label << " " << pos;
        ASSERT_EQ(batch_field(at), per_pixel ? "n code" : "") << label << " at " << at << " position " << pos;
        n[pos] = keep_n;
      }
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
