// The normalisation of F_mod: the paper's Fig. 6, its fitted forms, and peers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "domain.hpp"
#include "normalisation.hpp"
#include "paper.hpp"

namespace lobefx {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Coef, ReproducesEveryFig6ValueToThreeDecimals) {
  ASSERT_EQ(paper::fig6().size(), 11u);
  for (const auto& p : paper::fig6()) {
    const double c = coef(p.n, p.k);
    EXPECT_EQ(std::round(c * 1000) / 1000, p.coef) << "n=" << p.n << " k=" << p.k << " c=" << c;
  }
}

TEST(Coef, NormalisesTheLobe) {
  for (auto [n, k] : {std::pair{2.0, 1}, {300.0, 3}, {1e6, 5}, {1000.0, 999}})
    EXPECT_NEAR(coef(n, k) * 2 * kPi * lobe_integral(n, k), 1.0, 1e-14);
}

TEST(Coef, GrowsLikeNOverLargeN) {
  // For large n/k the lobe is narrow: Int ~ (k/(0.95 n)) * integral_0^{pi/2} u cos^k u du,
  // so coef / n tends to a constant per k; check it settles.
  for (int k = 1; k <= 5; ++k) {
    const double a = coef(1e5, k) / 1e5, b = coef(1e6, k) / 1e6;
    EXPECT_NEAR(a, b, 1e-4 * b) << k;
  }
}

TEST(Fits, FormsAsPrinted) {
  EXPECT_DOUBLE_EQ(coef_fit(CoefFit::published, 100, 2), (0.11 / 1.93 + 0.15) * 99.52 + 0.28);
  EXPECT_DOUBLE_EQ(coef_fit(CoefFit::unrounded, 100, 2),
                   (0.105868 / (2 - 0.0702525) + 0.151038) * (100 - 0.48627) + 0.276514);
  EXPECT_NEAR(fit_delta(CoefFit::published, 100, 2),
              std::abs(coef_fit(CoefFit::published, 100, 2) / coef(100, 2) - 1), 1e-14);
}

// The paper claims Delta <= 2e-2 for k in [1, 999], n in [k+1, 1000]. Measured:
// the published (rounded) form holds it, max 0.01924 at (n=2, k=1); the
// unrounded form does not, max 0.03389 at the same point.
TEST(Fits, PaperClaimHoldsForPublishedFormOnlyOverWholeRange) {
  constexpr CoefFit both[] = {CoefFit::published, CoefFit::unrounded};
  const auto m = max_fit_delta(both, 1, 999, 1000);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].fit, CoefFit::published);
  EXPECT_LE(m[0].delta, 2e-2);
  EXPECT_NEAR(m[0].delta, 0.01924, 5e-5);
  EXPECT_EQ(m[0].n, 2);
  EXPECT_EQ(m[0].k, 1);
  EXPECT_GT(m[1].delta, 2e-2);
  EXPECT_NEAR(m[1].delta, 0.03389, 5e-5);
  EXPECT_EQ(m[1].n, 2);
  EXPECT_EQ(m[1].k, 1);
  // The maximum is really the maximum: no sampled point beats it.
  for (int k : {1, 2, 7, 100, 998})
    for (int n : {k + 1, k + 2, 500, 1000}) {
      if (n > k && n <= 1000) {
        EXPECT_LE(fit_delta(CoefFit::published, n, k), m[0].delta);
      }
    }
}

// The minimax line a per-pixel unit computes: its error equioscillates
// (reached with both signs), holds on a finer grid, and beats the paper's
// one-formula fit over the same range.
TEST(Fits, LinearMinimaxOverARange) {
  for (int k : {1, 2, 5}) {
    const LinearCoefFit f = fit_coef_linear(k, 8, 512);
    EXPECT_GT(f.max_rel, 0);
    double lo = 0, hi = 0, paper = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double n = 8 * std::pow(64.0, i / 2000.0);
      const double c = coef(n, k), e = (f.slope * n + f.offset) / c - 1;
      lo = std::min(lo, e), hi = std::max(hi, e);
      paper = std::max(paper, std::abs(coef_fit(CoefFit::unrounded, n, k) / c - 1));
    }
    EXPECT_LE(std::max(-lo, hi), f.max_rel * 1.01) << k;  // the grid's maximum holds between its points
    EXPECT_GT(-lo, 0.9 * f.max_rel) << k;                // both signs reach it
    EXPECT_GT(hi, 0.9 * f.max_rel) << k;
    EXPECT_LT(f.max_rel, paper) << k;
  }
  EXPECT_THROW(fit_coef_linear(2, 512, 8), DomainError);
  EXPECT_THROW(fit_coef_linear(2, std::nan(""), 8), DomainError);
}

TEST(Fits, BadRangesAreErrors) {
  constexpr CoefFit one[] = {CoefFit::published};
  EXPECT_THROW(max_fit_delta(one, 0, 5, 1000), DomainError);
  EXPECT_THROW(max_fit_delta(one, 5, 4, 1000), DomainError);
  EXPECT_THROW(max_fit_delta(one, 1, 5, 5), DomainError);
}

TEST(Peers, KnownValues) {
  EXPECT_DOUBLE_EQ(coef_phong(0 + 1), 3 / (2 * kPi));
  EXPECT_DOUBLE_EQ(coef_blinn_phong_approx(8), 16 / (8 * kPi));
  EXPECT_DOUBLE_EQ(coef_blinn_phong_exact(2), 4 * 6 / (8 * kPi * (0.5 + 2)));
  // The exact Blinn-Phong factor tends to (n+8)/(8 pi) from below for large n.
  EXPECT_NEAR(coef_blinn_phong_exact(1e4) / coef_blinn_phong_approx(1e4), 1, 1e-3);
}

// No overflow anywhere for any finite n: (n+2)(n+4) overflowed above 1.3e154
// (inf at n = 1e300, inf/inf = nan at 1e308), 2 pi coef_fit near the top.
TEST(Peers, FiniteForEveryFiniteN) {
  constexpr double kTop = std::numeric_limits<double>::max();
  for (double n : {1e154, 2e154, 1e300, 1e308, kTop}) {
    EXPECT_TRUE(std::isfinite(coef_phong(n))) << n;
    const double exact = coef_blinn_phong_exact(n);
    ASSERT_TRUE(std::isfinite(exact)) << n;
    EXPECT_NEAR(exact / coef_blinn_phong_approx(n), 1, 1e-12) << n;
    for (int k : {1, 3, 1000000}) {
      EXPECT_TRUE(std::isfinite(lobe_integral(n, k))) << n << " " << k;
      EXPECT_TRUE(std::isfinite(coef(n, k))) << n << " " << k;
      for (CoefFit f : {CoefFit::published, CoefFit::unrounded}) {
        const double d = fit_delta(f, n, k);
        EXPECT_TRUE(std::isfinite(d)) << n << " " << k;
        EXPECT_LT(d, 0.05) << n << " " << k;
      }
    }
  }
  // The rearranged form is the same number where the plain one did not overflow.
  for (double n : {1.0, 2.0, 7.5, 300.0, 1e4, 1e100})
    EXPECT_NEAR(coef_blinn_phong_exact(n) / ((n + 2) * (n + 4) / (8 * kPi * (std::exp2(-n / 2) + n))), 1,
                4e-16)
        << n;
}

TEST(Domain, IntegralRejectsBadParameters) {
  EXPECT_THROW(lobe_integral(5, 5), DomainError);
  EXPECT_THROW(lobe_integral(NAN, 1), DomainError);
  EXPECT_THROW(coef(10, 0), DomainError);
  EXPECT_THROW(coef_fit(CoefFit::published, 3, 4), DomainError);
}

}  // namespace
}  // namespace lobefx
