#include "models.hpp"

#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <numbers>

#include "domain.hpp"

namespace lobefx {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// cos(x)^n for 0 <= x < pi/2. cos x = 1 - 2 sin^2(x/2) keeps full relative
// precision of 1 - cos x near 0, which pow(cos x, n) would round away and then
// multiply by n: at n = 1e6 that is the difference between 1e-16 and 1e-10.
double cos_pow(double x, double n) {
  const double h = std::sin(x / 2);
  return std::exp(n * std::log1p(-2 * h * h));
}

void check_vector(const char* name, const Vec3& v) {
  if (!is_finite(v)) throw DomainError(name, norm(v), "a vector with finite components");
  if (norm(v) == 0) throw DomainError(std::string("|") + name + "|", 0.0, "a non-zero vector");
}

Vec3 unit(const Vec3& v) { return (1 / norm(v)) * v; }

}  // namespace

double blinn(double x, double n) {
  check_n(n);
  check_x(x);
  if (x >= kHalfPi) return 0;
  return cos_pow(x, n);
}

double blinn(const Vec3& N, const Vec3& L, const Vec3& V, double n) {
  check_vector("N", N);
  check_vector("L", L);
  check_vector("V", V);
  const Vec3 sum = unit(L) + unit(V);
  if (norm(sum) == 0) throw DomainError("|L+V|", 0.0, "L and V not opposite (no half-vector)");
  return blinn(angle_between(N, sum), n);
}

double phong(const Vec3& N, const Vec3& L, const Vec3& V, double n) {
  check_vector("N", N);
  check_vector("L", L);
  check_vector("V", V);
  const Vec3 nu = unit(N), lu = unit(L);
  const Vec3 r = 2 * dot(nu, lu) * nu - lu;
  return blinn(angle_between(unit(V), r), n);
}

double schlick(double t, double n) {
  check_n(n);
  if (!(t >= -1 && t <= 1)) throw DomainError("t", t, "-1 <= t <= 1 (a cosine)");
  if (t <= 0) return 0;
  return t / (n - n * t + t);
}

double angle_scale(double n, int k, double a) {
  check_n(n);
  check_k(k, n);
  check_a(a);
  return std::sqrt(a * n / k);
}

double angle_based(double x, double n, int k, double a) {
  check_x(x);
  const double u = angle_scale(n, k, a) * x;
  if (u >= kHalfPi) return 0;
  return cos_pow(u, k);
}

double epicenter_bound(double n) {
  check_n(n);
  if (n == 1) return kHalfPi;
  return std::atan(1 / std::sqrt(n - 1));
}

double gran(double n, int k, double a) { return kHalfPi / angle_scale(n, k, a); }

double epicenter_delta(double x, double n, int k, double a) {
  const double fb = blinn(x, n);
  if (!(fb > 0)) throw DomainError("x", x, "x < pi/2, where the Blinn lobe is positive");
  return std::abs(angle_based(x, n, k, a) - fb) / fb;
}

MaxDelta max_epicenter_delta(double n, int k, double a) {
  const double xe = epicenter_bound(n);
  constexpr int kScan = 256;
  MaxDelta best{epicenter_delta(0, n, k, a), 0};
  int best_i = 0;
  for (int i = 1; i <= kScan; ++i) {
    const double x = xe * i / kScan;
    const double d = epicenter_delta(x, n, k, a);
    if (d > best.delta) best = {d, x}, best_i = i;
  }
  // Refine an interior maximum; a maximum at the zone's edge is already exact.
  if (best_i > 0 && best_i < kScan) {
    const double lo = xe * (best_i - 1) / kScan, hi = xe * (best_i + 1) / kScan;
    auto neg = [&](double x) { return -epicenter_delta(x, n, k, a); };
    const auto [x, v] = boost::math::tools::brent_find_minima(neg, lo, hi, 52);
    if (-v > best.delta) best = {-v, x};
  }
  return best;
}

}  // namespace lobefx
