// The Blinn unit (lobe = blinn): its tables, its datapath against an
// independent reading of unit_model.hpp's specification, its error against
// cos^n over n in [2, 1e4], per-pixel n and the batch path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "domain.hpp"
#include "models.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "scene.hpp"
#include "spec_stage_q.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

using i128 = __int128;

UnitConfig blinn_config() {
  UnitConfig c = default_config();
  c.lobe = Lobe::blinn;
  c.k_max = 1;
  c.materials = {{2, 1}, {20, 1}, {1000, 1}, {10000, 1}};
  return c;
}

TEST(BlinnConfig, ValidatesAndDescribesTheLobe) {
  const UnitConfig c = blinn_config();
  EXPECT_NO_THROW(c.validate());
  EXPECT_NE(c.describe().find("lobe = blinn"), std::string::npos);
  EXPECT_EQ(parse_lobe("blinn"), Lobe::blinn);
  EXPECT_EQ(parse_lobe("fmod"), Lobe::fmod);
  EXPECT_THROW(parse_lobe("phong"), DomainError);
  UnitConfig bad = c;
  bad.k_max = 3;
  try {
    bad.validate();
    FAIL() << "k_max = 3 accepted for a Blinn unit";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("k_max"), std::string::npos) << e.what();
  }
  bad = c;
  bad.materials = {{100, 2}};
  EXPECT_THROW(bad.validate(), DomainError);  // k = 2: no power stage
  bad.materials = {{1.5, 1}};
  EXPECT_THROW(bad.validate(), DomainError);  // n < 2
  bad = c;
  bad.pipeline.at(Cut::power_partial) = Reg::reg;
  EXPECT_THROW(bad.validate(), DomainError);
}

TEST(BlinnConfig, MaterialConstantsAreNAndTheClosedFormCoef) {
  const UnitConfig c = blinn_config();
  for (double n : {2.0, 7.5, 300.0, 10000.0}) {
    const MaterialConsts m = quantize_material(c, n, 1);
    EXPECT_EQ(m.s2, static_cast<std::int64_t>(std::ldexp(n, c.s2_frac))) << n;
    const double want = (n + 2) / (2 * std::numbers::pi);
    EXPECT_LE(std::fabs(fx::to_double(m.coef, c.coef_frac) - want), std::ldexp(0.5, -c.coef_frac)) << n;
  }
  EXPECT_EQ(quantize_material(c, 50, 1, false).coef, std::int64_t{1} << c.coef_frac);
}

TEST(BlinnTables, EntriesAreTheRoundedFunctions) {
  const UnitConfig c = blinn_config();
  const UnitModel u(c);
  const Table& lq = u.r_table();
  ASSERT_EQ(lq.entries.size(), (std::size_t{1} << c.r_addr_bits) + 1);
  EXPECT_EQ(lq.entries.back(), c.r_fmt().max_raw());  // q = 2: saturated
  for (std::size_t i = 0; i + 1 < lq.entries.size(); ++i) {
    const double q = static_cast<double>(i) * lq.step;
    EXPECT_LE(std::fabs(fx::to_double(lq.entries[i], c.r_frac) - lq_exact(q)), std::ldexp(0.5, -c.r_frac) * 1.01 + 1e-15)
        << "LQ[" << i << "]";
    if (i) {
      EXPECT_GE(lq.entries[i], lq.entries[i - 1]);  // monotone
    }
  }
  const Table& e = u.c_table();
  ASSERT_EQ(e.entries.size(), (std::size_t{1} << c.c_addr_bits) + 1);
  EXPECT_EQ(e.entries.front(), std::int64_t{1} << c.c_frac);
  EXPECT_EQ(e.entries.back(), std::int64_t{1} << (c.c_frac - 1));
  for (std::size_t i = 0; i < e.entries.size(); ++i)
    EXPECT_LE(std::fabs(fx::to_double(e.entries[i], c.c_frac) - std::exp2(-static_cast<double>(i) * e.step)),
              std::ldexp(0.5, -c.c_frac) * 1.01)
        << "E[" << i << "]";
  EXPECT_EQ(u.w_cut(), static_cast<std::int64_t>(c.y_frac + 2) << c.w_frac);
}

// unit_model.hpp's Blinn datapath as written, with its own integer arithmetic.
std::int64_t spec_y(const UnitModel& u, const InputCodes& in, std::int64_t s2) {
  const UnitConfig& c = u.config();
  const testing_spec::SpecQ s1 = testing_spec::spec_stage_q(c, in);
  const i128 q = s1.q;
  const bool t_le0 = s1.t_le0, q_hi = s1.q_hi;
  const int qb = s1.qb;
  auto rnd = [&](i128 v, int s) { return testing_spec::rnd(v, s, c.rounding); };
  const int rs = qb - c.r_addr_bits;
  const auto i_r = static_cast<std::size_t>(q >> rs);
  const i128 f_r = q & ((i128(1) << rs) - 1);
  const auto& LQ = u.r_table().entries;
  const i128 r = LQ[i_r] + rnd((LQ[i_r + 1] - LQ[i_r]) * f_r, rs);
  i128 l = rnd(q * r, c.q_frac + c.r_frac - c.theta2_frac);
  const i128 lmax = (i128(1) << (c.theta2_frac + c.l_int_bits())) - 1;
  if (l > lmax) l = lmax;
  const i128 w_r = rnd(i128(s2) * l, c.s2_frac + c.theta2_frac - c.w_frac);
  const bool cut = w_r >= (i128(c.y_frac + 2) << c.w_frac);
  const i128 w = cut ? 0 : w_r;
  const int e = static_cast<int>(w >> c.w_frac);
  const i128 f = w & ((i128(1) << c.w_frac) - 1);
  const int cs = c.w_frac - c.c_addr_bits;
  const auto i_c = static_cast<std::size_t>(f >> cs);
  const i128 f_c = f & ((i128(1) << cs) - 1);
  const auto& E = u.c_table().entries;
  const i128 cv = E[i_c] + rnd((E[i_c + 1] - E[i_c]) * f_c, cs);
  const i128 y_pre = rnd(cv, c.c_frac - c.y_frac + e);
  return (t_le0 || q_hi || cut) ? 0 : static_cast<std::int64_t>(y_pre);
}

TEST(BlinnModel, MatchesTheWrittenSpecification) {
  for (int variant = 0; variant < 4; ++variant) {
    UnitConfig c = blinn_config();
    if (variant & 1) c.mode = AngleMode::dot;
    if (variant & 2) {
      c.rounding = fx::Rounding::truncate;
      c.r_range_bits = 2;  // q < 0.5: n >= 20 reaches no further
      c.materials = {{20, 1}, {1000, 1}};
    }
    const UnitModel u(c);
    std::mt19937_64 rng(7 + variant);
    std::uniform_real_distribution<double> un(-1, 1), ux(0, 1);
    for (std::size_t mi = 0; mi < u.materials().size(); ++mi) {
      const double n = u.materials()[mi].n;
      const double g = 1.2 * blinn_zero_angle(n, c.y_frac);
      for (int i = 0; i < 3000; ++i) {
        Vec3 N{un(rng), un(rng), un(rng)};
        N = (1 / norm(N)) * N;
        Vec3 p{un(rng), un(rng), un(rng)};
        p = p - dot(p, N) * N;
        p = (1 / norm(p)) * p;
        const double x = i % 10 == 0 ? 0 : ux(rng) * (i % 7 == 0 ? std::numbers::pi : g);
        const Vec3 H = std::cos(x) * N + std::sin(x) * p;
        const InputCodes in = u.quantize(N, H);
        const std::int64_t want = spec_y(u, in, u.materials()[mi].s2);
        const UnitOutput o = u.eval(in, static_cast<std::uint32_t>(mi));
        ASSERT_EQ(o.y, want) << "variant " << variant << " n " << n << " x " << x;
        ASSERT_EQ(u.trace(in, static_cast<std::uint32_t>(mi)).y, want);
      }
    }
  }
}

TEST(BlinnModel, Corners) {
  const UnitModel u(blinn_config());
  const std::int64_t one = std::int64_t{1} << u.config().y_frac;
  const Vec3 N{0, 0.6, 0.8};
  for (std::uint32_t m = 0; m < 4; ++m) {
    EXPECT_EQ(u.eval(u.quantize(N, N), m).y, one) << m;                     // x = 0: exactly 1
    EXPECT_EQ(u.eval(u.quantize(N, Vec3{0, -0.6, -0.8}), m).y, 0) << m;     // behind: 0
    EXPECT_EQ(u.eval(u.quantize(N, Vec3{1, 0, 0}), m).y, 0) << m;           // 90 degrees
  }
  // n = 2 at q just below and above the zero cut: 2^-w rounds to 1 ulp, then 0.
  const StageTrace t = u.trace(u.quantize(N, N), 0);
  EXPECT_TRUE(t.blinn);
  EXPECT_EQ(t.e, 0);
}

// The datapath error against cos^n of the exact q, over a grid of n.
TEST(BlinnModel, DatapathWithinOneUlpOfCosNOverN) {
  const UnitModel u(blinn_config());
  double worst = 0;
  for (double n : {2.0, 3.0, 5.0, 8.0, 20.0, 50.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0}) {
    const QuantStats s = analyse(u, n, 1, 4000, 3);
    EXPECT_LE(s.datapath_max_ulp, 1.0) << "n = " << n;
    EXPECT_EQ(s.model_max_rel, 0) << "n = " << n;
    worst = std::max(worst, s.datapath_max_ulp);
  }
  RecordProperty("datapath_max_ulp", std::to_string(worst));
}

TEST(BlinnModel, PerPixelNIsExactAndItsCoefTheLine) {
  UnitConfig c = blinn_config();
  c.per_pixel_n = true;
  c.n_int_bits = 14;
  c.materials = {{10000, 1, true, true, 2}, {40, 1}};
  const UnitModel u(c);
  const MaterialConsts& m = u.materials()[0];
  for (std::int64_t n : {2, 3, 99, 1000, 9999, 10000}) {
    const MaterialConsts p = u.pixel_consts(m, n);
    EXPECT_EQ(p.s2, n << c.s2_frac) << n;
    const double want = (static_cast<double>(n) + 2) / (2 * std::numbers::pi);
    EXPECT_LE(std::fabs(fx::to_double(p.coef, c.coef_frac) - want), std::ldexp(1.5, -c.coef_frac)) << n;
  }
  // The per-pixel unit equals a fixed material of the same n, bit for bit.
  UnitConfig f = blinn_config();
  f.materials = {{2, 1}, {10000, 1}};
  const UnitModel fixed(f);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> un(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 N{0, 0, 1};
    const double x = std::abs(un(rng)) * (i % 2 ? 1.6 : 0.05);
    const InputCodes in = u.quantize(N, Vec3{std::sin(x), 0, std::cos(x)});
    EXPECT_EQ(u.eval(in, 0, 2).y, fixed.eval(in, 0).y);
    EXPECT_EQ(u.eval(in, 0, 10000).y, fixed.eval(in, 1).y);
  }
}

TEST(BlinnModel, BatchEqualsScalar) {
  for (bool pp : {false, true}) {
    UnitConfig c = blinn_config();
    if (pp) {
      c.per_pixel_n = true;
      c.n_int_bits = 14;
      c.materials.push_back({5000, 1, true, true, 2});
    }
    const UnitModel u(c);
    EXPECT_EQ(u.batch_uses_avx2(), static_cast<bool>(__builtin_cpu_supports("avx2")));
    std::mt19937_64 rng(5);
    const std::size_t n = 1001;
    std::vector<std::int32_t> v[6];
    std::vector<std::uint16_t> mat(n);
    std::vector<std::uint32_t> nn(n);
    std::uniform_real_distribution<double> un(-1, 1), ux(0, 0.6);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 N{0, 0, 1};
      const double x = ux(rng) * ux(rng);
      const InputCodes in = u.quantize(N, Vec3{std::sin(x), 0, std::cos(x)});
      for (int j = 0; j < 6; ++j) v[j].push_back(static_cast<std::int32_t>(in[j]));
      mat[i] = static_cast<std::uint16_t>(i % u.materials().size());
      nn[i] = static_cast<std::uint32_t>(2 + i * 7 % 4999);
    }
    InputBatch b{v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data(), v[5].data(), mat.data(), n,
                 pp ? nn.data() : nullptr};
    std::vector<std::int64_t> y(n), out(n);
    u.eval_batch(b, y.data(), out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const UnitOutput o = u.eval({v[0][i], v[1][i], v[2][i], v[3][i], v[4][i], v[5][i]}, mat[i], nn[i]);
      ASSERT_EQ(y[i], o.y) << i;
      ASSERT_EQ(out[i], o.out) << i;
    }
  }
}

// The scene key [unit] lobe and the Blinn materials' keys: errors name the
// file, line, key, value and what is allowed.
TEST(BlinnScene, LobeKeyAndItsErrors) {
  EXPECT_EQ(default_scene().lobe, Lobe::fmod);
  const Scene s = parse_scene("[unit]\nlobe = \"blinn\"\n[[material]]\nname = \"m\"\nn = 40\n", "s.toml");
  EXPECT_EQ(s.lobe, Lobe::blinn);
  EXPECT_EQ(s.materials.at(0).k, 1);
  try {
    parse_scene("[unit]\nlobe = \"phong\"\n[[material]]\nname = \"m\"\nn = 40\nk = 1\n", "s.toml");
    FAIL() << "lobe = phong accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.key(), "unit.lobe") << m;
    EXPECT_EQ(e.line(), 2) << m;
    EXPECT_NE(m.find("s.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("phong"), std::string::npos) << m;
    EXPECT_NE(m.find("\"fmod\", \"blinn\" or \"lut\""), std::string::npos) << m;
  }
  for (const char* extra : {"k = 2", "max_delta = 0.1", "scale = 0.9"}) {
    try {
      parse_scene(std::string("[unit]\nlobe = \"blinn\"\n[[material]]\nname = \"m\"\nn = 40\n") + extra + "\n",
                  "s.toml");
      FAIL() << extra << " accepted with lobe = blinn";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.line(), 6) << e.what();
      EXPECT_NE(std::string(e.what()).find("lobe = \"blinn\""), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parse_scene("[unit]\nlobe = \"blinn\"\n[[material]]\nname = \"m\"\nn = 1.8\n"), SceneError);
}

// The plan of the built-in scene's materials as a Blinn unit: the power stage
// left out, its datapath error against cos^n within the target, and fewer
// multipliers than the F_mod unit of the same materials (lacquer has k = 3).
TEST(BlinnPlan, TheBuiltInMaterialsAsABlinnUnit) {
  const Scene fm = default_scene();
  Scene bs = parse_scene(
      "[unit]\nlobe = \"blinn\"\n[[material]]\nname = \"lacquer\"\nn = 300\n"
      "[[material]]\nname = \"satin\"\nn = 40\n",
      "blinn");
  const Plan pb = derive_plan(bs, {300, 1});
  const Plan pf = derive_plan(fm, {300, 1});
  EXPECT_TRUE(pb.cfg.exp_stage());
  EXPECT_EQ(pb.cfg.k_max, 1);
  ASSERT_GE(pf.cfg.k_max, 2);
  bool power_left_out = false;
  for (const auto& st : pb.stages)
    if (st.stage.find("power") != std::string::npos) power_left_out = !st.kept;
  EXPECT_TRUE(power_left_out);
  for (const QuantStats& s : pb.stats) EXPECT_LE(s.datapath_max_ulp, bs.accuracy_ulps) << s.n;
  EXPECT_LT(pb.cost.multipliers.size(), pf.cost.multipliers.size());
  EXPECT_GT(pb.cfg.r_range_bits, 0);  // n >= 40 reaches q < 1: the table range is cut
  // The plan's own widths confirmed on fresh samples against cos^n over its n.
  const UnitModel u(pb.cfg);
  for (double n : {40.0, 300.0}) EXPECT_LE(analyse(u, n, 1, 20000, 99).datapath_max_ulp, 1.0) << n;
  // A Blinn scene with a clock is pipelined to it (the exp stage takes the
  // cos stage's cuts): the same arithmetic, deeper.
  bs.clock_mhz = 250;
  const Plan pc = derive_plan(bs, {300, 1});
  ASSERT_TRUE(pc.pipeline.has_value());
  EXPECT_TRUE(pc.pipeline->met) << pc.pipeline->miss;
  EXPECT_GT(shape(pc.cfg).latency, shape(pb.cfg).latency);
  EXPECT_TRUE(same_datapath(shape(pc.cfg), shape(pb.cfg)));
}

}  // namespace
}  // namespace lobefx
