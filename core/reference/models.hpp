#pragma once
// Double-precision reference of the specular lobes (DESIGN.md section 1).
// Every function checks its arguments (domain.hpp) and throws DomainError
// rather than return a NaN or a number from outside the model's domain.
#include "vec3.hpp"

namespace lobefx {

// The paper's angle scale for F_mod, and the plain variant's.
inline constexpr double kModA = 0.95;
inline constexpr double kArA = 1.0;

// Blinn lobe cos(x)^n of the angle x between N and H; 0 for x >= pi/2.
double blinn(double x, double n);
// Blinn lobe from the three vectors (any length > 0): H = (L+V)/|L+V|.
double blinn(const Vec3& N, const Vec3& L, const Vec3& V, double n);
// Phong lobe cos(angle(V, R))^n with R the mirror of L about N; 0 past 90 degrees.
double phong(const Vec3& N, const Vec3& L, const Vec3& V, double n);
// Schlick's rational stand-in for t^n: t / (n - n t + t), t = cos x; 0 for t <= 0.
double schlick(double t, double n);

// sqrt(a n / k): the factor the angle-based family scales x by.
double angle_scale(double n, int k, double a);
// Angle-based family F(a) = cos(sqrt(a n/k) x)^k below the cutoff, else 0.
double angle_based(double x, double n, int k, double a);
inline double f_ar(double x, double n, int k) { return angle_based(x, n, k, kArA); }
inline double f_mod(double x, double n, int k) { return angle_based(x, n, k, kModA); }

// Edge of the epicenter zone: atan(1/sqrt(n-1)), the inflection of cos^n.
double epicenter_bound(double n);
// Cutoff of F(a): (pi/2) / sqrt(a n / k).
double gran(double n, int k, double a = kModA);

// Relative error |F(a) - F_B| / F_B at x (x < pi/2, where F_B > 0).
double epicenter_delta(double x, double n, int k, double a);

struct MaxDelta {
  double delta;  // the maximum of epicenter_delta
  double x;      // where it occurs
};
// Maximum of epicenter_delta over the whole zone [0, epicenter_bound(n)],
// located by a dense scan refined with Brent's method, not only at whole degrees.
MaxDelta max_epicenter_delta(double n, int k, double a);

}  // namespace lobefx
