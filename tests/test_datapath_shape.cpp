// The datapath's shape (core/fixed/datapath_shape.hpp): every shift and
// width follows from the configuration as unit_model.hpp describes it.
#include <gtest/gtest.h>

#include "datapath_shape.hpp"
#include "domain.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

TEST(DatapathShape, TheCompileTimeDefaultIsTheDefaultConfigurations) {
  const UnitConfig c = default_config();
  EXPECT_EQ(kDefaultShape.w_cut, w_cut_code(c));
  EXPECT_TRUE(shape(c) == kDefaultShape);
  EXPECT_TRUE(UnitModel(c).shape() == kDefaultShape);
}

TEST(DatapathShape, DefaultShiftsAndWidthsAsDocumented) {
  // unit_model.hpp: q u35.34, R u29.28 with rs = 26, theta2 u36.34, s2 u36.22,
  // w_r u48.32, W_CUT = 0x277a79938, cs = 24, c u29.28, y u17.16, out u28.16.
  const DatapathShape S = shape(default_config());
  EXPECT_TRUE(S.chord);
  EXPECT_EQ(S.qfull_frac, 46);
  EXPECT_EQ(S.qs, 12);
  EXPECT_EQ(S.q_w, 35);
  EXPECT_EQ(S.rs, 26);
  EXPECT_EQ(S.r_w, 29);
  EXPECT_EQ(S.ts, 28);
  EXPECT_EQ(S.t_w, 36);
  EXPECT_EQ(S.s2_w, 36);
  EXPECT_EQ(S.ws, 24);
  EXPECT_EQ(S.wr_w, 48);
  EXPECT_EQ(S.w_cut, 0x277a79938);
  EXPECT_EQ(S.cs, 24);
  EXPECT_EQ(S.c_w, 29);
  EXPECT_EQ(S.ys, 12);
  EXPECT_EQ(S.y_w, 17);
  EXPECT_EQ(S.os, 20);
  EXPECT_EQ(S.out_w, 28);
  EXPECT_EQ(S.power_stages, 4);
  EXPECT_EQ(S.latency, 9);
  EXPECT_EQ(S.q_half, std::int64_t{1} << 11);
  EXPECT_EQ(S.r_half, std::int64_t{1} << 25);
}

TEST(DatapathShape, LatencyCountsEveryRegisterStage) {
  UnitConfig c = default_config();
  for (int k_max : {1, 2, 5, 15}) {
    for (bool norm : {false, true}) {
      c.k_max = k_max;
      c.normalise = norm;
      c.materials = {{100, 1}};
      // q, theta2, w, c, max(1, k_max - 1) power stages, normalise.
      EXPECT_EQ(shape(c).latency, 4 + std::max(1, k_max - 1) + (norm ? 1 : 0)) << k_max << norm;
    }
  }
}

TEST(DatapathShape, RangeCutNarrowsQAndTheRTable) {
  UnitConfig c = default_config();
  const DatapathShape full = shape(c);
  c.r_range_bits = 3;
  const DatapathShape cut = shape(c);
  EXPECT_EQ(cut.q_bits, full.q_bits - 3);
  EXPECT_EQ(cut.q_lim, (std::int64_t{1} << cut.q_bits) - 1);
  EXPECT_EQ(full.q_lim, full.q_max);
  EXPECT_EQ(cut.rs, full.rs - 3);  // the same entries over an eighth of the range
}

TEST(DatapathShape, TruncationHasNoHalvesAndAnExactLeftShiftNone) {
  UnitConfig c = default_config();
  c.rounding = fx::Rounding::truncate;
  const DatapathShape S = shape(c);
  EXPECT_EQ(S.q_half, 0);
  EXPECT_EQ(S.r_half, 0);
  EXPECT_EQ(S.t_half, 0u);
  EXPECT_EQ(S.o_half, 0u);
  // q_frac above 2F: q = q_full << -qs, exact, nothing to round.
  UnitConfig n = default_config();
  n.input_bits = 12;  // 2F = 22 < q_frac = 34
  const DatapathShape N = shape(n);
  EXPECT_EQ(N.qs, -12);
  EXPECT_EQ(N.q_half, 0);
}

TEST(DatapathShape, ARoundingShiftOf64OrMoreIsRefused) {
  UnitConfig c = default_config();
  c.q_frac = 58;
  c.r_frac = 60;
  c.theta2_frac = 8;  // ts = 110
  EXPECT_THROW(shape(c), DomainError);
}

}  // namespace
}  // namespace lobefx
