#pragma once
// Bounds, not samples: the unit's largest error over every q code, and what
// that bounds once stage 1's rounding and the inputs' are carried through
// the lobe's slope. Errors in ulps of y_fmt(), as in quant_error.hpp.
//
// D, exact. After stage 1 the unit is a function y(q) of the q code (and the
// material and, per pixel, the n code): UnitModel::eval_q. Against the lobe
// at the code's own q, F(q) = lobe(2 asin(sqrt(q)/2)) (cos^n lobes: (1 -
// q/2)^n), D = max |y(q) - F(q)| over every q code of q_fmt() (per pixel:
// over every n code of the material's range too, F at the n it carries).
// F falls monotonically in q, so over a run of codes with one y the error
// is largest at the run's two ends: only those need F. Two scans find the
// runs, and give the same D (test_error_bound):
//   every_code  y of every code through the batch path (eval_q_batch).
//   runs        y(q) is non-increasing in q when the R (or L/q) table rises
//               and the C (or 2^-f, or lut) table falls (checked here:
//               y_monotone_in_q): every stage after stage 1 is then
//               monotone (interpolation between monotone entries, products
//               of non-negative values, roundings, clamps, the cut to 0;
//               Blinn's exp stage across a step of e because 2 E[2^CA] >=
//               E[0]). So two codes with the same y bound a run, and
//               bisection finds each step of y in a few batch evaluations.
//               Where the premise fails, every_code is used.
//
// The sampled maxima are against F of a q that stage 1 did not round
// (datapath: the exact q of the input codes) or of the exact vectors (e2e).
// Their distance to the code's own q, carried through the slope S:
//   S = max |dF/dq|. With F = cos(s x)^k, s^2 = a n / k >= 1, q = 4 sin^2(x/2)
//     (dq/dx = 2 sin x): dF/dq = -k s cos^(k-1)(s x) sin(s x) / (2 sin x), and
//     sin(s x) <= s sin x for s x <= pi/2, so |dF/dq| <= k s^2 / 2 = a n / 2,
//     reached as q -> 0. cos^n lobes (blinn, lut): n / 2 (a = 1, k = 1).
//     Per pixel: the largest n code's n. In y ulps per q ulp: S 2^(YF - QF).
//   E1 = stage 1's rounding of q_full to q in q ulps: 0 when q keeps every
//     bit (QS <= 0), 1/2 half-up, 1 truncate. The saturated top code holds
//     q_full up to 2: D also measures it against F(2), so E1 holds there.
//   E_in = the input codes' rounding of exact unit vectors, in q ulps: each
//     component within 2^-F / 2 (half-up), one saturating (+1 -> 1 - 2^-F)
//     within 2^-F, so |N' - N| <= e = sqrt(1.5) 2^-F; chord
//     |q' - q| = | |d'|^2 - |d|^2 | <= 2e (2|d| + 2e) <= 8e + 4e^2, dot
//     |q' - q| = 2 |N'.H' - N.H| <= 4e + 2e^2.
//   datapath_max_ulp_bound = D + S E1   (>= the sampled datapath maximum)
//   e2e_max_ulp_bound <= D + S (E1 + E_in) (>= the sampled e2e maximum): each
//     run's y against F at the run's q codes widened by E1 and E_in (F
//     monotone, so at the widened ends), tighter than the slope's product.
#include <cstdint>
#include <string>

#include "unit_config.hpp"
#include "unit_model.hpp"

namespace lobefx {

enum class BoundScan : std::uint8_t { runs, every_code };
const char* name(BoundScan s);

struct ErrorBound {
  double n = 0;
  int k = 0;
  double q_codes_max_ulp = 0;      // D: max |y(q) - F(q)| over every code
  std::int64_t worst_q = 0;        // a q code where D is reached
  std::int64_t worst_n_code = 0;   // with this n code (per pixel; else 0)
  double slope_ulp = 0;            // S in y ulps per q ulp
  double stage1_q_ulps = 0;        // E1
  double input_q_ulps = 0;         // E_in
  double datapath_max_ulp_bound = 0;
  double e2e_max_ulp_bound = 0;
  std::uint64_t q_codes = 0;       // q codes covered per n code: 2^(QF + 1)
  std::uint64_t n_codes = 1;       // n codes covered (1: a fixed material)
  std::uint64_t evaluated = 0;     // codes run through the batch path
  BoundScan scan = BoundScan::runs;
  // Why there is no bound ("" when there is one): its n codes past the
  // plan's budget (PlanOptions::bound_max_n_codes); the figures are then 0.
  std::string not_computed;
};

// The n codes bound_error scans for m (1 for a fixed material; per pixel,
// every code of its range, each costing a scan over the q codes).
std::uint64_t bound_n_codes(const UnitModel& model, const MaterialSpec& m);

// Whether y(q) of material mi is non-increasing in q (the runs scan's
// premise): the tables' monotonicity, as argued above.
bool y_monotone_in_q(const UnitModel& model, std::uint32_t mi);

// The bounds for material m alone on model's tables (m added to a copy, as
// analyse() does). scan = runs falls back to every_code where the premise
// fails (the result names the scan it used).
ErrorBound bound_error(const UnitModel& model, const MaterialSpec& m, BoundScan scan = BoundScan::runs);

}  // namespace lobefx
