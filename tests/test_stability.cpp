// The stability table: every failed check is explained; the checks that must
// hold do.
#include <gtest/gtest.h>

#include <sstream>

#include "stability.hpp"

namespace lobefx {
namespace {

const std::vector<StabilityRow>& table() {
  static const auto rows = stability_table();
  return rows;
}

TEST(Stability, NoUnexplainedFailure) {
  ASSERT_GT(table().size(), 1000u);
  for (const auto& r : table())
    if (!r.passed()) {
      EXPECT_FALSE(r.note.empty()) << r.evaluator << " " << r.case_name << " n=" << r.n << " k=" << r.k;
    }
}

TEST(Stability, DoubleModelsAndChordUnitPassEverything) {
  for (const auto& r : table())
    if (r.evaluator != "fixed-dot") {
      EXPECT_TRUE(r.passed()) << r.evaluator << " " << r.case_name << " n=" << r.n;
    }
}

TEST(Stability, DotModeIsStiffOnlyForNarrowLobes) {
  // DESIGN.md section 2: in dot mode the inputs' length error lands on q, so
  // narrow lobes lose monotonicity; measured: n >= 1000 at 24 input bits.
  bool any_failed = false;
  for (const auto& r : table())
    if (r.evaluator == "fixed-dot" && r.case_name.rfind("N ", 0) != 0) {
      EXPECT_TRUE(r.finite && r.no_wrap) << r.case_name << " n=" << r.n;
      if (r.n <= 100) {
        EXPECT_TRUE(r.monotone) << r.case_name << " n=" << r.n;
      }
      any_failed |= !r.monotone;
    }
  EXPECT_TRUE(any_failed);  // the stiff case is real, not assumed
}

TEST(Stability, ExactAtZeroAndZeroPastCutoff) {
  for (const auto& r : table()) {
    if (r.evaluator == "fixed-chord" && r.case_name == "x = 0") {
      EXPECT_EQ(r.error, 0) << r.n;
    }
    if ((r.evaluator == "fixed-chord" || r.evaluator == "F_mod") &&
        (r.case_name == "past cutoff" || r.case_name.rfind("t ", 0) == 0)) {
      EXPECT_EQ(r.result, "0") << r.evaluator << " " << r.case_name << " n=" << r.n;
    }
  }
}

TEST(Stability, BadDoubleInputIsAnErrorAndNormaliseCannotOverflow) {
  int api = 0, norm = 0;
  for (const auto& r : table()) {
    if (r.evaluator == "double API") {
      ++api;
      EXPECT_EQ(r.result.rfind("DomainError: ", 0), 0u) << r.case_name << ": " << r.result;
    }
    if (r.case_name == "normalise at y = 1, largest coef") {
      ++norm;
      EXPECT_TRUE(r.no_wrap);
      // out = coef * 1 within coef's own rounding. In dot mode y at x = 0 is
      // itself off at n = 1e6 (the stiff case), so only the range is checked.
      if (r.evaluator == "fixed-chord") {
        EXPECT_LT(r.error, 1e-5);
      }
    }
  }
  EXPECT_EQ(api, 6);
  EXPECT_EQ(norm, 2);
}

TEST(Stability, CsvHasOneLinePerRow) {
  std::ostringstream ss;
  write_stability_csv(ss, table());
  const std::string s = ss.str();
  EXPECT_EQ(s.rfind("evaluator,case,n,k,x,result,reference,against,error,finite,monotone,no_wrap,passed,note\n", 0), 0u);
  std::size_t lines = 0;
  for (char c : s) lines += c == '\n';
  EXPECT_EQ(lines, table().size() + 1);
}

}  // namespace
}  // namespace lobefx
