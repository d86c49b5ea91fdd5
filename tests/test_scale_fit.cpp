// Fitting the angle scale a per material (core/reference/scale_fit.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "domain.hpp"
#include "models.hpp"
#include "scale_fit.hpp"

namespace lobefx {
namespace {

TEST(ScaleFit, MaxBlinnErrorIsTheLargestOnADenseGrid) {
  for (auto [n, k, a] : {std::tuple{40.0, 2, 0.95}, {300.0, 3, 0.8}, {8.0, 1, 0.62}, {1e4, 5, 1.2}}) {
    const LobeError e = max_blinn_error(n, k, a);
    double grid = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double x = 1.5707963267948966 * i / 20000;
      grid = std::max(grid, std::abs(angle_based(x, n, k, a) - blinn(x, n)));
    }
    EXPECT_GE(e.err, grid * (1 - 1e-9)) << n << " " << k << " " << a;
    EXPECT_NEAR(std::abs(angle_based(e.x, n, k, a) - blinn(e.x, n)), e.err, 1e-15);
  }
}

TEST(ScaleFit, MinimaxBeatsThePapersScaleAndIsALocalMinimum) {
  for (auto [n, k] : {std::pair{40.0, 2}, {300.0, 3}, {2000.0, 2}, {20.0, 1}, {1e4, 5}, {8.0, 1}, {6.0, 5}}) {
    const ScaleChoice m = minimax_scale(n, k);
    const double paper = max_blinn_error(n, k, kModA).err;
    EXPECT_LT(m.objective, paper) << n << " " << k;
    EXPECT_DOUBLE_EQ(m.objective, max_blinn_error(n, k, m.a).err);
    for (double d : {-0.01, 0.01}) EXPECT_GE(max_blinn_error(n, k, m.a + d).err, m.objective) << n << " " << k << " " << d;
  }
  // n = 40, k = 2: the paper's a misses Blinn by 0.094, the minimax one by about half.
  EXPECT_NEAR(max_blinn_error(40, 2, kModA).err, 0.094, 0.001);
  EXPECT_LT(minimax_scale(40, 2).objective, 0.055);
}

TEST(ScaleFit, EpicenterScaleBeatsThePapersDelta) {
  for (auto [n, k] : {std::pair{40.0, 2}, {300.0, 3}, {20.0, 1}, {1e4, 5}}) {
    const ScaleChoice e = epicenter_scale(n, k);
    EXPECT_LE(e.objective, max_epicenter_delta(n, k, kModA).delta) << n << " " << k;
    EXPECT_DOUBLE_EQ(e.objective, max_epicenter_delta(n, k, e.a).delta);
    for (double d : {-0.01, 0.01}) EXPECT_GE(max_epicenter_delta(n, k, e.a + d).delta, e.objective);
  }
}

TEST(ScaleFit, OneScaleForAnNRange) {
  const ScaleChoice p = minimax_scale_over_n(8, 512, 2);
  double paper = 0;
  for (double n : {8.0, 20.0, 64.0, 200.0, 512.0}) paper = std::max(paper, max_blinn_error(n, 2, kModA).err);
  EXPECT_LT(p.objective, paper);
  // Its worst over the range is no better than any single n's own minimax.
  EXPECT_GE(p.objective, minimax_scale(512, 2).objective * (1 - 1e-9));
  EXPECT_THROW(minimax_scale_over_n(512, 8, 2), DomainError);
  EXPECT_THROW(minimax_scale_over_n(8, 512, 2, 1), DomainError);
}

TEST(ScaleFit, BadArgumentsAreDomainErrors) {
  EXPECT_THROW(max_blinn_error(0.5, 1, 0.95), DomainError);
  EXPECT_THROW(max_blinn_error(10, 10, 0.95), DomainError);
  EXPECT_THROW(max_blinn_error(10, 2, -1), DomainError);
  EXPECT_THROW(max_blinn_error(std::nan(""), 2, 0.95), DomainError);
  EXPECT_THROW(minimax_scale(std::numeric_limits<double>::infinity(), 2), DomainError);
}

}  // namespace
}  // namespace lobefx
