#pragma once
// Stability on stiff and extreme cases (a report of the main job): for each
// evaluator and case the result, its error, and whether the evaluator stayed
// finite, monotone in x and free of wrap-around. A failed check carries the
// reason it is expected (the table's `note`); an unexplained failure is a bug.
#include <iosfwd>
#include <string>
#include <vector>

namespace lobefx {

struct StabilityRow {
  std::string evaluator;  // blinn, schlick, F_ar, F_mod, fixed-chord, fixed-dot
  std::string case_name;  // "x = 0", "cutoff", "t <= 0", "zero vector", ...
  double n = 0;
  int k = 0;
  double x = 0;
  std::string result;     // the value, or the error the API raised
  double reference = 0;   // what it is compared with (see `against`)
  std::string against;    // "F_mod", "Blinn", "error expected", ...
  double error = 0;       // |result - reference| (0 where not numeric)
  bool finite = true;
  bool monotone = true;   // non-increasing over x in [0, 1.2 gran] at this (n, k), and
                          // for the angle models 0 from the cutoff on
  bool no_wrap = true;    // stays in [0, 1], no jump up by half the range
  std::string note;       // why a failed check is expected; empty when all pass
  bool passed() const { return finite && monotone && no_wrap; }
};

// The whole table. k_max bounds k; the fixed-point rows use a unit sized for n
// up to 1e6 (plan.hpp's sized_config) with output_bits fraction bits.
std::vector<StabilityRow> stability_table(int k_max = 5, int output_bits = 16);

void write_stability_csv(std::ostream& os, const std::vector<StabilityRow>& rows);

}  // namespace lobefx
