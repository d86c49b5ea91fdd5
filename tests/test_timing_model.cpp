// The delay and area model of a target (timing_model.hpp) and the pipeline
// planner: at the natural depth nothing is cut, a plan meets its clock in
// the model with the arithmetic unchanged, and the latency grows by exactly
// the registers the plan takes.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "datapath_shape.hpp"
#include "named_configs.hpp"
#include "timing_model.hpp"

namespace lobefx {
namespace {

const TargetModel& osu018() { return target_model("asic-osu018"); }

TEST(TimingModel, NaturalDepthIsOnePiecePerStage) {
  for (const auto& n : rtl_config_names()) {
    const UnitConfig c = rtl_config(n);
    const TimingEstimate e = estimate_timing(c, c.materials.size(), osu018());
    EXPECT_EQ(e.latency_cycles, shape(c).latency) << n;
    for (const auto& s : e.stages) EXPECT_EQ(s.pieces.size(), 1u) << n << " " << s.name;
    EXPECT_GT(e.fmax_mhz, 30) << n;
    EXPECT_LT(e.fmax_mhz, 250) << n;
    EXPECT_GT(e.area_um2, 1e5) << n;
  }
}

TEST(TimingModel, ASlowClockNeedsNoCut) {
  const UnitConfig c = rtl_config("narrow");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), 50);
  EXPECT_TRUE(p.met) << p.miss;
  EXPECT_TRUE(p.pipeline.natural());
}

TEST(TimingModel, APlanMeetsItsClockAndOnlyTheDepthChanges) {
  for (const char* n : {"narrow", "minimal"}) {
    const UnitConfig c = rtl_config(n);
    const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), 200);
    EXPECT_TRUE(p.met) << n << ": " << p.miss;
    EXPECT_LE(p.estimate.critical_ns, 5.0) << n;
    UnitConfig d = c;
    d.pipeline = p.pipeline;
    EXPECT_NO_THROW(d.validate()) << n;
    EXPECT_FALSE(p.pipeline.natural()) << n;
    const DatapathShape a = shape(c), b = shape(d);
    EXPECT_TRUE(same_datapath(a, b)) << n;
    EXPECT_EQ(b.latency, a.latency + p.pipeline.extra_cycles(a.power_stages)) << n;
    EXPECT_EQ(p.estimate.latency_cycles, b.latency) << n;
    EXPECT_GT(p.estimate.area_um2, estimate_timing(c, c.materials.size(), osu018()).area_um2) << n;
  }
}

TEST(TimingModel, AFasterClockTakesNoFewerRegisters) {
  const UnitConfig c = rtl_config("default");
  int last = 0;
  for (double f : {50.0, 100.0, 150.0, 180.0}) {
    const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), f);
    EXPECT_GE(p.estimate.latency_cycles, last) << f;
    last = p.estimate.latency_cycles;
    EXPECT_GE(p.estimate.fmax_mhz, f * 0.999) << f << ": " << p.miss;
  }
}

TEST(TimingModel, AClockBeyondTheCutsIsAMissThatNamesTheStage) {
  const UnitConfig c = rtl_config("default");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), 1000);
  EXPECT_FALSE(p.met);
  EXPECT_NE(p.miss.find("over the 1.00 ns period by"), std::string::npos) << p.miss;
  EXPECT_GT(p.estimate.critical_ns, 1.0);
  EXPECT_NE(p.miss.find(p.estimate.critical), std::string::npos) << p.miss;
}

TEST(TimingModel, LongReadyChainsGetSkidBuffers) {
  const UnitConfig c = rtl_config("narrow");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), 350);
  int skids = 0;
  for (Reg r : p.pipeline.cut) skids += r == Reg::skid;
  for (Reg r : p.pipeline.out) skids += r == Reg::skid;
  EXPECT_GT(skids, 0);
  EXPECT_LE(p.estimate.control_ns, 1e3 / 350);
}

// The block fits the segments are made of (timing_model.cpp's Blocks).
double logic_ns(const TargetModel& t, double d) { return std::max(0.0, d - t.t_reg); }
double add_ns(const TargetModel& t, int w) { return logic_ns(t, t.add_c0 + t.add_c1 * std::log2(w)); }
double sum_ns(const TargetModel& t, int n, int w) { return n <= 1 ? 0 : add_ns(t, w) + t.sum_step * (n - 2); }
double reg_ns(const TargetModel& t) { return t.t_reg + t.t_enable; }

const PieceTiming& piece(const TimingEstimate& e, const std::string& stage, const std::string& to) {
  for (const auto& s : e.stages)
    if (s.name == stage)
      for (const auto& p : s.pieces)
        if (p.to == to) return p;
  throw std::runtime_error("no piece of " + stage + " ending at " + to);
}

// A register level in the sum of a multiplier's partial products: the
// groups' sums before it, the sum of the groups after it, each from the
// adder fit and the sum's step per term.
TEST(TimingModel, TheSumCutSplitsThePartialProductsSum) {
  const TargetModel& t = osu018();
  UnitConfig c = rtl_config("default");
  const DatapathShape S = shape(c);
  const int pw = S.s2_w + S.t_w;
  c.pipeline.at(Mul::scale) = 8;
  c.pipeline.at(Cut::scale_partial) = Reg::reg;
  c.pipeline.at(Cut::scale_product) = Reg::reg;
  c.validate();
  const double whole = piece(estimate_timing(c, 4, t), "scale", "scale.product").delay_ns;
  EXPECT_NEAR(whole, sum_ns(t, 8, pw) + reg_ns(t), 1e-9);
  c.pipeline.at(Cut::scale_sum) = Reg::reg;
  for (int g : {1, 2, 3, 4, 8}) {
    c.pipeline.groups_of(Mul::scale) = g;
    c.validate();
    const TimingEstimate e = estimate_timing(c, 4, t);
    EXPECT_NEAR(piece(e, "scale", "scale.sum").delay_ns, sum_ns(t, group_size(8, g), pw) + reg_ns(t), 1e-9) << g;
    EXPECT_NEAR(piece(e, "scale", "scale.product").delay_ns, sum_ns(t, g, pw) + reg_ns(t), 1e-9) << g;
    if (g > 1 && g < 8) {
      EXPECT_LT(piece(e, "scale", "scale.sum").delay_ns, whole) << g;
    }
    EXPECT_EQ(e.latency_cycles, shape(c).latency);
  }
  c.pipeline.groups_of(Mul::scale) = 5;  // ceil(8 / 5) = 2 slices a group leaves the fifth group none
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// norm.y: y's rounding (from the power chain's last register) alone, the
// product after it.
TEST(TimingModel, TheNormCutTakesYsRoundingOutOfTheProduct) {
  const TargetModel& t = osu018();
  UnitConfig c = rtl_config("default");
  const DatapathShape S = shape(c);
  c.pipeline.at(Cut::norm_partial) = Reg::reg;
  const double before = piece(estimate_timing(c, 4, t), "norm", "norm.partial").delay_ns;
  c.pipeline.at(Cut::norm_y) = Reg::reg;
  const TimingEstimate e = estimate_timing(c, 4, t);
  EXPECT_NEAR(piece(e, "norm", "norm.y").delay_ns, add_ns(t, S.y_w) + reg_ns(t), 1e-9);
  EXPECT_NEAR(piece(e, "norm", "norm.partial").delay_ns, before - add_ns(t, S.y_w), 1e-9);
  EXPECT_EQ(e.latency_cycles, shape(rtl_config("default")).latency + 2);
}

// The default unit at 250 MHz: the planner needs the new cuts (a level in
// a sum, y's rounding apart) and meets the clock in the model.
TEST(TimingModel, DefaultMeets250MHzWithSumCuts) {
  const UnitConfig c = rtl_config("default");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), osu018(), 250);
  EXPECT_TRUE(p.met) << p.miss;
  EXPECT_LE(p.estimate.critical_ns, 4.0);
  int grouped = 0;
  for (int i = 0; i < kMuls; ++i)
    if (p.pipeline.groups[i] > 1) {
      ++grouped;
      EXPECT_NE(p.pipeline.at(sum_cut(static_cast<Mul>(i))), Reg::none) << mul_info(static_cast<Mul>(i)).name;
    }
  EXPECT_GT(grouped, 0);
  EXPECT_NE(p.pipeline.at(Cut::norm_y), Reg::none);
  UnitConfig d = c;
  d.pipeline = p.pipeline;
  EXPECT_NO_THROW(d.validate());
  EXPECT_TRUE(same_datapath(shape(c), shape(d)));
  EXPECT_EQ(p.estimate.latency_cycles, shape(d).latency);
}

TEST(TimingModel, UnknownTargetListsTheModels) {
  try {
    target_model("asic-osu999");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("asic-osu018"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ice40-up5k"), std::string::npos) << e.what();
  }
  const UnitConfig c = rtl_config("narrow");
  EXPECT_THROW(plan_pipeline(c, 4, osu018(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace lobefx
