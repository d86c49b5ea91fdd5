#include "scale_fit.hpp"

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include "domain.hpp"
#include "models.hpp"

namespace lobefx {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// The largest f over [lo, hi]: a scan of `scan` intervals, the best refined
// by Brent's method between its neighbours. f may have kinks (the cutoff);
// the scan's points and the refined one are all evaluated, so the result is
// never below the true maximum at any of them.
template <class F>
std::pair<double, double> argmax(F f, double lo, double hi, int scan) {
  double best_x = lo, best = f(lo);
  int best_i = 0;
  for (int i = 1; i <= scan; ++i) {
    const double x = lo + (hi - lo) * i / scan;
    const double v = f(x);
    if (v > best) best = v, best_x = x, best_i = i;
  }
  if (best_i > 0 && best_i < scan) {
    const double a = lo + (hi - lo) * (best_i - 1) / scan, b = lo + (hi - lo) * (best_i + 1) / scan;
    const auto [x, v] = boost::math::tools::brent_find_minima([&](double t) { return -f(t); }, a, b, 52);
    if (-v > best) best = -v, best_x = x;
  }
  return {best_x, best};
}

// The a in [kScaleMin, kScaleMax] that minimises g: a scan, then Brent's
// method between the best point's neighbours.
ScaleChoice argmin_scale(const std::function<double(double)>& g) {
  const auto [a, v] = argmax([&](double t) { return -g(t); }, kScaleMin, kScaleMax, 85);
  return {a, -v};
}

}  // namespace

LobeError max_blinn_error(double n, int k, double a) {
  check_n(n);
  check_k(k, n);
  check_a(a);
  // Past both the cutoff and the point where cos^n < e^-40, both lobes are 0
  // to double precision; the scan covers that span (and at most pi/2).
  const double span = std::min(kHalfPi, 1.05 * std::max(gran(n, k, a), std::sqrt(80.0 / n)));
  auto err = [&](double x) { return std::abs(angle_based(x, n, k, a) - blinn(x, n)); };
  auto [x, e] = argmax(err, 0, span, 512);
  // The cutoff is a kink of F(a) the scan may straddle: evaluate just below it.
  const double g = std::nextafter(gran(n, k, a), 0.0);
  if (g < kHalfPi && err(g) > e) e = err(g), x = g;
  return {e, x};
}

ScaleChoice minimax_scale(double n, int k) {
  return argmin_scale([&](double a) { return max_blinn_error(n, k, a).err; });
}

ScaleChoice epicenter_scale(double n, int k) {
  return argmin_scale([&](double a) { return max_epicenter_delta(n, k, a).delta; });
}

namespace {

// n_lo .. n_hi, geometric, both ends exact.
std::vector<double> n_grid(double n_lo, double n_hi, int grid) {
  check_n(n_lo);
  check_n(n_hi);
  if (!(n_lo < n_hi)) throw DomainError("n_hi", n_hi, "above n_lo = " + format_double(n_lo));
  if (grid < 2 || grid > 1000) throw DomainError("grid", grid, "2..1000");
  std::vector<double> ns;
  for (int i = 0; i < grid; ++i) ns.push_back(n_lo * std::pow(n_hi / n_lo, static_cast<double>(i) / (grid - 1)));
  ns.back() = n_hi;
  return ns;
}

}  // namespace

namespace {

// The a whose worst err(n, a) over the grid of n is least.
template <class Err>
ScaleChoice least_worst_over_n(double n_lo, double n_hi, int grid, Err err) {
  const std::vector<double> ns = n_grid(n_lo, n_hi, grid);
  return argmin_scale([&](double a) {
    double worst = 0;
    for (double n : ns) worst = std::max(worst, err(n, a));
    return worst;
  });
}

}  // namespace

ScaleChoice minimax_scale_over_n(double n_lo, double n_hi, int k, int grid) {
  return least_worst_over_n(n_lo, n_hi, grid, [k](double n, double a) { return max_blinn_error(n, k, a).err; });
}

ScaleChoice epicenter_scale_over_n(double n_lo, double n_hi, int k, int grid) {
  return least_worst_over_n(n_lo, n_hi, grid,
                            [k](double n, double a) { return max_epicenter_delta(n, k, a).delta; });
}

}  // namespace lobefx
