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
  return std::abs(coef_fit(fit, n, k) * 2 * kPi * lobe_integral(n, k) - 1);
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
  return (n + 2) * (n + 4) / (8 * kPi * (std::exp2(-n / 2) + n));
}
double coef_blinn_phong_approx(double n) {
  check_n(n);
  return (n + 8) / (8 * kPi);
}

}  // namespace lobefx
