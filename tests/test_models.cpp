// The double reference models: values, limits, and the domain of every argument.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "domain.hpp"
#include "models.hpp"

namespace lobefx {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Blinn, MatchesCosPowerAndClampsPastHorizon) {
  for (double n : {1.0, 2.0, 7.5, 300.0})
    for (double x : {0.0, 0.1, 0.5, 1.2, 1.5})
      EXPECT_NEAR(blinn(x, n), std::pow(std::cos(x), n), 1e-14) << n << " " << x;
  EXPECT_EQ(blinn(0, 1e6), 1.0);
  EXPECT_EQ(blinn(kPi / 2, 3), 0.0);
  EXPECT_EQ(blinn(2.0, 3), 0.0);
}

TEST(Blinn, FromVectorsUsesHalfVector) {
  const Vec3 N{0, 0, 1}, L{1, 0, 1}, V{-1, 0, 1};  // H = N
  EXPECT_DOUBLE_EQ(blinn(N, L, V, 50), 1.0);
  const Vec3 L2{std::sin(0.4), 0, std::cos(0.4)}, V2{0, 0, 1};  // H at 0.2 rad
  EXPECT_NEAR(blinn(N, L2, V2, 50), std::pow(std::cos(0.2), 50), 1e-13);
  // Lengths do not matter: the model normalises.
  EXPECT_NEAR(blinn(3.0 * N, 2.0 * L2, 5.0 * V2, 50), blinn(N, L2, V2, 50), 1e-14);
}

TEST(Phong, MirrorDirectionGivesOne) {
  const Vec3 N{0, 0, 1}, L{1, 0, 1}, V{-1, 0, 1};
  EXPECT_NEAR(phong(N, L, V, 100), 1.0, 1e-12);
  const Vec3 V2{0, 0, 1};  // 45 degrees from R
  EXPECT_NEAR(phong(N, L, V2, 2), 0.5, 1e-12);
}

TEST(Schlick, RationalForm) {
  EXPECT_DOUBLE_EQ(schlick(1, 50), 1.0);
  EXPECT_DOUBLE_EQ(schlick(0.5, 3), 0.5 / (3 - 1.5 + 0.5));
  EXPECT_EQ(schlick(0, 10), 0.0);
  EXPECT_EQ(schlick(-0.5, 10), 0.0);
}

TEST(AngleBased, FormulaCutoffAndVariants) {
  const double n = 300, x = 0.05;
  const int k = 3;
  EXPECT_NEAR(f_mod(x, n, k), std::pow(std::cos(std::sqrt(0.95 * n / k) * x), k), 1e-14);
  EXPECT_NEAR(f_ar(x, n, k), std::pow(std::cos(std::sqrt(n / k) * x), k), 1e-14);
  const double g = gran(n, k);
  EXPECT_NEAR(g, (kPi / 2) / std::sqrt(0.95 * n / k), 1e-15);
  EXPECT_NEAR(g, 1.612 * std::sqrt(double(k) / n), 1e-3 * g);  // DESIGN.md's rule of thumb
  EXPECT_LT(f_mod(g, n, k), 1e-15);  // s*gran rounds to within an ulp of pi/2
  EXPECT_EQ(f_mod(g * 1.01, n, k), 0.0);
  EXPECT_GT(f_mod(g * 0.999, n, k), 0.0);
  EXPECT_EQ(f_mod(0, n, k), 1.0);
}

TEST(AngleBased, MonotoneDecreasingUpToCutoff) {
  for (double n : {2.0, 50.0, 1e4, 1e6})
    for (int k = 1; k <= 5 && k < n; ++k) {
      const double g = gran(n, k);
      double prev = 2;
      for (int i = 0; i <= 1000; ++i) {
        const double v = f_mod(g * i / 1000, n, k);
        ASSERT_LE(v, prev) << n << " " << k << " " << i;
        prev = v;
      }
    }
}

TEST(Epicenter, BoundIsInflectionOfCosPower) {
  for (double n : {2.0, 10.0, 1000.0}) {
    const double xe = epicenter_bound(n);
    // (cos^n)'' = n cos^(n-2) x (n sin^2 x - 1) vanishes where tan^2 x = 1/(n-1).
    EXPECT_NEAR(std::tan(xe) * std::tan(xe) * (n - 1), 1.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(epicenter_bound(1), kPi / 2);
}

TEST(Epicenter, MaxDeltaBeatsEveryWholeDegreeAndDenseSample) {
  for (double n : {6.0, 40.0, 300.0, 1000.0})
    for (int k = 1; k <= 5; ++k) {
      const MaxDelta m = max_epicenter_delta(n, k, kArA);
      const double xe = epicenter_bound(n);
      ASSERT_GE(m.x, 0);
      ASSERT_LE(m.x, xe);
      EXPECT_DOUBLE_EQ(m.delta, epicenter_delta(m.x, n, k, kArA));
      for (int i = 0; i <= 5000; ++i)
        ASSERT_LE(epicenter_delta(xe * i / 5000, n, k, kArA), m.delta * (1 + 1e-9)) << n << k;
    }
}

// Bad arguments: each is a DomainError naming the field.
template <class F>
std::string field_of(F&& f) {
  try {
    f();
  } catch (const DomainError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(Domain, BadArgumentsNameTheirField) {
  EXPECT_EQ(field_of([] { blinn(0.1, 0.5); }), "n");
  EXPECT_EQ(field_of([] { blinn(0.1, kNaN); }), "n");
  EXPECT_EQ(field_of([] { blinn(0.1, kInf); }), "n");
  EXPECT_EQ(field_of([] { blinn(kNaN, 10); }), "x");
  EXPECT_EQ(field_of([] { blinn(-0.1, 10); }), "x");
  EXPECT_EQ(field_of([] { blinn(4.0, 10); }), "x");
  EXPECT_EQ(field_of([] { f_mod(0.1, 10, 0); }), "k");
  EXPECT_EQ(field_of([] { f_mod(0.1, 10, 10); }), "k");
  EXPECT_EQ(field_of([] { f_mod(0.1, 10, 12); }), "k");
  EXPECT_EQ(field_of([] { angle_based(0.1, 10, 2, 0); }), "a");
  EXPECT_EQ(field_of([] { angle_based(0.1, 10, 2, kNaN); }), "a");
  EXPECT_EQ(field_of([] { schlick(kNaN, 10); }), "t");
  EXPECT_EQ(field_of([] { schlick(1.5, 10); }), "t");
  EXPECT_EQ(field_of([] { check_k(2.5, 10); }), "k");
  EXPECT_EQ(field_of([] { check_k(kNaN, 10); }), "k");
}

TEST(Domain, BadVectorsAreErrorsNotNaN) {
  const Vec3 zero{0, 0, 0}, nan{kNaN, 0, 1}, inf{kInf, 0, 0}, up{0, 0, 1};
  EXPECT_EQ(field_of([&] { blinn(zero, up, up, 10); }), "|N|");
  EXPECT_EQ(field_of([&] { blinn(up, zero, up, 10); }), "|L|");
  EXPECT_EQ(field_of([&] { blinn(up, up, nan, 10); }), "V");
  EXPECT_EQ(field_of([&] { phong(inf, up, up, 10); }), "N");
  EXPECT_EQ(field_of([&] { blinn(up, up, Vec3{0, 0, -1}, 10); }), "|L+V|");
}

// k is bounded before any narrowing to int: 2^31 is refused as itself.
TEST(Domain, KHasAnUpperBound) {
  try {
    check_k(2147483648.0, 1e10);
    FAIL();
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(), "k = 2147483648 is out of range; allowed: k <= 1000000");
  }
  EXPECT_NO_THROW(check_k(kKMax, 1e7));
  EXPECT_THROW(check_k(kKMax + 1, 1e7), DomainError);
  EXPECT_EQ(field_of([] { f_mod(0.1, 1e300, 1000000); }), "(no error)");
}

TEST(Domain, EchoCutsAndEscapes) {
  EXPECT_EQ(echo("lacquer"), "lacquer");
  EXPECT_EQ(echo(std::string("a\0b\x1b[2J\x7f", 8)), "a\\x00b\\x1b[2J\\x7f");
  const std::string shown = echo(std::string(1000000, 'x'));
  EXPECT_EQ(shown, std::string(kEchoMax, 'x') + "... (1000000 characters, first 64 shown)");
  EXPECT_EQ(echo(std::string(kEchoMax, 'y')), std::string(kEchoMax, 'y'));  // exactly the limit: whole
}

TEST(Domain, MessageNamesValueAndRange) {
  try {
    check_k(7, 5);
    FAIL();
  } catch (const DomainError& e) {
    EXPECT_STREQ(e.what(), "k = 7 is out of range; allowed: k < n (n = 5)");
  }
}

}  // namespace
}  // namespace lobefx
