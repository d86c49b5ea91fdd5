// The cost model (core/rtl/cost_model.hpp) on its own: multipliers and their
// widths follow the datapath's shape, tables and registers count what the
// RTL holds. (Against Yosys: test_synth; against Verilator's cycle count:
// test_runtime_verilate.)
#include <gtest/gtest.h>

#include <algorithm>

#include "cost_model.hpp"
#include "datapath_shape.hpp"
#include "named_configs.hpp"
#include "tables.hpp"

namespace lobefx {
namespace {

int count_stage(const UnitCost& c, const std::string& prefix) {
  return static_cast<int>(std::count_if(c.multipliers.begin(), c.multipliers.end(), [&](const Multiplier& m) {
    return m.stage.rfind(prefix, 0) == 0;
  }));
}

const Multiplier& find_stage(const UnitCost& c, const std::string& stage) {
  for (const auto& m : c.multipliers)
    if (m.stage == stage) return m;
  throw std::runtime_error("no multiplier " + stage);
}

TEST(CostModel, MultipliersPerStage) {
  for (const auto& name : rtl_config_names()) {
    const UnitConfig cfg = rtl_config(name);
    const UnitCost c = unit_cost(cfg, cfg.materials.size());
    // Three squares or products, two interpolations, theta2, w, k_max - 1
    // powers, the normalise product.
    const int want = 3 + 2 + 2 + (cfg.k_max - 1) + (cfg.normalise ? 1 : 0);
    EXPECT_EQ(static_cast<int>(c.multipliers.size()), want) << name;
    EXPECT_EQ(count_stage(c, cfg.mode == AngleMode::chord ? "chord square" : "dot product"), 3) << name;
    EXPECT_EQ(count_stage(c, "power p"), cfg.k_max - 1) << name;
  }
  EXPECT_EQ(unit_cost(rtl_config("default"), 5).multipliers.size(), 12u);
  EXPECT_EQ(unit_cost(rtl_config("narrow"), 4).multipliers.size(), 10u);
}

TEST(CostModel, WidthsAreTheShapes) {
  UnitConfig cfg = rtl_config("default");
  for (int cut : {0, 4}) {
    cfg.r_range_bits = cut;
    const DatapathShape S = shape(cfg);
    const UnitCost c = unit_cost(cfg, cfg.materials.size());
    EXPECT_EQ(find_stage(c, "chord square x").a_bits, S.input_bits + 1);
    const Multiplier& th = find_stage(c, "theta2 = q * R");
    EXPECT_EQ(th.a_bits, S.q_bits) << "the range cut leaves q's top bits 0";
    EXPECT_EQ(th.b_bits, S.r_w);
    const Multiplier& ri = find_stage(c, "R interpolation");
    EXPECT_EQ(ri.b_bits, S.rs);
    EXPECT_TRUE(ri.signed_mul);
    EXPECT_EQ(ri.synth_b_bits, S.rs + 1) << "the unsigned fraction gets a sign bit";
    EXPECT_EQ(find_stage(c, "w = s2 * theta2").b_bits, S.t_w);
    EXPECT_EQ(find_stage(c, "C interpolation").b_bits, S.cs);
    EXPECT_EQ(find_stage(c, "normalise coef * y").a_bits, S.coef_w);
    EXPECT_EQ(c.latency_cycles, S.latency);
  }
}

TEST(CostModel, TableBitsAreEntriesTimesWidth) {
  const UnitConfig cfg = rtl_config("default");
  const UnitCost c = unit_cost(cfg, cfg.materials.size());
  const Table r = make_r_table(cfg), ct = make_c_table(cfg);
  EXPECT_EQ(c.r_table_bits, static_cast<long long>(r.entries.size()) * r.fmt.width);
  EXPECT_EQ(c.c_table_bits, static_cast<long long>(ct.entries.size()) * ct.fmt.width);
  EXPECT_EQ(c.r_table_bits, 513 * 29);
  EXPECT_LE(c.r_table_stored_bits, c.r_table_bits);
  EXPECT_LE(c.c_table_stored_bits, c.c_table_bits);
  EXPECT_EQ(c.table_bits(), c.r_table_bits + c.c_table_bits + c.material_bits);
}

TEST(CostModel, OneMaterialIsConstantsNotStorage) {
  UnitConfig one = default_config();
  one.materials = {{300, 3}};
  UnitConfig two = one;
  two.materials.push_back({40, 2});
  const UnitCost c1 = unit_cost(one, 1), c2 = unit_cost(two, 2);
  EXPECT_EQ(c1.material_stored_bits, 0) << "every column of a single word is a constant";
  EXPECT_GT(c2.material_stored_bits, 0);
  EXPECT_LT(c1.register_bits, c2.register_bits) << "constant material fields hold no flip-flops";
  EXPECT_EQ(c1.register_bits_declared, c2.register_bits_declared);
  // A constant s2 spans only its set bits in synthesis.
  EXPECT_LT(find_stage(c1, "w = s2 * theta2").synth_a_bits, find_stage(c1, "w = s2 * theta2").a_bits);
}

TEST(CostModel, PerPixelNAddsItsProducts) {
  UnitConfig cfg = default_config();
  cfg.per_pixel_n = true;
  MaterialSpec m;
  m.n = 512;
  m.n_lo = 8;
  m.k = 2;
  m.per_pixel = true;
  cfg.materials = {m};
  const UnitCost c = unit_cost(cfg, 1);
  EXPECT_EQ(count_stage(c, "per-pixel"), 2);
  // n is the operand a pipeline cuts into slices: b.
  EXPECT_EQ(find_stage(c, "per-pixel s2 = n * s2_slope").b_bits, cfg.n_fmt().width);
  EXPECT_EQ(find_stage(c, "per-pixel s2 = n * s2_slope").a_bits, cfg.s2_slope_fmt().width);
}

TEST(CostModel, CyclesAreEvaluationsPlusLatencyPlusRefusals) {
  const UnitCost c = unit_cost(rtl_config("narrow"), 4);
  EXPECT_EQ(c.cycles_for(1), 1 + c.latency_cycles);
  EXPECT_EQ(c.cycles_for(1000, 17), 1000 + c.latency_cycles + 17);
  EXPECT_EQ(c.initiation_interval, 1);
}

}  // namespace
}  // namespace lobefx
