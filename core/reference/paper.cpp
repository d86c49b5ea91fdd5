#include "paper.hpp"

#include <boost/math/tools/minima.hpp>

#include <cmath>
#include <future>
#include <numbers>

#include "domain.hpp"

namespace lobefx::paper {

std::span<const PublishedCoef> fig6() {
  static constexpr PublishedCoef table[] = {
      {2, 1, 0.701}, {3, 1, 0.957}, {3, 2, 0.809}, {5, 1, 1.481},  {9, 2, 2.029}, {5, 3, 1.129},
      {5, 4, 1.092}, {20, 1, 5.447}, {25, 2, 5.321}, {29, 3, 5.605}, {21, 4, 3.921},
  };
  return table;
}

namespace {
void check_n_range(int n_lo, int n_hi) {
  if (n_lo < 2) throw DomainError("n_lo", n_lo, "n_lo >= 2");
  if (n_hi < n_lo) throw DomainError("n_hi", n_hi, "n_hi >= n_lo");
}
}  // namespace

double error_with_blinn(double a, int n_lo, int n_hi) {
  check_n_range(n_lo, n_hi);
  constexpr double kDeg = std::numbers::pi / 180;
  double sum = 0;
  for (int n = n_lo; n <= n_hi; ++n) {
    const int d_max = static_cast<int>(std::floor(epicenter_bound(n) / kDeg));
    for (int k = 1; k <= 5 && k < n; ++k) {
      double acc = 0;
      for (int d = 0; d <= d_max; ++d) {
        const double x = d * kDeg;
        const double fb = blinn(x, n);
        acc += 100 * std::abs(fb - angle_based(x, n, k, a)) / fb;
      }
      sum += acc / (d_max + 1);
    }
  }
  return sum;
}

ASearch search_a(int n_lo, int n_hi) {
  ASearch r{{}, 0, INFINITY};
  for (int i = 1; i <= 40; ++i) {
    const double a = i * 5 / 100.0;  // 95/100.0 is the double nearest 0.95
    const double s = error_with_blinn(a, n_lo, n_hi);
    r.points.push_back({a, s});
    if (s < r.best_sum) r.best_sum = s, r.best_a = a;
  }
  return r;
}

EpicenterMax max_epicenter_delta_over_n(double a, int k, int n_lo, int n_hi) {
  check_n_range(n_lo, n_hi);
  EpicenterMax best{-1, 0, 0};
  for (int n = std::max(n_lo, k + 1); n <= n_hi; ++n) {
    const MaxDelta m = max_epicenter_delta(n, k, a);
    if (m.delta > best.delta) best = {m.delta, n, m.x};
  }
  return best;
}

BestA best_a_for_k(int k, int n_lo, int n_hi) {
  check_n_range(n_lo, n_hi);
  if (k < 1 || k >= n_hi) throw DomainError("k", k, "1 <= k < n_hi = " + std::to_string(n_hi));
  // The maximum over n sits at the range's small end for every a tried, but
  // that is not assumed: a coarse scan of a on every tenth n (and the first
  // twenty) brackets the minimum, Brent's method on every n refines it.
  auto worst_sparse = [&](double a) {
    double w = 0;
    for (int n = std::max(n_lo, k + 1); n <= n_hi; n += (n < n_lo + 20 ? 1 : 10))
      w = std::max(w, max_epicenter_delta(n, k, a).delta);
    return w;
  };
  double best_a = 0.5, best = worst_sparse(best_a);
  constexpr double kStep = 0.02;
  for (double a = 0.5 + kStep; a <= 1.5 + 1e-9; a += kStep) {
    const double w = worst_sparse(a);
    if (w < best) best = w, best_a = a;
  }
  auto worst = [&](double a) { return max_epicenter_delta_over_n(a, k, n_lo, n_hi).delta; };
  const auto [a, v] = boost::math::tools::brent_find_minima(worst, best_a - kStep, best_a + kStep, 24);
  (void)v;
  return {k, a, max_epicenter_delta_over_n(a, k, n_lo, n_hi)};
}

std::vector<BestA> best_a_per_k(int k_max, int n_lo, int n_hi) {
  if (k_max < 1 || k_max > 15) throw DomainError("k_max", k_max, "1..15");
  std::vector<std::future<BestA>> jobs;
  for (int k = 1; k <= k_max; ++k)
    jobs.push_back(std::async(std::launch::async, [=] { return best_a_for_k(k, n_lo, n_hi); }));
  std::vector<BestA> out;
  for (auto& j : jobs) out.push_back(j.get());
  return out;
}

}  // namespace lobefx::paper
