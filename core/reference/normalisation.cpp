#include "normalisation.hpp"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "domain.hpp"
#include "models.hpp"

namespace lobefx {
namespace {
constexpr double kPi = std::numbers::pi;
}

double lobe_integral(double n, int k) {
  const double s = angle_scale(n, k, kModA);
  // Substituting u = s t moves the lobe to the fixed interval [0, pi/2] and
  // turns cos t sin t into sin(2t)/2, so the integrand is bounded and smooth
  // for every n: Int = 1/(2s) integral_0^{min(pi/2, s pi/2)} cos(u)^k sin(2u/s) du.
  // Past cos(u)^k = 1e-20 the integrand adds under 1e-16 of Int for every k
  // <= 999; cutting there keeps the adaptive rule on the lobe, where without
  // it some (n, k) chase round-off in the flat tail down to the depth limit.
  const double tail = std::acos(std::exp(-46.0 / k));
  const double upper = std::min({kPi / 2, s * kPi / 2, tail});
  auto f = [&](double u) { return std::pow(std::cos(u), k) * std::sin(2 * u / s); };
  // A 61-point rule resolves the lobe on this interval almost at once; a small
  // depth limit matters because Boost halves the tolerance at each level, so a
  // tight tolerance would otherwise recurse on round-off to the limit.
  const double v = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
      f, 0.0, upper, 6, 1e-12);
  return v / (2 * s);
}

double coef(double n, int k) { return 1 / (2 * kPi * lobe_integral(n, k)); }

std::string_view name(CoefFit fit) {
  return fit == CoefFit::published ? "published" : "unrounded";
}

double coef_fit(CoefFit fit, double n, int k) {
  check_n(n);
  check_k(k, n);
  if (fit == CoefFit::published) return (0.11 / (k - 0.07) + 0.15) * (n - 0.48) + 0.28;
  return (0.105868 / (k - 0.0702525) + 0.151038) * (n - 0.48627) + 0.276514;
}

double fit_delta(CoefFit fit, double n, int k) {
  // 2 pi Int first: coef_fit grows like n and 2 pi coef_fit overflows for n
  // near the largest double, where the product with 2 pi Int (about 1) does not.
  return std::abs(coef_fit(fit, n, k) * (2 * kPi * lobe_integral(n, k)) - 1);
}

std::vector<MaxFitDelta> max_fit_delta(std::span<const CoefFit> fits, int k_lo, int k_hi,
                                       int n_hi, unsigned threads) {
  if (k_lo < 1) throw DomainError("k_lo", k_lo, "k_lo >= 1");
  if (k_hi < k_lo) throw DomainError("k_hi", k_hi, "k_hi >= k_lo");
  if (n_hi <= k_hi) throw DomainError("n_hi", n_hi, "n_hi > k_hi");
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::vector<MaxFitDelta>> best(threads);
  for (auto& b : best)
    for (CoefFit f : fits) b.push_back({f, -1, 0, 0});
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      // Interleaved k so that each thread gets long and short n ranges alike.
      for (int k = k_lo + static_cast<int>(t); k <= k_hi; k += static_cast<int>(threads))
        for (int n = k + 1; n <= n_hi; ++n) {
          const double two_pi_int = 2 * kPi * lobe_integral(n, k);
          for (auto& b : best[t]) {
            const double d = std::abs(coef_fit(b.fit, n, k) * two_pi_int - 1);
            if (d > b.delta) b = {b.fit, d, n, k};
          }
        }
    });
  }
  for (auto& th : pool) th.join();
  std::vector<MaxFitDelta> out = best[0];
  for (unsigned t = 1; t < threads; ++t)
    for (std::size_t i = 0; i < out.size(); ++i)
      if (best[t][i].delta > out[i].delta) out[i] = best[t][i];
  return out;
}

double coef_phong(double n) {
  check_n(n);
  return (n + 2) / (2 * kPi);
}
double coef_blinn_phong_exact(double n) {
  check_n(n);
  // (n+2)/(8 pi) times (n+4)/(2^(-n/2) + n): the product (n+2)(n+4) would
  // overflow for n above 1.3e154.
  return (n + 2) / (8 * kPi) * ((n + 4) / (std::exp2(-n / 2) + n));
}
double coef_blinn_phong_approx(double n) {
  check_n(n);
  return (n + 8) / (8 * kPi);
}

}  // namespace lobefx

namespace lobefx {

LinearCoefFit fit_coef_linear(int k, double n_lo, double n_hi) {
  if (!(std::isfinite(n_lo) && std::isfinite(n_hi) && n_lo < n_hi))
    throw DomainError("n range", n_hi, "finite n_lo < n_hi");
  // A dense grid, geometric (coef bends most at small n), with both ends.
  constexpr int kGrid = 400;
  std::vector<double> xs(kGrid), cs(kGrid);
  for (int i = 0; i < kGrid; ++i) {
    xs[i] = n_lo * std::pow(n_hi / n_lo, static_cast<double>(i) / (kGrid - 1));
    cs[i] = coef(xs[i], k);
  }
  // Remez exchange for a line under relative weight: on a reference of three
  // grid points solve slope x_i + offset - c_i = (-1)^i E c_i, then swap in
  // the grid point of largest error keeping the signs alternating.
  int ref[3] = {0, kGrid / 2, kGrid - 1};
  LinearCoefFit f;
  for (int iter = 0; iter < 60; ++iter) {
    double a[3][4];
    for (int r = 0; r < 3; ++r) {
      const int i = ref[r];
      a[r][0] = xs[i];
      a[r][1] = 1;
      a[r][2] = -((r % 2) ? -1.0 : 1.0) * cs[i];
      a[r][3] = cs[i];
    }
    for (int c = 0; c < 3; ++c) {  // Gauss-Jordan with partial pivoting
      int p = c;
      for (int r = c + 1; r < 3; ++r)
        if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
      for (int j = 0; j < 4; ++j) std::swap(a[c][j], a[p][j]);
      for (int r = 0; r < 3; ++r)
        if (r != c) {
          const double m = a[r][c] / a[c][c];
          for (int j = 0; j < 4; ++j) a[r][j] -= m * a[c][j];
        }
    }
    f.slope = a[0][3] / a[0][0];
    f.offset = a[1][3] / a[1][1];
    const double e_ref = std::abs(a[2][3] / a[2][2]);
    int worst = 0;
    double emax = -1;
    auto err = [&](int i) { return (f.slope * xs[i] + f.offset) / cs[i] - 1; };
    for (int i = 0; i < kGrid; ++i)
      if (std::abs(err(i)) > emax) emax = std::abs(err(i)), worst = i;
    f.max_rel = emax;
    f.where = xs[worst];
    if (emax <= e_ref * (1 + 1e-9)) break;
    // Exchange: the new point replaces the reference point whose sign it
    // shares among its neighbours, so that signs keep alternating.
    const double sw = err(worst) > 0 ? 1 : -1;
    auto sgn = [&](int r) { return err(ref[r]) > 0 ? 1.0 : -1.0; };
    if (worst < ref[0]) {
      if (sgn(0) == sw) ref[0] = worst;
      else ref[2] = ref[1], ref[1] = ref[0], ref[0] = worst;
    } else if (worst > ref[2]) {
      if (sgn(2) == sw) ref[2] = worst;
      else ref[0] = ref[1], ref[1] = ref[2], ref[2] = worst;
    } else if (worst < ref[1]) {
      if (sgn(0) == sw) ref[0] = worst;
      else ref[1] = worst;
    } else {
      if (sgn(1) == sw) ref[1] = worst;
      else ref[2] = worst;
    }
  }
  return f;
}

}  // namespace lobefx
