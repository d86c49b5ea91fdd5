// The double reference against 50-digit MPFR where it is stiff: cos(x)^n for
// n up to 1e6, F_mod near x = 0 and near its cutoff, and Int(n,k) for k up to 999.
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/multiprecision/mpfr.hpp>
#include <cmath>

#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx {
namespace {

using Big = boost::multiprecision::mpfr_float_50;

Big big_pi() { return boost::multiprecision::acos(Big(-1)); }

// Evaluated at the same double x as the reference, so only the algorithm differs.
Big blinn_mp(double x, double n) { return boost::multiprecision::pow(cos(Big(x)), Big(n)); }
Big fmod_mp(double x, double n, int k) {
  const Big u = boost::multiprecision::sqrt(Big(0.95) * Big(n) / k) * Big(x);
  if (u >= big_pi() / 2) return 0;
  return boost::multiprecision::pow(cos(u), k);
}
// Int in its original form over t, to min(gran, pi/2), independent of the
// substitution and tail cut the double code uses.
Big int_mp(double n, int k) {
  const Big s = boost::multiprecision::sqrt(Big(0.95) * Big(n) / k);
  const Big upper = boost::multiprecision::min(Big(big_pi() / 2 / s), Big(big_pi() / 2));
  auto f = [&](const Big& t) -> Big {
    return boost::multiprecision::pow(cos(s * t), k) * cos(t) * sin(t);
  };
  return boost::math::quadrature::gauss_kronrod<Big, 61>::integrate(f, Big(0), upper, 12,
                                                                    Big(1e-25));
}

double rel(double a, const Big& b) { return static_cast<double>(abs((Big(a) - b) / b)); }

TEST(Mpfr, BlinnStiffNearZero) {
  for (double n : {1e4, 1e5, 1e6})
    for (double x : {1e-9, 1e-6, 1e-4, 1e-3, 3e-3}) {
      const Big ref = blinn_mp(x, n);
      if (ref < Big(1e-300)) continue;
      EXPECT_LT(rel(blinn(x, n), ref), 1e-14) << "n=" << n << " x=" << x;
    }
}

TEST(Mpfr, BlinnNaivePowIsWorseWhereItMatters) {
  // Why the reference does not use pow(cos x, n): at n = 1e6, x = 1e-3 the
  // naive form is off by more than the reference by orders of magnitude.
  const double n = 1e6, x = 1e-3;
  const Big ref = blinn_mp(x, n);
  EXPECT_LT(rel(blinn(x, n), ref), 1e-14);
  EXPECT_GT(rel(std::pow(std::cos(x), n), ref), 1e-12);
}

TEST(Mpfr, FmodNearZeroAndCutoff) {
  for (double n : {1e4, 1e5, 1e6})
    for (int k : {1, 2, 5}) {
      const double g = gran(n, k);
      for (double f : {1e-9, 1e-4, 0.5, 0.9})
        EXPECT_LT(rel(f_mod(f * g, n, k), fmod_mp(f * g, n, k)), 1e-14) << n << " " << k << " " << f;
      // Near the cutoff F_mod ~ (pi/2 - u)^k is ill-conditioned in x itself;
      // in absolute terms the double result is still within round-off.
      for (double f : {1 - 1e-6, 1 - 1e-12}) {
        const double x = f * g;
        EXPECT_LT(std::abs(f_mod(x, n, k) - static_cast<double>(fmod_mp(x, n, k))), 1e-15)
            << n << " " << k << " " << f;
      }
      EXPECT_LT(f_mod(g, n, k), 1e-15);  // continuous: cos(s x) is one rounding from 0 there
      EXPECT_EQ(fmod_mp(g * (1 + 1e-13), n, k), Big(0));  // same cutoff within 1e-13
    }
}

TEST(Mpfr, IntegralUpToK999AndN1e6) {
  const std::pair<double, int> points[] = {{2, 1},    {3, 2},      {25, 2},   {1000, 1},
                                           {1e6, 1},  {1e6, 5},    {1e4, 50}, {600, 599},
                                           {1000, 999}, {1e6, 999}, {1e5, 300}};
  for (auto [n, k] : points)
    EXPECT_LT(rel(lobe_integral(n, k), int_mp(n, k)), 1e-13) << "n=" << n << " k=" << k;
}

}  // namespace
}  // namespace lobefx
