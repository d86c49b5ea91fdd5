#pragma once
// Choosing the angle scale a of F(a) = cos(sqrt(a n/k) x)^k per material.
// The unit's stage 3 multiplies by s2 = a n / k, a constant of the material
// table, so any a costs the same hardware as the paper's 0.95: a can be fitted
// to what the material needs.
//
//   minimax    the a that minimises the largest |F(a)(x) - cos(x)^n| over the
//              whole lobe, x in [0, pi/2], cutoff included (lobe units: the
//              error a picture shows)
//   epicenter  the a that minimises the paper's max epicenter delta,
//              |F(a) - F_B| / F_B over [0, atan(1/sqrt(n-1))]
//
// Each is located by a scan over a refined with Brent's method; the
// objectives are maxima found by a dense scan of x refined the same way.
namespace lobefx {

struct LobeError {
  double err = 0;  // max |F(a)(x) - cos(x)^n|
  double x = 0;    // where it occurs
};
// The whole lobe's error of F(a) against Blinn: x in [0, pi/2].
LobeError max_blinn_error(double n, int k, double a);

struct ScaleChoice {
  double a = 0;
  double objective = 0;  // the minimised maximum at a
};

// The range of a the fits search (0.95 lies well inside it).
inline constexpr double kScaleMin = 0.3, kScaleMax = 2.0;

ScaleChoice minimax_scale(double n, int k);
ScaleChoice epicenter_scale(double n, int k);
// One a for every n in [n_lo, n_hi] (a per-pixel material: s2 = (a/k) n is a
// line through 0): the a whose worst max_blinn_error over the range, taken on
// a log-spaced grid of `grid` values of n with both ends, is least.
ScaleChoice minimax_scale_over_n(double n_lo, double n_hi, int k, int grid = 17);
// The same for the epicenter delta: the a whose worst max_epicenter_delta over
// the range is least.
ScaleChoice epicenter_scale_over_n(double n_lo, double n_hi, int k, int grid = 17);

}  // namespace lobefx
