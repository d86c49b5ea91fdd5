// The table peer (core/fixed/peer_lut.hpp): a cos^n table indexed by N.H,
// linearly interpolated, on the unit's quantized inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "domain.hpp"
#include "models.hpp"
#include "peer_lut.hpp"

namespace lobefx {
namespace {

TEST(PeerLut, ExactAtNodesAndZeroBelowHorizon) {
  const CosPowerLut lut(50, 256, 12, 16);
  EXPECT_EQ(lut.table_bits(), 256 * 12);
  const std::int64_t one = 1 << 15;  // 1.0 in s16.15
  // t = (1 - 2^-15)^2: in the top interval, interpolated to t^50 within 2 codes.
  const double t = std::pow(1 - std::ldexp(1.0, -15), 2);
  EXPECT_NEAR(lut.eval({0, 0, one - 1, 0, 0, one - 1}), std::ldexp(std::pow(t, 50), 12), 2);
  EXPECT_EQ(lut.eval({one - 1, 0, 0, 0, one - 1, 0}), 0);     // t = 0: cos^n = 0
  EXPECT_EQ(lut.eval({one - 1, 0, 0, -(one - 1), 0, 0}), 0);  // t < 0 clamps to 0
}

TEST(PeerLut, NodesHoldCosPowerRoundedOnce) {
  // Input s16.15 with N = (1, 0, 0) - ulp and H on the xy plane at cos = i/(E-1)
  // lands on node i only approximately; compare at the nodes' own t instead:
  // with E = 2^k + 1 entries, t = i / 2^k is exact in the index arithmetic.
  const int entries = 17, bits = 14;
  const double n = 8;
  const CosPowerLut lut(n, entries, bits, 16);
  const std::int64_t one = 1 << 15;
  for (int i = 0; i < entries; ++i) {
    // N = (1, 0, 0) as 2^15 (saturates to 2^15 - 1 in a real input; here the
    // model takes any code) and H.x = i 2^11: N.H = i / 16 exactly.
    const std::int64_t hx = i * (one / (entries - 1));
    const double expect = std::floor(std::ldexp(std::pow(static_cast<double>(i) / (entries - 1), n), bits) + 0.5);
    EXPECT_EQ(lut.eval({one, 0, 0, hx, 0, 0}), std::min(expect, std::ldexp(1.0, bits) - 1)) << i;
  }
}

TEST(PeerLut, MonotoneInTheCosine) {
  const CosPowerLut lut(300, 256, 12, 20);
  const std::int64_t one = 1 << 19;
  std::int64_t last = -1;
  for (int j = 0; j <= 1000; ++j) {
    const std::int64_t hx = (one - 1) * j / 1000;
    const std::int64_t y = lut.eval({one - 1, 0, 0, hx, 0, 0});
    EXPECT_GE(y, last) << j;
    last = y;
  }
  EXPECT_GT(last, (std::int64_t{1} << 12) - 8);  // near 1 at t = 1
}

TEST(PeerLut, BadShapesAreRefused) {
  EXPECT_THROW(CosPowerLut(50, 1, 12, 16), DomainError);
  EXPECT_THROW(CosPowerLut(50, 256, 40, 16), DomainError);
  EXPECT_THROW(CosPowerLut(50, 256, 12, 2), DomainError);
  EXPECT_THROW(CosPowerLut(0.5, 256, 12, 16), DomainError);
  EXPECT_THROW(CosPowerLut(std::nan(""), 256, 12, 16), DomainError);
}

}  // namespace
}  // namespace lobefx
