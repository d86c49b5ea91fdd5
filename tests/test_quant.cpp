// Error analysis (core/fixed/quant_error.hpp) and the goals it asserts for the
// default configuration: arithmetic error <= 1 ulp in chord mode over the
// whole (n, k) grid; chord beats dot on stiff cases; e2e error falls with the
// input width and grows with n. Tests named *Slow* run only in the `slow`
// CTest registration (bigger samples).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

namespace {

using namespace lobefx;

// n log-spaced over [2, 1e4] (27 values), k = 1..5 with k < n, 0.95 n >= k.
std::vector<MaterialSpec> dense_grid() {
  std::vector<MaterialSpec> g;
  for (int i = 0; i <= 26; ++i) {
    const double n = std::round(2 * std::pow(5000.0, i / 26.0) * 100) / 100;
    for (int k = 1; k <= 5; ++k)
      if (k < n && kModA * n >= k) g.push_back({n, k});
  }
  return g;
}

TEST(Quant, GoalArithmeticErrorAtMostOneUlpChordDefault) {
  const UnitModel model(default_config());
  double worst = 0, worst_dp = 0;
  for (const auto& p : dense_grid()) {
    const QuantStats s = analyse(model, p.n, p.k, 3000, 42);
    EXPECT_LE(s.arith_max_ulp, 1.0) << "n " << p.n << " k " << p.k;
    EXPECT_LE(s.datapath_max_ulp, 1.0) << "n " << p.n << " k " << p.k;
    EXPECT_LE(s.arith_rms_ulp, 0.35) << "n " << p.n << " k " << p.k;
    worst = std::max(worst, s.arith_max_ulp);
    worst_dp = std::max(worst_dp, s.datapath_max_ulp);
  }
  RecordProperty("arith_max_ulp", std::to_string(worst));
  RecordProperty("datapath_max_ulp", std::to_string(worst_dp));
}

TEST(Quant, EndToEndDefaultWithinTwoUlps) {
  const UnitModel model(default_config());
  for (const auto& p : quant_grid()) {
    const QuantStats s = analyse(model, p.n, p.k, 3000, 5);
    EXPECT_LE(s.e2e_max_ulp, 2.0) << "n " << p.n << " k " << p.k;
  }
}

TEST(Quant, DatapathAloneWithinOneUlpInDotModeToo) {
  UnitConfig cfg = default_config();
  cfg.mode = AngleMode::dot;
  const UnitModel model(cfg);
  for (const auto& p : quant_grid()) {
    const QuantStats s = analyse(model, p.n, p.k, 2000, 9);
    EXPECT_LE(s.datapath_max_ulp, 1.0) << "n " << p.n << " k " << p.k;
  }
}

// The stiff case of DESIGN.md section 2: in dot mode the input length error
// lands on q additively, so narrow lobes lose most of their bits.
TEST(Quant, ChordBeatsDotOnStiffCases) {
  UnitConfig chord = default_config(), dot = default_config();
  dot.mode = AngleMode::dot;
  for (int bits : {16, 20, 24})
    for (auto [n, k] : std::vector<std::pair<double, int>>{{1000, 1}, {10000, 1}, {10000, 5}}) {
      chord.input_bits = dot.input_bits = bits;
      const QuantStats c = analyse(chord, n, k, 4000, 3), d = analyse(dot, n, k, 4000, 3);
      EXPECT_GT(d.e2e_max_ulp, 3 * c.e2e_max_ulp) << "B " << bits << " n " << n << " k " << k;
      EXPECT_GT(d.arith_max_ulp, 3 * c.arith_max_ulp) << "B " << bits << " n " << n << " k " << k;
    }
  chord.input_bits = dot.input_bits = 24;
  const QuantStats c = analyse(chord, 10000, 1, 4000, 3), d = analyse(dot, 10000, 1, 4000, 3);
  EXPECT_LE(c.e2e_max_ulp, 2.0);
  EXPECT_GE(d.e2e_max_ulp, 20.0);  // measured ~147 ulp
}

TEST(Quant, EndToEndFallsWithInputWidthAndGrowsWithN) {
  UnitConfig cfg = default_config();
  double prev = 1e300;
  for (int bits : {12, 16, 20, 24}) {
    cfg.input_bits = bits;
    const QuantStats s = analyse(cfg, 1000, 1, 4000, 1);
    EXPECT_LT(s.e2e_max_ulp, prev) << bits;
    prev = s.e2e_max_ulp;
  }
  cfg.input_bits = 16;
  const QuantStats lo = analyse(cfg, 10, 1, 4000, 1), hi = analyse(cfg, 10000, 1, 4000, 1);
  // The scale s = sqrt(0.95 n/k) magnifies input error: ~sqrt(1000) = 32x here.
  EXPECT_GT(hi.e2e_max_ulp, 10 * lo.e2e_max_ulp);
}

TEST(Quant, SamplesAreReproducibleAndCoverTheCorners) {
  const auto a = lobe_samples(1000, 2, 1600, 7), b = lobe_samples(1000, 2, 1600, 7),
             c = lobe_samples(1000, 2, 1600, 8);
  ASSERT_EQ(a.size(), 1600u);
  int zero = 0, behind = 0, near_cut = 0, axis = 0;
  const double g = gran(1000, 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].N.x, b[i].N.x);
    EXPECT_EQ(a[i].H.z, b[i].H.z);
    EXPECT_NEAR(norm(a[i].N), 1, 1e-15);
    EXPECT_NEAR(norm(a[i].H), 1, 1e-15);
    const double x = angle_between(a[i].N, a[i].H);
    zero += x == 0;
    behind += dot(a[i].N, a[i].H) <= 0;
    near_cut += std::fabs(x / g - 1) < 2e-3;
    axis += std::fabs(a[i].N.x) == 1 || std::fabs(a[i].N.y) == 1 || std::fabs(a[i].N.z) == 1;
  }
  EXPECT_EQ(zero, 100);
  EXPECT_GE(behind, 100);
  EXPECT_GE(near_cut, 200);
  EXPECT_GE(axis, 100);
  EXPECT_NE(a[5].N.x, c[5].N.x);
}

TEST(Quant, WorstInputReplays) {
  const UnitConfig cfg = default_config();
  const QuantStats s = analyse(cfg, 5000, 1, 5000, 1);
  UnitConfig c2 = cfg;
  c2.materials = {{5000, 1}};
  const UnitModel m(c2);
  const auto& w = s.worst_e2e;
  const UnitOutput o = m.eval(m.quantize(w.v.N, w.v.H), 0);
  const double err = std::fabs(m.y_value(o.y) - f_mod(angle_between(w.v.N, w.v.H), 5000, 1)) /
                     std::ldexp(1.0, -cfg.y_frac);
  EXPECT_DOUBLE_EQ(err, s.e2e_max_ulp);
  EXPECT_DOUBLE_EQ(s.worst_arith.ulp, s.arith_max_ulp);
}

TEST(Quant, ModelAndNormaliseErrorsReported) {
  const QuantStats s = analyse(default_config(), 100, 2, 2000, 1);
  EXPECT_NEAR(s.model_max_rel, max_epicenter_delta(100, 2, kModA).delta, 1e-15);
  EXPECT_GT(s.norm_max_rel, 0);
  EXPECT_LT(s.norm_max_rel, 1e-6);    // out u28.16 over coef ~ 10
  EXPECT_LT(s.norm_max_rel_y, 1e-3);  // relative to coef * y for y >= 2^-8
}

// The double reference itself is not stiff for k <= 5: against MPFR-free
// long double it agrees to ~1e-15 where the lobe is above 2^-20.
TEST(Quant, DoubleReferenceIsAccurateEnough) {
  for (auto [n, k] : std::vector<std::pair<double, int>>{{2, 1}, {1000, 3}, {10000, 1}, {10000, 5}}) {
    const double g = gran(n, k);
    for (int i = 0; i < 1000; ++i) {
      const double x = g * i / 1000.0;
      const long double u = std::sqrt(0.95L * n / k) * x;
      const long double want = std::pow(std::cos(u), static_cast<long double>(k));
      if (want < 1e-6L) continue;
      EXPECT_NEAR(f_mod(x, n, k), static_cast<double>(want), 4e-16 * k + 1e-16) << n << " " << k << " " << x;
    }
  }
}

TEST(QuantSlow, FullGridLargeSamples) {
  const UnitModel model(default_config());
  for (const auto& p : quant_grid()) {
    const QuantStats s = analyse(model, p.n, p.k, 100000, 1);
    EXPECT_LE(s.arith_max_ulp, 1.0) << "n " << p.n << " k " << p.k;
    EXPECT_LE(s.e2e_max_ulp, 2.0) << "n " << p.n << " k " << p.k;
  }
}

}  // namespace
