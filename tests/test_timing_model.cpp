// The delay and area model of a target (timing_model.hpp, area_model.hpp)
// and the pipeline planner: at the natural depth nothing is cut, a plan
// meets its clock in the model with the arithmetic unchanged, the latency
// grows by exactly the registers the plan takes; and against the flow
// (Yosys, OpenSTA on osu018) the model's area is within 10 % and its fmax
// within 15 %, at the natural depth and pipelined, for narrow and minimal
// here and for every named configuration and example plan in the slow
// sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "asic_flow.hpp"
#include "cli/unit_rtl.hpp"
#include "datapath_shape.hpp"
#include "example_scenes.hpp"
#include "named_configs.hpp"
#include "timing_model.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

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

// A clock out of reach pipelines the unit to the fastest clock it meets,
// not to the deepest cut (whose skid buffers cost more than they save): any
// clock past the reach gives a unit as fast (within the search's 0.1 %
// steps), no slower than a unit planned to a clock it meets, and the miss
// names the clock reached.
TEST(TimingModel, AClockOutOfReachPipelinesToTheHighestClockMet) {
  for (const char* n : {"default", "narrow"}) {
    const UnitConfig c = rtl_config(n);
    const PipelinePlan far = plan_pipeline(c, c.materials.size(), osu018(), 2000);
    EXPECT_FALSE(far.met) << n;
    EXPECT_EQ(far.clock_mhz, 2000);
    EXPECT_EQ(far.reachable_mhz, far.estimate.fmax_mhz) << n;
    char reach[64];
    std::snprintf(reach, sizeof reach, "the highest clock the model reaches is %.1f MHz", far.reachable_mhz);
    EXPECT_NE(far.miss.find(reach), std::string::npos) << far.miss;
    const PipelinePlan near = plan_pipeline(c, c.materials.size(), osu018(), far.reachable_mhz * 1.05);
    EXPECT_FALSE(near.met) << n;
    EXPECT_NEAR(near.estimate.fmax_mhz, far.estimate.fmax_mhz, 2e-3 * far.estimate.fmax_mhz) << n;
    for (double f : {0.5, 0.8, 0.95}) {
      const PipelinePlan met = plan_pipeline(c, c.materials.size(), osu018(), f * far.reachable_mhz);
      EXPECT_TRUE(met.met) << n << " " << f << ": " << met.miss;
      EXPECT_EQ(met.reachable_mhz, met.clock_mhz);
      EXPECT_GE(far.estimate.fmax_mhz, met.estimate.fmax_mhz) << n << " " << f;
    }
  }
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

TEST(AreaModel, TheStagesSumToTheUnitAndTheKinds) {
  for (const auto& n : rtl_config_names()) {
    const UnitConfig c = rtl_config(n);
    const TimingEstimate e = estimate_timing(c, c.materials.size(), osu018());
    double stages = 0;
    long long bits = 0;
    for (const auto& s : e.stages) {
      EXPECT_GT(s.area_um2, 0) << n << " " << s.name;
      EXPECT_EQ(stage_info(s.area.stage).name, s.name) << n;
      stages += s.area_um2;
      bits += s.area.register_bits;
    }
    EXPECT_NEAR(stages, e.area_um2, 1e-6 * e.area_um2) << n;
    EXPECT_NEAR(e.multiplier_area_um2 + e.table_area_um2 + e.adder_area_um2 + e.register_area_um2, e.area_um2,
                1e-6 * e.area_um2)
        << n;
    // The per-stage mapping keeps at least the bits the cost model counts (a flat one's).
    EXPECT_GE(bits, unit_cost(c, c.materials.size()).register_bits) << n;
  }
}

// The iCE40's SB_MAC16 as Yosys's mul2dsp cuts a product: 16 x 16 bits one,
// wider in 16-bit pieces, a piece under 11 product bits (or with an operand
// under 2 bits) in logic.
TEST(AreaModel, Ice40DspsAsMul2dspCutsTheProduct) {
  struct Case {
    int a, b;
    long long mac16;
    double soft;
  };
  for (const Case& c : {Case{16, 16, 1, 0}, Case{18, 18, 3, 4}, Case{30, 28, 4, 0}, Case{5, 5, 0, 25},
                        Case{25, 9, 2, 0}, Case{1, 20, 0, 20}, Case{21, 21, 3, 25}, Case{6, 5, 1, 0}}) {
    Ice40Logic l;
    EXPECT_EQ(ice40_mac16(c.a, c.b, l), c.mac16) << c.a << "x" << c.b;
    EXPECT_EQ(l.soft_bits, c.soft) << c.a << "x" << c.b;
  }
}

// On the iCE40 area is LUTs and DSPs: the model's against synth_ice40 -dsp
// of the units in sim/synth/calibration/ice40_units.csv, SB_MAC16 within 2
// (Yosys packs an adder or two more into some), SB_LUT4 within 20 %.
TEST(AreaModel, Ice40ResourcesNearSynthIce40) {
  std::ifstream in(std::string(LOBEFX_SCENE_DIR) + "/../synth/calibration/ice40_units.csv");
  ASSERT_TRUE(in);
  std::string line;
  int units = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("unit,", 0) == 0) continue;
    std::istringstream ss(line);
    std::string unit, f;
    std::getline(ss, unit, ',');
    std::vector<double> v;
    while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 4u) << line;
    const bool config = unit.rfind("config:", 0) == 0;
    const std::string name = unit.substr(unit.find(':') + 1);
    const std::string scene = config || name == "builtin" ? "" : std::string(LOBEFX_SCENE_DIR) + "/" + name;
    const cli::ChosenUnit u = cli::choose_unit(scene, config ? name : "", {0, "ice40-up5k"});
    ASSERT_TRUE(u.timing.ice40) << unit;
    const Ice40Resources& r = *u.timing.ice40;
    EXPECT_NEAR(static_cast<double>(r.mac16), v[3], 2) << unit;
    EXPECT_NEAR(r.lut4, v[0], 0.2 * v[0]) << unit;
    EXPECT_EQ(u.timing.area_um2, 0) << unit;
    std::printf("%-20s LUT4 %6.0f (synth %6.0f, %+5.1f %%)  SB_MAC16 %3lld (synth %3.0f)\n", unit.c_str(), r.lut4, v[0],
                100 * (r.lut4 - v[0]) / v[0], r.mac16, v[3]);
    ++units;
  }
  EXPECT_GE(units, 5);
}

// One unit through the flow: the model's area within 10 % of Yosys's, its
// fmax within 15 % of STA's.
struct FlowCase {
  std::string name, scene, config;
  double clock_mhz = 0;  // 0: the natural depth
};
void PrintTo(const FlowCase& c, std::ostream* os) { *os << c.name; }

void expect_model_near_flow(const FlowCase& c) {
  const cli::ChosenUnit u = cli::choose_unit(c.scene, c.config, {c.clock_mhz, "asic-osu018"});
  const fs::path dir = fs::temp_directory_path() / ("lobefx_test_timing_" + c.name);
  fs::remove_all(dir);
  cli::write_rtl_dir(u, dir.string());
  const synth::AsicReport r = synth::synthesise_asic(dir.string(), (dir / "synth").string(), "asic-osu018");
  const TimingEstimate& e = u.timing;
  ASSERT_EQ(e.target, "asic-osu018");
  const double area = (e.area_um2 - r.area_um2) / r.area_um2, fmax = (e.fmax_mhz - r.fmax_mhz) / r.fmax_mhz;
  EXPECT_LE(std::abs(area), 0.10) << c.name << ": model " << e.area_um2 << " um2, flow " << r.area_um2;
  EXPECT_LE(std::abs(fmax), 0.15) << c.name << ": model " << e.fmax_mhz << " MHz, flow " << r.fmax_mhz;
  long long bits = 0;
  for (const auto& s : e.stages) bits += s.area.register_bits;
  // The flip-flops are printed, not checked: pipelined, the model still
  // counts more than the mapping keeps (minimal at 200 MHz: 1504 against 1359).
  std::printf("%-28s area %+6.1f %% (model %.0f, flow %.0f um2)  fmax %+6.1f %% (model %.1f, flow %.1f MHz)  "
              "flip-flops %lld / %lld\n",
              c.name.c_str(), 100 * area, e.area_um2, r.area_um2, 100 * fmax, e.fmax_mhz, r.fmax_mhz, bits,
              r.registers);
}

class ModelAgainstFlow : public ::testing::TestWithParam<FlowCase> {};
TEST_P(ModelAgainstFlow, AreaWithin10FmaxWithin15Percent) { expect_model_near_flow(GetParam()); }

std::vector<FlowCase> with_clocks(const std::string& name, const std::string& scene, const std::string& config) {
  std::vector<FlowCase> v = {{name + "_natural", scene, config, 0}};
  for (double f : {150.0, 200.0}) v.push_back({name + "_" + std::to_string(static_cast<int>(f)) + "MHz", scene, config, f});
  return v;
}

std::vector<FlowCase> small_units() {
  std::vector<FlowCase> v = with_clocks("narrow", "", "narrow");
  for (const auto& c : with_clocks("minimal", "", "minimal")) v.push_back(c);
  return v;
}

// Every named configuration and example plan (the built-in scene's too)
// but the two above, at the natural depth, and the built-in scene's plan
// pipelined to 200 MHz as well: narrow and minimal above are the pipelined
// cases, and every mapping here costs a minute or more (the default unit's
// several; PipelineSta.DefaultMeets250MHz maps it pipelined).
std::vector<FlowCase> every_unit() {
  std::vector<FlowCase> v;
  for (const auto& n : rtl_config_names())
    if (n != "narrow" && n != "minimal") v.push_back({"config_" + n + "_natural", "", n, 0});
  v.push_back({"builtin_scene_natural", "", "", 0});
  v.push_back({"builtin_scene_200MHz", "", "", 200});
  for (const auto& p : testing_files::example_scene_files())
    v.push_back({testing_files::scene_test_name(p) + "_natural", p.string(), "", 0});
  return v;
}

std::string case_name(const ::testing::TestParamInfo<FlowCase>& i) { return i.param.name; }
INSTANTIATE_TEST_SUITE_P(Small, ModelAgainstFlow, ::testing::ValuesIn(small_units()), case_name);
INSTANTIATE_TEST_SUITE_P(EveryUnit, ModelAgainstFlow, ::testing::ValuesIn(every_unit()), case_name);

}  // namespace
}  // namespace lobefx
