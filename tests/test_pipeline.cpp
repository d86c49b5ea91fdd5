// A unit cut deeper than its natural depth (pipeline_config.hpp): every
// register cut, skid buffers and multipliers in partial products. The
// arithmetic is the model's at every depth, so the verilated unit
// co-simulates bit for bit; only the latency grows, and the cost model's
// cycles still equal the cycles Verilator counts.
#include <gtest/gtest.h>

#include "cosim.hpp"
#include "cost_model.hpp"
#include "named_configs.hpp"
#include "plan.hpp"
#include "runtime_verilate.hpp"
#include "timing_model.hpp"

namespace lobefx::cosim {
namespace {

// Every cut the unit has taken, the given stage outputs as skid buffers,
// every multiplier in `slices` (or as many as its operand allows) and its
// partial products summed in `groups` (or as many as its slices allow).
UnitConfig deepest(UnitConfig c, int slices, bool skid, int groups = 1) {
  for (int i = 0; i < kCuts; ++i) {
    const Cut x = static_cast<Cut>(i);
    if ((x == Cut::power_partial || x == Cut::power_sum) && c.k_max < 2) continue;
    if ((x == Cut::norm_y || x == Cut::norm_partial || x == Cut::norm_sum) && !c.normalise) continue;
    c.pipeline.at(x) = (skid && i % 3 == 0) ? Reg::skid : Reg::reg;
  }
  for (int i = 0; i < kPipeStages; ++i) c.pipeline.out[i] = (skid && i % 2 == 0) ? Reg::skid : Reg::reg;
  for (int i = 0; i < kMuls; ++i) {
    const int w = c.sliced_width(static_cast<Mul>(i));
    int n = w == 0 ? 1 : std::min(slices, w);
    while (n > 1 && !valid_slices(w, n)) --n;
    c.pipeline.slices[i] = n;
    int g = std::min(groups, n);
    while (g > 1 && !valid_groups(n, g)) --g;
    c.pipeline.groups[i] = g;
  }
  c.validate();
  return c;
}

void expect_bit_exact_with_its_latency(const UnitConfig& cfg, const std::string& what) {
  const auto model = std::make_shared<const UnitModel>(cfg);
  const auto unit = verilate_unit(model);
  CosimOptions o = cosim_options_for(unit);
  o.vectors = 4000;
  o.stall = 0.3;
  o.gap = 0.2;
  o.directed = true;
  const CosimResult r = run_cosim(o);
  EXPECT_TRUE(r.ok()) << what << ": " << (r.first ? r.first->report() : "lost/extra");
  const UnitCost cost = unit_cost(cfg, model->materials().size());
  // With the output stalled 30 % of the time and the input idle 20 %, a deep
  // unit fills up after its first stall: its shortest latency can be the
  // first sample's, stalled too. Without output stalls every sample takes
  // exactly the unit's latency.
  EXPECT_GE(r.latency_cycles, static_cast<std::uint64_t>(cost.latency_cycles)) << what;
  o.stall = 0;
  o.vectors = 500;
  const CosimResult r0 = run_cosim(o);
  EXPECT_TRUE(r0.ok()) << what << ": " << (r0.first ? r0.first->report() : "lost/extra");
  EXPECT_EQ(r0.latency_cycles, static_cast<std::uint64_t>(cost.latency_cycles)) << what;
  auto h = unit->make_harness();
  for (std::uint64_t n : {1u, 13u, 3000u})
    for (double stall : {0.0, 0.25}) {
      RunOptions ro;
      ro.stall = stall;
      ro.seed = n;
      const RunResult rr = h->run(random_source(*model, 5, n), ro);
      ASSERT_TRUE(rr.ok()) << what;
      EXPECT_EQ(static_cast<long long>(rr.busy_cycles()),
                cost.cycles_for(static_cast<long long>(n), static_cast<long long>(rr.blocked_cycles)))
          << what << " n=" << n << " stall=" << stall;
    }
}

TEST(Pipeline, NarrowAtEveryCutWithSkidBuffersIsBitExact) {
  const UnitConfig c = deepest(rtl_config("narrow"), 2, true);
  EXPECT_GT(shape(c).latency, shape(rtl_config("narrow")).latency + 10);
  expect_bit_exact_with_its_latency(c, "narrow, every cut");
}

TEST(Pipeline, MinimalDotModeInThreeSlicesIsBitExact) {
  expect_bit_exact_with_its_latency(deepest(rtl_config("minimal"), 3, false), "minimal, every cut");
}

TEST(Pipeline, PerPixelPlanAtEveryCutIsBitExact) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap.toml"), {300, 1});
  expect_bit_exact_with_its_latency(deepest(p.cfg, 2, true), "glossmap, every cut");
}

// The sum cuts with groups of several partial products (lobefx_mul_group's
// adder before the register, lobefx_mul_sum's after it), signed and
// unsigned products, and y's rounding registered before coef * y.
TEST(Pipeline, NarrowWithSumCutsInGroupsIsBitExact) {
  const UnitConfig c = deepest(rtl_config("narrow"), 5, false, 2);
  EXPECT_GT(c.pipeline.at(Mul::angle_product), 2);
  EXPECT_EQ(c.pipeline.groups_of(Mul::angle_product), 2);
  expect_bit_exact_with_its_latency(c, "narrow, 5 slices in 2 groups");
}

TEST(Pipeline, MinimalDotModeInThreeGroupsWithSkidBuffersIsBitExact) {
  expect_bit_exact_with_its_latency(deepest(rtl_config("minimal"), 7, true, 3), "minimal, 7 slices in 3 groups");
}

// The planner's choice for the default unit at 250 MHz, as lobefx synth
// maps it.
TEST(Pipeline, DefaultPlannedFor250MHzIsBitExact) {
  UnitConfig c = rtl_config("default");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), target_model("asic-osu018"), 250);
  c.pipeline = p.pipeline;
  c.validate();
  EXPECT_NE(c.pipeline.at(Cut::norm_y), Reg::none);
  expect_bit_exact_with_its_latency(c, "default at 250 MHz");
}

// The iCE40 plan at 50 MHz: registers after the table reads and after every
// product (block_regs, plain registers so that synth_ice40 packs them),
// multipliers whole; the arithmetic is the model's and the latency the
// cost model's.
TEST(Pipeline, NarrowPlannedForIce40At50MHzIsBitExact) {
  UnitConfig c = rtl_config("narrow");
  const PipelinePlan p = plan_pipeline(c, c.materials.size(), target_model("ice40-up5k"), 50);
  EXPECT_TRUE(p.met) << p.miss;
  for (Cut x : {Cut::angle_tables, Cut::cos_tables, Cut::angle_ipartial, Cut::angle_partial, Cut::scale_partial,
                Cut::cos_ipartial, Cut::power_partial, Cut::norm_partial})
    EXPECT_EQ(p.pipeline.at(x), Reg::reg) << cut_info(x).name;
  for (int i = 0; i < kMuls; ++i) EXPECT_EQ(p.pipeline.slices[i], 1) << i;
  c.pipeline = p.pipeline;
  c.validate();
  EXPECT_GT(shape(c).latency, shape(rtl_config("narrow")).latency);
  expect_bit_exact_with_its_latency(c, "narrow, ice40-up5k at 50 MHz");
}

TEST(Pipeline, BadPipelineFieldsAreRefusedByName) {
  UnitConfig c = rtl_config("minimal");  // no normalise stage
  c.pipeline.at(Cut::norm_partial) = Reg::reg;
  try {
    c.validate();
    FAIL() << "accepted a cut in a stage the unit lacks";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.cut.norm.partial"), std::string::npos) << e.what();
  }
  c = rtl_config("narrow");
  c.pipeline.at(Mul::angle_product) = 1000;
  try {
    c.validate();
    FAIL() << "accepted 1000 slices";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.slices.angle.product"), std::string::npos) << e.what();
  }
  c = rtl_config("narrow");
  c.pipeline.at(Mul::scale) = 2;
  c.pipeline.groups_of(Mul::scale) = 3;
  try {
    c.validate();
    FAIL() << "accepted 3 groups of 2 slices";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.groups.scale"), std::string::npos) << e.what();
  }
  c = rtl_config("minimal");
  c.pipeline.at(Cut::norm_y) = Reg::reg;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lobefx::cosim
