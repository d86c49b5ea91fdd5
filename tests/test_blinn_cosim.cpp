// The Blinn unit's RTL (hdl/lobefx_stage_exp.sv selected in lobefx_top.sv)
// verilated at run time and co-simulated bit for bit against the model:
// directed corners (the zero cut, every step of the shift, t <= 0, the range
// cut), random vectors with stalls and gaps, per-pixel n at its range ends and
// the n input's extreme codes; the exp stage cut to a clock (every cut, and
// the planner's for the Blinn scene on osu018 and the iCE40); the latency
// the cost model states.
#include <gtest/gtest.h>

#include "cosim.hpp"
#include "cosim_run_check.hpp"
#include "cost_model.hpp"
#include "plan.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim {
namespace {

UnitConfig blinn_unit() {
  UnitConfig c = default_config();
  c.lobe = Lobe::blinn;
  c.k_max = 1;
  c.materials = {{2, 1}, {20, 1}, {1000, 1}, {10000, 1}, {50, 1, false}};
  return c;
}

void expect_bit_exact(const UnitConfig& cfg, const std::string& what) {
  const auto model = std::make_shared<const UnitModel>(cfg);
  const auto unit = verilate_unit(model);
  const auto vs = directed_vectors(*model);
  bool cut = false, one = false, steps = false;
  for (const auto& v : vs) {
    const StageTrace t = model->trace(v.in, v.material, v.n);
    cut |= t.cut && !t.t_le0;
    one |= t.y == (std::int64_t{1} << cfg.y_frac);
    steps |= t.e == cfg.y_frac + 1 && !t.cut;  // the last step of the shift
  }
  EXPECT_TRUE(cut && one && steps) << what << ": the corners reach the cut, y = 1 and e = y_frac + 1";
  testing_cosim::expect_runs_bit_exact(*unit->make_harness(), *model, vs, what);
}

TEST(BlinnCosim, DefaultWidthsChord) { expect_bit_exact(blinn_unit(), "blinn chord"); }

TEST(BlinnCosim, DotModeTruncatingWithASkidAtTheExpStage) {
  UnitConfig c = blinn_unit();
  c.mode = AngleMode::dot;
  c.rounding = fx::Rounding::truncate;
  c.pipeline.at(PipeStage::cos) = Reg::skid;
  expect_bit_exact(c, "blinn dot, truncate, exp.out skid");
}

TEST(BlinnCosim, PerPixelNAtItsRangeEnds) {
  UnitConfig c = blinn_unit();
  c.per_pixel_n = true;
  c.n_int_bits = 14;
  c.materials = {{10000, 1, true, true, 2}, {300, 1}, {40, 1, false, true, 3}};
  expect_bit_exact(c, "blinn per-pixel n");
}

TEST(BlinnCosim, TheBlinnScenePlan) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/blinn.toml"), {300, 1});
  ASSERT_TRUE(p.cfg.exp_stage());
  expect_bit_exact(p.cfg, "blinn.toml's plan");
}

// The Blinn scene planned for a clock on a target: the planner cuts the exp
// stage as it cuts the cos stage (the same interpolation, then the shift).
Plan scene_plan_for(const std::string& target, double mhz) {
  Scene s = load_scene(std::string(LOBEFX_SCENE_DIR) + "/blinn.toml");
  s.clock_mhz = mhz;
  s.target = target;
  s.target_given = true;
  Plan p = derive_plan(s, {300, 1});
  EXPECT_TRUE(p.pipeline.has_value()) << target << " " << mhz;
  return p;
}
UnitConfig scene_planned_for(const std::string& target, double mhz) {
  const Plan p = scene_plan_for(target, mhz);
  EXPECT_TRUE(p.pipeline && p.pipeline->met) << target << " " << mhz << ": " << (p.pipeline ? p.pipeline->miss : "");
  return p.cfg;
}

int exp_cuts(const UnitConfig& c) {
  int n = 0;
  for (Cut x : {Cut::cos_tables, Cut::cos_diff, Cut::cos_ipartial, Cut::cos_isum, Cut::cos_interp})
    n += c.pipeline.at(x) != Reg::none;
  return n;
}

TEST(BlinnCosim, ScenePlannedFor150And250MHzOnOsu018) {
  const UnitConfig natural = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/blinn.toml"), {300, 1}).cfg;
  const UnitConfig c150 = scene_planned_for("asic-osu018", 150), c250 = scene_planned_for("asic-osu018", 250);
  EXPECT_GT(shape(c150).latency, shape(natural).latency);
  EXPECT_GT(shape(c250).latency, shape(c150).latency);
  EXPECT_GT(exp_cuts(c250), 0) << "250 MHz cuts the exp stage";
  expect_bit_exact(c150, "blinn.toml at 150 MHz");
  expect_bit_exact(c250, "blinn.toml at 250 MHz");
}

// On the iCE40 at 50 MHz the Blinn scene does not plan: its products are
// past an SB_MAC16's 16 x 16 bits and the iCE40 keeps multipliers whole, so
// the plan names its worst miss (the scale stage's n * L, 29 x 24 bits); the
// RTL it cuts still co-simulates bit for bit.
TEST(BlinnCosim, ScenePlannedForIce40At50MHzNamesItsMiss) {
  const Plan p = scene_plan_for("ice40-up5k", 50);
  ASSERT_TRUE(p.pipeline.has_value());
  EXPECT_FALSE(p.pipeline->met);
  EXPECT_NE(p.pipeline->miss.find("scale needs"), std::string::npos) << p.pipeline->miss;
  // block_regs: the register after the 2^-f table's reads and the product's.
  EXPECT_EQ(p.cfg.pipeline.at(Cut::cos_tables), Reg::reg);
  EXPECT_EQ(p.cfg.pipeline.at(Cut::cos_ipartial), Reg::reg);
  expect_bit_exact(p.cfg, "blinn.toml, ice40-up5k at 50 MHz");
}

// Every cut of the exp stage, skid buffers among them, the interpolation in
// three slices summed in two groups.
TEST(BlinnCosim, EveryExpCutInSlicesAndGroupsWithSkidBuffers) {
  UnitConfig c = blinn_unit();
  c.pipeline.at(Cut::cos_tables) = Reg::skid;
  c.pipeline.at(Cut::cos_diff) = Reg::reg;
  c.pipeline.at(Cut::cos_ipartial) = Reg::reg;
  c.pipeline.at(Cut::cos_isum) = Reg::skid;
  c.pipeline.at(Cut::cos_interp) = Reg::reg;
  c.pipeline.at(Mul::cos_interp) = 3;
  c.pipeline.groups_of(Mul::cos_interp) = 2;
  c.validate();
  EXPECT_EQ(exp_cuts(c), 5);
  expect_bit_exact(c, "blinn, every exp cut");
}

}  // namespace
}  // namespace lobefx::cosim
