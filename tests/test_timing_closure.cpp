// Timing closure (core/rtl/timing_closure.hpp) against a stand-in for the
// flow: the "hardware" is the delay model with some stages slower than the
// calibrated one (TargetModel::stage_delay_factor), so every figure the loop
// meets is known. A stage measured slower is re-cut until the clock is met;
// a stage no cut can bring under the period ends the loop with the limit
// named; a miss outside the stages is named as such.
#include <gtest/gtest.h>

#include <string>

#include "named_configs.hpp"
#include "timing_closure.hpp"

namespace lobefx {
namespace {

const TargetModel& osu018() { return target_model("asic-osu018"); }

// The flow as the model with `hw`'s factors: each stage's worst piece.
MeasurePlan hardware(const TargetModel& hw, std::size_t materials, int* calls) {
  return [&hw, materials, calls](const UnitConfig& cfg, int iteration) {
    ++*calls;
    EXPECT_EQ(iteration, *calls);
    const TimingEstimate e = estimate_timing(cfg, materials, hw);
    MeasuredTiming m;
    m.critical_ns = e.critical_ns;
    m.critical_from = "a";
    m.critical_to = "b";
    for (int i = 0; i < kPipeStages; ++i)
      for (const auto& s : e.stages)
        if (s.name == stage_info(static_cast<PipeStage>(i)).name)
          m.stages.push_back({static_cast<PipeStage>(i), s.delay_ns, "", ""});
    return m;
  };
}

// The angle stage's cuts and slices (another stage's: its cuts).
int cuts_in(const PipelineConfig& p, PipeStage s) {
  int n = 0;
  for (int i = 0; i < kCuts; ++i)
    if (cut_info(static_cast<Cut>(i)).stage == s && p.cut[i] != Reg::none) ++n;
  if (s == PipeStage::angle) n += p.at(Mul::angle_interp) - 1 + p.at(Mul::angle_product) - 1;
  return n;
}

TEST(TimingClosure, MetAtOnceWhenTheFlowAgreesWithTheModel) {
  const UnitConfig cfg = rtl_config("narrow");
  int calls = 0;
  const ClosureResult r = close_timing(cfg, cfg.materials.size(), osu018(), 200, hardware(osu018(), cfg.materials.size(), &calls));
  EXPECT_TRUE(r.met) << r.limit;
  EXPECT_EQ(r.limit, "");
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_EQ(calls, 1);
  EXPECT_GE(r.iterations[0].slack_ns, 0);
  EXPECT_EQ(r.iterations[0].pipeline, plan_pipeline(cfg, cfg.materials.size(), osu018(), 200).pipeline);
  for (const auto& s : r.iterations[0].stages) {
    EXPECT_DOUBLE_EQ(s.model_ns, s.measured_ns) << s.name;
    EXPECT_DOUBLE_EQ(s.corrected_ns, s.model_ns) << s.name;
  }
}

TEST(TimingClosure, AStageSlowerThanTheModelIsCutAgainUntilMet) {
  const UnitConfig cfg = rtl_config("narrow");
  const std::size_t mat = cfg.materials.size();
  TargetModel hw = osu018();
  hw.stage_delay_factor[static_cast<int>(PipeStage::angle)] = 1.4;
  int calls = 0;
  const ClosureResult r = close_timing(cfg, mat, osu018(), 200, hardware(hw, mat, &calls));
  ASSERT_TRUE(r.met) << r.limit;
  ASSERT_GE(r.iterations.size(), 2u);
  const ClosureIteration &first = r.iterations.front(), &last = r.iterations.back();
  EXPECT_LT(first.slack_ns, 0);
  EXPECT_EQ(first.worst_stage, "angle");
  EXPECT_GE(last.slack_ns, 0);
  EXPECT_GT(cuts_in(last.pipeline, PipeStage::angle), cuts_in(first.pipeline, PipeStage::angle));
  // Only the stage that missed is corrected; the model of the others is the calibrated one.
  EXPECT_GT(r.model.stage_delay_factor[static_cast<int>(PipeStage::angle)], 1.0);
  for (PipeStage s : {PipeStage::q, PipeStage::scale, PipeStage::cos, PipeStage::power, PipeStage::norm})
    EXPECT_EQ(r.model.stage_delay_factor[static_cast<int>(s)], 1.0) << stage_info(s).name;
  for (const auto& s : last.stages) {
    EXPECT_LE(s.measured_ns, 5.0 + 1e-9) << s.name;
    if (s.name == "angle") {
      EXPECT_GT(s.measured_ns, s.model_ns);
    }
  }
  EXPECT_EQ(calls, static_cast<int>(r.iterations.size()));
}

TEST(TimingClosure, AStageNoCutBringsUnderThePeriodIsTheNamedLimit) {
  const UnitConfig cfg = rtl_config("narrow");
  const std::size_t mat = cfg.materials.size();
  TargetModel hw = osu018();
  hw.stage_delay_factor[static_cast<int>(PipeStage::scale)] = 6;
  int calls = 0;
  const ClosureResult r = close_timing(cfg, mat, osu018(), 250, hardware(hw, mat, &calls));
  EXPECT_FALSE(r.met);
  ASSERT_FALSE(r.iterations.empty());
  EXPECT_LE(r.iterations.size(), 6u);
  EXPECT_LT(r.iterations.back().slack_ns, 0);
  EXPECT_EQ(r.iterations.back().worst_stage, "scale");
  EXPECT_EQ(r.limit.rfind("scale (", 0), 0u) << r.limit;
  EXPECT_NE(r.limit.find("no cut left"), std::string::npos) << r.limit;
  EXPECT_NE(r.limit.find("misses the 4.000 ns period (250.0 MHz) by"), std::string::npos) << r.limit;
}

TEST(TimingClosure, AMissOutsideTheStagesIsNamed) {
  const UnitConfig cfg = rtl_config("narrow");
  const std::size_t mat = cfg.materials.size();
  int calls = 0;
  const MeasurePlan stages_fine = [&](const UnitConfig& c, int it) {
    MeasuredTiming m = hardware(osu018(), mat, &calls)(c, it);
    m.critical_ns = 5.5;  // at 200 MHz: 0.5 ns over, in none of the stages
    m.critical_from = "u_norm/v_q_reg/Q";
    m.critical_to = "in_ready";
    return m;
  };
  const ClosureResult r = close_timing(cfg, mat, osu018(), 200, stages_fine);
  EXPECT_FALSE(r.met);
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_NEAR(r.iterations[0].slack_ns, -0.5, 1e-9);
  EXPECT_NE(r.limit.find("u_norm/v_q_reg/Q -> in_ready misses the 5.000 ns period (200.0 MHz) by 0.500 ns"),
            std::string::npos)
      << r.limit;
  EXPECT_NE(r.limit.find("in no stage the planner cuts"), std::string::npos) << r.limit;
}

TEST(TimingClosure, AtLeastOneIteration) {
  const UnitConfig cfg = rtl_config("narrow");
  int calls = 0;
  EXPECT_THROW(close_timing(cfg, cfg.materials.size(), osu018(), 200, hardware(osu018(), 1, &calls), 0),
               std::invalid_argument);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace lobefx
