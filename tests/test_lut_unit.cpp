// The lut unit (lobe = lut, the table peer): its per-material cos^n tables,
// its datapath against an independent reading of unit_model.hpp's
// specification, its error against cos^n over a grid of n, the batch path,
// and the refusals of configurations it cannot serve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>

#include "domain.hpp"
#include "models.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "scene.hpp"
#include "spec_stage_q.hpp"
#include "tables.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

using i128 = __int128;

UnitConfig lut_config() {
  UnitConfig c = default_config();
  c.lobe = Lobe::lut;
  c.k_max = 1;
  c.r_addr_bits = 10;
  c.r_frac = 24;
  c.materials = {{2, 1}, {20, 1}, {100, 1}, {1000, 1}};
  return c;
}

std::string what_of(const UnitConfig& c) {
  try {
    c.validate();
  } catch (const DomainError& e) {
    return e.what();
  }
  return "";
}

TEST(LutConfig, ValidatesAndDescribesTheLobe) {
  const UnitConfig c = lut_config();
  EXPECT_NO_THROW(c.validate());
  EXPECT_NE(c.describe().find("lobe = lut"), std::string::npos);
  EXPECT_EQ(parse_lobe("lut"), Lobe::lut);
  EXPECT_STREQ(name(Lobe::lut), "lut");
  try {
    parse_lobe("table");
    FAIL() << "lobe = table accepted";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("lut"), std::string::npos) << e.what();
  }
}

TEST(LutConfig, RefusalsNameFieldValueAndRange) {
  UnitConfig bad = lut_config();
  bad.k_max = 2;
  std::string w = what_of(bad);
  EXPECT_NE(w.find("k_max"), std::string::npos) << w;
  EXPECT_NE(w.find("lobe = lut"), std::string::npos) << w;
  bad = lut_config();
  bad.r_frac = 12;  // below y_frac = 16
  w = what_of(bad);
  EXPECT_NE(w.find("r_frac"), std::string::npos) << w;
  EXPECT_NE(w.find("12"), std::string::npos) << w;
  EXPECT_NE(w.find("y_frac..40"), std::string::npos) << w;
  bad = lut_config();
  bad.per_pixel_n = true;
  w = what_of(bad);
  EXPECT_NE(w.find("per_pixel_n"), std::string::npos) << w;
  EXPECT_NE(w.find("one table per fixed n"), std::string::npos) << w;
  bad = lut_config();
  bad.materials = {{100, 1, true, true, 20}};
  w = what_of(bad);
  EXPECT_NE(w.find("per_pixel"), std::string::npos) << w;
  EXPECT_NE(w.find("one table per fixed n"), std::string::npos) << w;
  bad = lut_config();
  bad.materials = {{100, 2}};
  w = what_of(bad);
  EXPECT_NE(w.find("k"), std::string::npos) << w;
  EXPECT_NE(w.find("1 for lobe = lut"), std::string::npos) << w;
  bad.materials = {{1.5, 1}};
  w = what_of(bad);
  EXPECT_NE(w.find("n >= 2"), std::string::npos) << w;
  bad = lut_config();
  bad.pipeline.at(Cut::angle_product) = Reg::reg;
  w = what_of(bad);
  EXPECT_NE(w.find("pipeline.cut.angle.product"), std::string::npos) << w;
  bad = lut_config();
  bad.pipeline.at(Cut::cos_tables) = Reg::reg;
  EXPECT_NE(what_of(bad).find("pipeline.cut.cos.tables"), std::string::npos);
  bad = lut_config();
  bad.pipeline.at(PipeStage::scale) = Reg::skid;
  EXPECT_NE(what_of(bad).find("pipeline.out.scale"), std::string::npos);
  bad = lut_config();
  bad.pipeline.at(Mul::angle_product) = 2;
  EXPECT_NE(what_of(bad).find("pipeline.slices.angle.product"), std::string::npos);
  // The cuts the lut stage has: the angle stage's table read to r.
  UnitConfig ok = lut_config();
  for (Cut cut : {Cut::angle_tables, Cut::angle_diff, Cut::angle_ipartial, Cut::angle_isum, Cut::angle_r})
    ok.pipeline.at(cut) = Reg::reg;
  ok.pipeline.at(Mul::angle_interp) = 3;
  EXPECT_NO_THROW(ok.validate());
  EXPECT_EQ(shape(ok).latency, 3 + 5);
  EXPECT_EQ(shape(lut_config()).latency, 3);  // q, lut, normalise
  EXPECT_EQ(shape(lut_config()).power_stages, 0);
}

TEST(LutTables, EntriesAreCosPowerRoundedOnce) {
  const UnitConfig c = lut_config();
  const UnitModel u(c);
  const Table& t = u.r_table();
  const std::size_t tn = (std::size_t{1} << c.r_addr_bits) + 1;
  ASSERT_EQ(t.entries.size(), tn * c.materials.size());
  EXPECT_STREQ(t.name, "LUT");
  EXPECT_EQ(t.fmt.width, c.r_frac + 1);
  const std::int64_t one = std::int64_t{1} << c.r_frac;
  for (std::size_t m = 0; m < c.materials.size(); ++m) {
    EXPECT_EQ(u.materials()[m].s2, static_cast<std::int64_t>(m * tn)) << "the table base in s2";
    const double n = c.materials[m].n;
    EXPECT_EQ(t.entries[m * tn], one) << "1.0 at q = 0 is representable, n = " << n;
    EXPECT_EQ(t.entries[m * tn + tn - 1], 0) << "q = 2: cos = 0";
    int exact = 0;
    for (std::size_t i = 0; i < tn; ++i) {
      // long double: q_i = i 2^(rs - QF - 1) in value, 1 - q_i/2 exact.
      const long double b = 1.0L - std::ldexp(static_cast<long double>(i), -(c.r_addr_bits + c.r_range_bits));
      const long double v = std::pow(b, static_cast<long double>(n)) * std::ldexp(1.0L, c.r_frac);
      const auto want = static_cast<std::int64_t>(std::floor(v + 0.5L));
      const std::int64_t got = t.entries[m * tn + i];
      ASSERT_LE(std::llabs(got - want), 1) << "n " << n << " i " << i;
      exact += got == want;
      if (i) {
        ASSERT_LE(got, t.entries[m * tn + i - 1]) << "monotone, n " << n << " i " << i;
      }
      // The MPFR value itself, to the double nearest it.
      ASSERT_LE(std::fabs(fx::to_double(got, c.r_frac) -
                          lut_exact(std::ldexp(static_cast<double>(i), 1 - c.r_addr_bits), n)),
                std::ldexp(0.5, -c.r_frac) * 1.000001);
    }
    EXPECT_GE(exact, static_cast<int>(tn) - 2) << "long double and MPFR disagree only on near-ties, n " << n;
  }
  EXPECT_EQ(u.c_table().entries.size(), 2u);
  // A material added later appends its table and gets its base.
  UnitModel v(c);
  const std::uint32_t mi = v.add_material(500, 1);
  EXPECT_EQ(v.materials()[mi].s2, static_cast<std::int64_t>(4 * tn));
  EXPECT_EQ(v.r_table().entries.size(), 5 * tn);
  const std::vector<std::int64_t> e = make_lut_entries(c, 500);
  EXPECT_TRUE(std::equal(e.begin(), e.end(), v.r_table().entries.begin() + static_cast<std::ptrdiff_t>(4 * tn)));
}

// unit_model.hpp's lut datapath as written, with its own integer arithmetic
// (the table is the one thing taken from the model, checked above).
std::int64_t spec_y(const UnitModel& u, const InputCodes& in, std::uint32_t m) {
  const UnitConfig& c = u.config();
  const testing_spec::SpecQ s1 = testing_spec::spec_stage_q(c, in);
  const i128 q = s1.q;
  const bool t_le0 = s1.t_le0, q_hi = s1.q_hi;
  const int qb = s1.qb;
  auto rnd = [&](i128 v, int s) { return testing_spec::rnd(v, s, c.rounding); };
  const int rs = qb - c.r_addr_bits;
  const std::size_t tn = (std::size_t{1} << c.r_addr_bits) + 1;
  const std::size_t a = m * tn + static_cast<std::size_t>(q >> rs);
  const i128 f = q & ((i128(1) << rs) - 1);
  const auto& T = u.r_table().entries;
  const i128 y_full = T[a] + rnd((T[a + 1] - T[a]) * f, rs);
  const i128 y_pre = rnd(y_full, c.r_frac - c.y_frac);
  return (t_le0 || q_hi) ? 0 : static_cast<std::int64_t>(y_pre);
}

std::int64_t spec_out(const UnitModel& u, std::int64_t y, std::int64_t coef) {
  const UnitConfig& c = u.config();
  const int s = c.coef_frac + c.y_frac - c.out_frac;
  const i128 half = c.rounding == fx::Rounding::half_up && s > 0 ? i128(1) << (s - 1) : 0;
  i128 o = (i128(coef) * y + half) >> s;
  const i128 omax = (i128(1) << (c.coef_int + c.out_frac)) - 1;
  return static_cast<std::int64_t>(o > omax ? omax : o);
}

TEST(LutModel, MatchesTheWrittenSpecification) {
  for (int variant = 0; variant < 4; ++variant) {
    UnitConfig c = lut_config();
    if (variant & 1) c.mode = AngleMode::dot;
    if (variant & 2) {
      c.rounding = fx::Rounding::truncate;
      c.r_range_bits = 2;  // q < 0.5: n >= 50 reaches no further
      c.r_frac = c.y_frac;  // entries already at y's precision: no second rounding
      c.materials = {{50, 1}, {1000, 1}};
    }
    const UnitModel u(c);
    std::mt19937_64 rng(11 + variant);
    std::uniform_real_distribution<double> un(-1, 1), ux(0, 1);
    std::vector<InputCodes> ins;
    std::vector<std::uint16_t> mis;
    for (std::size_t mi = 0; mi < u.materials().size(); ++mi) {
      const double n = u.materials()[mi].n;
      const double g = 1.3 * blinn_zero_angle(n, c.y_frac);
      for (int i = 0; i < 3000; ++i) {
        Vec3 N{un(rng), un(rng), un(rng)};
        N = (1 / norm(N)) * N;
        Vec3 p{un(rng), un(rng), un(rng)};
        p = p - dot(p, N) * N;
        p = (1 / norm(p)) * p;
        const double x = i % 10 == 0 ? 0 : ux(rng) * (i % 7 == 0 ? std::numbers::pi : g);
        const Vec3 H = std::cos(x) * N + std::sin(x) * p;
        const InputCodes in = u.quantize(N, H);
        const auto m = static_cast<std::uint32_t>(mi);
        const std::int64_t want = spec_y(u, in, m);
        const UnitOutput o = u.eval(in, m);
        ASSERT_EQ(o.y, want) << "variant " << variant << " n " << n << " x " << x;
        ASSERT_EQ(o.out, spec_out(u, want, u.materials()[mi].coef));
        const StageTrace t = u.trace(in, m);
        ASSERT_EQ(t.y, want);
        ASSERT_TRUE(t.lut);
        ins.push_back(in);
        mis.push_back(static_cast<std::uint16_t>(mi));
      }
    }
    // The batch path: the same integers.
    std::vector<std::int32_t> col[6];
    for (const InputCodes& in : ins)
      for (int j = 0; j < 6; ++j) col[j].push_back(static_cast<std::int32_t>(in[j]));
    InputBatch b{col[0].data(), col[1].data(), col[2].data(), col[3].data(), col[4].data(), col[5].data(),
                 mis.data(), ins.size(), nullptr};
    std::vector<std::int64_t> y(ins.size()), out(ins.size());
    u.eval_batch(b, y.data(), out.data());
    for (std::size_t i = 0; i < ins.size(); ++i) {
      ASSERT_EQ(y[i], u.eval(ins[i], mis[i]).y) << i;
      ASSERT_EQ(out[i], u.eval(ins[i], mis[i]).out) << i;
    }
  }
}

TEST(LutModel, CornersAndCoef) {
  const UnitModel u(lut_config());
  const UnitConfig& c = u.config();
  const std::int64_t one = std::int64_t{1} << c.y_frac;
  const Vec3 N{0, 0.6, 0.8};
  for (std::uint32_t m = 0; m < 4; ++m) {
    EXPECT_EQ(u.eval(u.quantize(N, N), m).y, one) << m;                  // x = 0: exactly 1
    EXPECT_EQ(u.eval(u.quantize(N, Vec3{0, -0.6, -0.8}), m).y, 0) << m;  // behind: t_le0
    EXPECT_EQ(u.eval(u.quantize(N, Vec3{1, 0, 0}), m).y, 0) << m;        // 90 degrees: cos = 0
    const double n = u.materials()[m].n;
    EXPECT_LE(std::fabs(fx::to_double(u.materials()[m].coef, c.coef_frac) - (n + 2) / (2 * std::numbers::pi)),
              std::ldexp(0.5, -c.coef_frac));
  }
  // Past the range cut: q_hi, output 0.
  UnitConfig cut = lut_config();
  cut.r_range_bits = 3;  // q < 0.25
  cut.materials = {{1000, 1}};
  const UnitModel v(cut);
  const double x = 0.6;  // q = 2 - 2 cos(0.6) = 0.35
  const StageTrace t = v.trace(v.quantize(N, std::cos(x) * N + std::sin(x) * Vec3{1, 0, 0}), 0);
  EXPECT_TRUE(t.q_hi);
  EXPECT_EQ(t.y, 0);
  EXPECT_THROW((void)v.c_interp(0), DomainError);
}

// The datapath error against cos^n of the exact q over a grid of n, each n
// with the range cut where its cos^n has reached 0 (lut_range_bits) and a
// table of 2^12 intervals: within the 1 ulp a scene asks by default.
TEST(LutModel, DatapathWithinOneUlpOfCosNOverN) {
  double worst = 0;
  for (double n : {2.0, 3.0, 5.0, 8.0, 20.0, 50.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0}) {
    UnitConfig c = lut_config();
    c.materials.clear();
    c.r_addr_bits = 12;
    c.r_range_bits = lut_range_bits(n, c.y_frac);
    const UnitModel u(c);
    const QuantStats s = analyse(u, n, 1, 4000, 3);
    EXPECT_LE(s.datapath_max_ulp, 1.0) << "n = " << n << " RE = " << c.r_range_bits;
    EXPECT_EQ(s.model_max_rel, 0) << "n = " << n;
    worst = std::max(worst, s.datapath_max_ulp);
  }
  RecordProperty("datapath_max_ulp", std::to_string(worst));
  // Too few entries for a narrow lobe is an error the analysis shows.
  UnitConfig c = lut_config();
  c.materials.clear();
  c.r_addr_bits = 4;
  const QuantStats s = analyse(UnitModel(c), 1000, 1, 2000, 3);
  EXPECT_GT(s.datapath_max_ulp, 100);
}

TEST(LutModel, RangeBitsHoldTheLobe) {
  for (double n : {2.0, 20.0, 1000.0, 10000.0}) {
    const int re = lut_range_bits(n, 16);
    const double top = std::ldexp(1.0, 1 - re);
    EXPECT_LT(lut_exact(std::min(top, 2.0), n), std::ldexp(1.0, -17)) << n;      // 0 past the range
    EXPECT_GE(lut_exact(std::ldexp(1.0, -re), n), std::ldexp(1.0, -17)) << n;     // one bit more would cut it
  }
  EXPECT_EQ(lut_range_bits(2, 16), 0);
  EXPECT_EQ(lut_range_bits(10000, 16), 9);
}

SceneError scene_error(const std::string& text) {
  try {
    parse_scene(text, "lut.toml");
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return SceneError("", 0, "", "", "");
}

TEST(LutScene, KeyAndRefusalsNameFileLineKeyValueAndAllowed) {
  const Scene s = parse_scene("[unit]\nlobe = \"lut\"\n[[material]]\nname = \"a\"\nn = 40\n");
  EXPECT_EQ(s.lobe, Lobe::lut);
  EXPECT_EQ(s.materials.at(0).k, 1);
  SceneError e = scene_error("[unit]\nlobe = \"table\"\n[[material]]\nname = \"a\"\nn = 40\n");
  EXPECT_EQ(e.key(), "unit.lobe");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("\"lut\""), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("table"), std::string::npos) << e.what();
  e = scene_error("[unit]\nlobe = \"lut\"\n[[material]]\nname = \"a\"\nn = { per_pixel = [10, 100] }\n");
  EXPECT_EQ(e.key(), "material[1].n");
  EXPECT_NE(std::string(e.what()).find("one table per fixed n"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("lut.toml:5"), std::string::npos) << e.what();
  e = scene_error("[unit]\nlobe = \"lut\"\n[[material]]\nname = \"a\"\nn = 40\nk = 2\n");
  EXPECT_EQ(e.key(), "material[1].k");
  EXPECT_NE(std::string(e.what()).find("lobe = \"lut\""), std::string::npos) << e.what();
  e = scene_error("[unit]\nlobe = \"lut\"\n[[material]]\nname = \"a\"\nn = 1.5\n");
  EXPECT_EQ(e.key(), "material[1].n");
  EXPECT_NE(std::string(e.what()).find("n >= 2"), std::string::npos) << e.what();
}

// The plan of a lut scene: the table's address and entry bits chosen against
// the accuracy (datapath error against cos^n), the range cut where every
// material's cos^n has reached 0, k = 1, the Blinn coef, no stages 3 to 5.
TEST(LutScene, PlanMeetsTheAccuracyAgainstCosN) {
  const Scene s = parse_scene(
      "[unit]\noutput_bits = 8\naccuracy_ulps = 1\nlobe = \"lut\"\n"
      "[[material]]\nname = \"a\"\nn = 300\n[[material]]\nname = \"b\"\nn = 40\nnormalise = false\n");
  const Plan p = derive_plan(s, {300, 1});
  ASSERT_TRUE(p.cfg.table_lobe());
  EXPECT_EQ(p.cfg.k_max, 1);
  EXPECT_GE(p.cfg.r_frac, p.cfg.y_frac);
  EXPECT_EQ(p.cfg.r_range_bits, 2);  // n = 40 reaches 0 (2^-10) at q = 0.32 < 0.5
  for (const QuantStats& st : p.stats) EXPECT_LE(st.datapath_max_ulp, 1.0) << st.n;
  // One address bit less misses the target (the search stopped at the smallest).
  UnitConfig smaller = p.cfg;
  --smaller.r_addr_bits;
  smaller.materials.clear();
  EXPECT_GT(analyse(UnitModel(smaller), 300, 1, 300, 1).datapath_max_ulp, 1.0);
  const UnitModel u(p.cfg);
  EXPECT_EQ(u.shape().latency, 3);
  for (const auto& st : p.stages)
    if (st.stage.find("power") != std::string::npos || st.stage.find("scale") != std::string::npos) {
      EXPECT_FALSE(st.kept) << st.stage;
    }
}

}  // namespace
}  // namespace lobefx
