// The delay and area model of a target (timing_model.hpp) and the pipeline
// planner: at the natural depth nothing is cut, a plan meets its clock in
// the model with the arithmetic unchanged, and the latency grows by exactly
// the registers the plan takes.
#include <gtest/gtest.h>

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
