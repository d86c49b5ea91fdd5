#pragma once
// The source paper's procedures and published numbers (DESIGN.md section 1),
// so that a reproduction can be computed and compared side by side.
#include <span>
#include <vector>

#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx::paper {

// Fig. 6: coef(n, k) as published, three decimals.
struct PublishedCoef {
  int n, k;
  double coef;
};
std::span<const PublishedCoef> fig6();

// ErrorWithBlinn(a): sum over whole n in [n_lo, n_hi] and k in 1..5 with k < n
// of the mean over whole degrees d = 0 .. floor(epicenter bound in degrees)
// of 100 |F_B - F(a)| / F_B.
double error_with_blinn(double a, int n_lo, int n_hi);

struct ASearch {
  struct Point {
    double a, sum;
  };
  std::vector<Point> points;  // a = 0.05, 0.10, ..., 2.00
  double best_a;
  double best_sum;
};
// The paper's search for a over 0.05 .. 2.00 in steps of 0.05.
ASearch search_a(int n_lo = 6, int n_hi = 1000);

struct EpicenterMax {
  double delta;  // the largest max-over-x delta (a fraction, not percent)
  int n;         // the n where it occurs
  double x;      // and the x
};
// Maximum epicenter delta of F(a) over whole n in [n_lo, n_hi] at fixed k.
EpicenterMax max_epicenter_delta_over_n(double a, int k, int n_lo = 6, int n_hi = 1000);

// The a that minimises the largest epicenter delta over whole n in
// [n_lo, n_hi] at fixed k (the paper names 0.95 for every k and reports a
// variant reaching 0.8 % at k = 3 without its a), with that delta and where.
struct BestA {
  int k;
  double a;
  EpicenterMax at;  // the maximum over n at this a
};
BestA best_a_for_k(int k, int n_lo = 6, int n_hi = 1000);
// best_a_for_k for k = 1 .. k_max, on threads (about 1 s of CPU per k).
std::vector<BestA> best_a_per_k(int k_max = 5, int n_lo = 6, int n_hi = 1000);

}  // namespace lobefx::paper
