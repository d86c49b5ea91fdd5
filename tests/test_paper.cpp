// The paper's search for a and its epicenter figures.
#include <gtest/gtest.h>

#include "domain.hpp"
#include "paper.hpp"

namespace lobefx::paper {
namespace {

TEST(ASearch, BestIsPointNineFiveForBothNRanges) {
  for (int n_lo : {6, 2}) {
    const ASearch s = search_a(n_lo, 1000);
    ASSERT_EQ(s.points.size(), 40u);
    EXPECT_EQ(s.points.front().a, 0.05);
    EXPECT_EQ(s.points.back().a, 2.0);
    EXPECT_EQ(s.best_a, 0.95) << n_lo;
    // A real minimum: both neighbours are worse.
    EXPECT_GT(s.points[17].sum, s.best_sum);
    EXPECT_GT(s.points[19].sum, s.best_sum);
  }
}

TEST(ASearch, SumIsPositiveAndRisesAwayFromTheMinimum) {
  const ASearch s = search_a(6, 60);
  for (std::size_t i = 1; i + 1 < s.points.size(); ++i) EXPECT_GT(s.points[i].sum, 0);
  EXPECT_GT(s.points.front().sum, s.best_sum * 5);
  EXPECT_GT(s.points.back().sum, s.best_sum * 5);
}

// The paper: F_ar is best at k = 5, with a maximum epicenter delta of 1.7 %
// over n in [6, 1000]. Measured: 1.7389 % at n = 1000, and k = 5 is the best k.
TEST(Epicenter, FarBestAtK5WithPaperFigure) {
  double best = 1;
  int best_k = 0;
  for (int k = 1; k <= 5; ++k) {
    const auto m = max_epicenter_delta_over_n(kArA, k);
    if (m.delta < best) best = m.delta, best_k = k;
  }
  EXPECT_EQ(best_k, 5);
  EXPECT_NEAR(100 * best, 1.7, 0.05);
  const auto m5 = max_epicenter_delta_over_n(kArA, 5);
  EXPECT_EQ(m5.n, 1000);
}

TEST(Epicenter, FmodBeatsFarAtSmallK) {
  for (int k = 1; k <= 2; ++k)
    EXPECT_LT(max_epicenter_delta_over_n(kModA, k).delta,
              max_epicenter_delta_over_n(kArA, k).delta)
        << k;
}

TEST(Domain, BadNRangesAreErrors) {
  EXPECT_THROW(error_with_blinn(0.95, 1, 100), DomainError);
  EXPECT_THROW(error_with_blinn(0.95, 50, 10), DomainError);
  EXPECT_THROW(max_epicenter_delta_over_n(0.95, 3, 10, 5), DomainError);
}

TEST(BestA, KThreeReachesTheUnnamedVariantsEightTenthsOfAPercent) {
  // The paper reports a variant with a max epicenter delta of 0.8 % at k = 3
  // over n in [6, 1000] without naming its a; the best a reaches it.
  const BestA b = best_a_for_k(3);
  EXPECT_EQ(b.k, 3);
  EXPECT_LT(b.at.delta, 0.0085);
  EXPECT_LT(b.at.delta, max_epicenter_delta_over_n(kModA, 3).delta);
  // A minimum: a little either side is worse.
  for (double d : {-0.005, 0.005}) EXPECT_GT(max_epicenter_delta_over_n(b.a + d, 3).delta, b.at.delta);
  EXPECT_THROW(best_a_for_k(0), DomainError);
}

}  // namespace
}  // namespace lobefx::paper
