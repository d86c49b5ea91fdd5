// The lut unit's RTL (hdl/lobefx_stage_lut.sv selected in lobefx_top.sv)
// verilated at run time and co-simulated bit for bit against the model:
// directed corners (x = 0, t <= 0, the ends of the table's intervals, the
// range cut), random vectors with stalls and gaps, every cut of its stage
// with a sliced interpolation, the scene's plan; the latency the cost model
// states.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "cli/unit_rtl.hpp"
#include "cosim.hpp"
#include "cosim_run_check.hpp"
#include "cost_model.hpp"
#include "plan.hpp"
#include "runtime_verilate.hpp"
#include "synth_report.hpp"
#include "timing_model.hpp"

namespace lobefx::cosim {
namespace {

UnitConfig lut_unit() {
  UnitConfig c = default_config();
  c.lobe = Lobe::lut;
  c.k_max = 1;
  c.r_addr_bits = 8;
  c.r_frac = 20;
  c.materials = {{2, 1}, {20, 1}, {300, 1}, {50, 1, false}};
  return c;
}

void expect_bit_exact(const UnitConfig& cfg, const std::string& what) {
  const auto model = std::make_shared<const UnitModel>(cfg);
  const auto unit = verilate_unit(model);
  const auto vs = directed_vectors(*model);
  bool one = false, zero = false, edge = false, hi = cfg.r_range_bits == 0;
  for (const auto& v : vs) {
    const StageTrace t = model->trace(v.in, v.material, v.n);
    one |= t.y == (std::int64_t{1} << cfg.y_frac);
    zero |= t.t_le0;
    edge |= t.f_r == 0 && t.i_r > 0 && !t.t_le0;  // a table entry read exactly
    hi |= t.q_hi && !t.t_le0;
  }
  EXPECT_TRUE(one && zero && edge && hi) << what << ": the corners reach y = 1, t <= 0, an interval's end and q_hi";
  testing_cosim::expect_runs_bit_exact(*unit->make_harness(), *model, vs, what);
}

TEST(LutCosim, DefaultWidthsChord) { expect_bit_exact(lut_unit(), "lut chord"); }

TEST(LutCosim, DotModeTruncatingEntriesAtYWithASkidAtTheLutStage) {
  UnitConfig c = lut_unit();
  c.mode = AngleMode::dot;
  c.rounding = fx::Rounding::truncate;
  c.r_frac = c.y_frac;  // no second rounding
  c.pipeline.at(PipeStage::angle) = Reg::skid;
  expect_bit_exact(c, "lut dot, truncate, lut.out skid");
}

TEST(LutCosim, EveryCutOfTheLutStageARangeCutAndNoNormalise) {
  UnitConfig c = lut_unit();
  c.r_range_bits = 2;  // q < 0.5: n >= 50 reaches no further
  c.materials = {{50, 1}, {300, 1}, {1000, 1}};
  c.normalise = false;
  for (Cut x : {Cut::angle_tables, Cut::angle_diff, Cut::angle_ipartial, Cut::angle_isum, Cut::angle_r})
    c.pipeline.at(x) = Reg::reg;
  c.pipeline.at(Cut::angle_diff) = Reg::skid;
  c.pipeline.at(Mul::angle_interp) = 3;
  c.pipeline.groups_of(Mul::angle_interp) = 2;
  c.pipeline.at(Cut::q_full) = Reg::reg;
  expect_bit_exact(c, "lut, every cut, RE = 2, no normalise");
}

TEST(LutCosim, TheLutScenePlan) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/lut.toml"), {300, 1});
  ASSERT_TRUE(p.cfg.table_lobe());
  expect_bit_exact(p.cfg, "lut.toml's plan");
}

// The scene's plan pipelined to a clock (the planner cuts the lut stage as
// the angle stage's table read and interpolation): bit for bit, latency as
// the cost model states.
TEST(LutCosim, TheLutScenePlanAt250MHz) {
  Scene s = load_scene(std::string(LOBEFX_SCENE_DIR) + "/lut.toml");
  s.clock_mhz = 250;
  const Plan p = derive_plan(s, {300, 1});
  ASSERT_TRUE(p.cfg.table_lobe());
  ASSERT_TRUE(p.pipeline.has_value());
  EXPECT_FALSE(p.cfg.pipeline.natural());
  EXPECT_GT(shape(p.cfg).latency, 3);
  EXPECT_TRUE(p.pipeline->met) << "the delay model's plan meets 250 MHz";
  expect_bit_exact(p.cfg, "lut.toml's plan at 250 MHz");
}

// Every cut of the lut stage taken, its interpolation in three slices summed
// in two groups: the cost model's register bits are the flip-flops Yosys
// keeps (constant and unread bits go), and at the natural depth too.
TEST(LutRtl, CutRegistersMatchYosys) {
  for (bool cuts : {false, true}) {
    cli::ChosenUnit u;
    u.name = "lut";
    u.cfg = lut_unit();
    u.cfg.r_addr_bits = 6;
    u.cfg.materials = {{20, 1}, {300, 1}, {50, 1, false}};
    u.materials = u.cfg.materials.size();
    if (cuts) {
      PipelineConfig& p = u.cfg.pipeline;
      for (Cut x : {Cut::q_operands, Cut::q_partial, Cut::q_sum, Cut::q_products, Cut::q_full, Cut::angle_tables,
                    Cut::angle_diff, Cut::angle_ipartial, Cut::angle_isum, Cut::angle_r, Cut::norm_y,
                    Cut::norm_partial, Cut::norm_sum})
        p.at(x) = Reg::reg;
      p.at(Mul::angle_interp) = 3;
      p.groups_of(Mul::angle_interp) = 2;
      p.at(Mul::norm) = 2;
    }
    u.cfg.validate();
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("lobefx_lut_regs_" + std::to_string(cuts) + "_" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(dir);
    cli::write_rtl_dir(u, dir);
    synth::SynthOptions opt;
    opt.ice40 = false;
    const synth::SynthReport r = synth::synthesise(dir, dir + "/synth", opt);
    const UnitCost c = unit_cost(u.cfg, u.materials);
    EXPECT_EQ(c.register_bits, r.coarse.register_bits) << (cuts ? "every cut" : "natural depth");
    EXPECT_LE(c.register_bits, c.register_bits_declared);
    EXPECT_EQ(c.latency_cycles, shape(u.cfg).latency);
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }
}

// The cost model names the lut unit's multipliers (stage 1's, the table's
// interpolation, normalise: no q * r, scale, cos or power) and its table bits.
TEST(LutCost, MultipliersTableBitsAndStages) {
  const UnitConfig c = lut_unit();
  const UnitCost k = unit_cost(c, c.materials.size());
  int interp = 0;
  for (const Multiplier& m : k.multipliers) {
    EXPECT_TRUE(m.mul == Mul::q_square || m.mul == Mul::angle_interp || m.mul == Mul::norm) << m.stage;
    interp += m.mul == Mul::angle_interp;
  }
  EXPECT_EQ(interp, 1);
  EXPECT_EQ(k.multipliers.size(), 5u);  // 3 squares, the interpolation, coef * y
  EXPECT_EQ(k.r_table_bits, static_cast<long long>(c.materials.size()) * ((1 << c.r_addr_bits) + 1) * (c.r_frac + 1));
  EXPECT_EQ(k.c_table_bits, 0);
  EXPECT_EQ(k.latency_cycles, 3);
  const TimingEstimate e = estimate_timing(c, c.materials.size(), target_model("asic-osu018"));
  std::vector<std::string> names;
  for (const auto& s : e.stages) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"q", "angle", "norm"}));
  EXPECT_GT(e.area_um2, 0);
  EXPECT_GT(e.table_area_um2, 0);
  // A plan to a clock cuts only where the lut unit has cuts (validate() holds).
  UnitConfig p = c;
  p.pipeline = plan_pipeline(c, c.materials.size(), target_model("asic-osu018"), 400).pipeline;
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace lobefx::cosim
