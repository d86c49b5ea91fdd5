#pragma once
// Energy-conserving normalisation of F_mod (DESIGN.md section 1) and its peers.
#include <span>
#include <string_view>
#include <vector>

namespace lobefx {

// Int(n,k) = integral_0^gran cos(sqrt(0.95 n/k) t)^k cos t sin t dt, by
// adaptive Gauss-Kronrod quadrature (Boost.Math), relative error ~1e-13 for
// n up to 1e6 and k up to 999 (against MPFR) and within 2e-13 of a finer
// quadrature for k up to kKMax (domain.hpp). Int is about 1/n for large n,
// so it and coef stay finite for every finite n >= 1. The upper limit is
// min(gran, pi/2): past the horizon (possible only when 0.95 n < k) light
// does not reach the surface.
double lobe_integral(double n, int k);
// The exact normalising coefficient 1 / (2 pi Int(n,k)).
double coef(double n, int k);

// The paper's fitted closed forms of coef: linear in n, for hardware.
enum class CoefFit { published, unrounded };
std::string_view name(CoefFit fit);
double coef_fit(CoefFit fit, double n, int k);
// Delta = |coef_fit * 2 pi Int - 1|: how far the fit misses energy conservation.
double fit_delta(CoefFit fit, double n, int k);

// The minimax linear form of coef over n in [n_lo, n_hi] for one k, by
// relative error: coef ~ slope * n + offset with max |fit / coef - 1| =
// max_rel (at n = where), found by Remez exchange on a dense grid. What a
// unit with per-pixel n computes in hardware (one multiply-add).
struct LinearCoefFit {
  double slope = 0, offset = 0;
  double max_rel = 0, where = 0;
};
LinearCoefFit fit_coef_linear(int k, double n_lo, double n_hi);

struct MaxFitDelta {
  CoefFit fit;
  double delta;
  int n, k;
};
// Maximum of fit_delta over whole k in [k_lo, k_hi], whole n in [k+1, n_hi],
// for each fit in `fits` (one quadrature per (n,k) serves them all).
// Parallel over k on `threads` threads (0: hardware concurrency).
std::vector<MaxFitDelta> max_fit_delta(std::span<const CoefFit> fits, int k_lo, int k_hi,
                                       int n_hi, unsigned threads = 0);

// Peers (DESIGN.md section 5).
double coef_phong(double n);             // (n+2)/(2 pi)
double coef_blinn_phong_exact(double n); // (n+2)(n+4) / (8 pi (2^(-n/2) + n))
double coef_blinn_phong_approx(double n);// (n+8)/(8 pi)

}  // namespace lobefx
