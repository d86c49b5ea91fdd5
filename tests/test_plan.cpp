// Plans derived from scenes: what is left out, K_MAX, ranges, and widths that
// meet the accuracy target, re-checked by the model's own error analysis on
// fresh samples.
#include <gtest/gtest.h>

#include <algorithm>

#include "models.hpp"
#include "quant_error.hpp"
#include "plan.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

const std::string kDir = LOBEFX_SCENE_DIR;
const PlanOptions kOpt{1000, 1};

const StageDecision& stage(const Plan& p, const std::string& name) {
  auto it = std::find_if(p.stages.begin(), p.stages.end(),
                         [&](const StageDecision& s) { return s.stage.rfind(name, 0) == 0; });
  if (it == p.stages.end()) throw std::runtime_error("no stage " + name);
  return *it;
}

// The chosen widths meet the target on samples neither the search nor its
// confirmation saw (as many as the confirmation used, another seed).
void expect_meets_target(const Plan& p) {
  const UnitModel model(p.cfg);
  for (const auto& m : p.materials) {
    const QuantStats s = analyse(model, m.n, m.k, kConfirmFactor * kOpt.samples, 12345, m.normalise);
    EXPECT_LE(s.datapath_max_ulp, p.scene.accuracy_ulps) << m.name;
    if (!p.scene.input_bits) {
      EXPECT_LE(s.e2e_max_ulp, 2 * p.scene.accuracy_ulps) << m.name;
    }
  }
}

TEST(Plan, BuiltInScene) {
  const Plan p = derive_plan(default_scene(), kOpt);
  ASSERT_EQ(p.materials.size(), 2u);
  EXPECT_EQ(p.materials[1].name, "satin");
  EXPECT_TRUE(p.materials[1].k_auto);
  // k = "auto": the smallest k whose F_mod epicenter delta is within budget.
  const int k = p.materials[1].k;
  EXPECT_LE(max_epicenter_delta(40, k, kModA).delta, 0.02);
  for (int j = 1; j < k; ++j) EXPECT_GT(max_epicenter_delta(40, j, kModA).delta, 0.02);
  EXPECT_EQ(p.cfg.k_max, std::max(3, k));
  EXPECT_TRUE(stage(p, "normalise").kept);
  EXPECT_TRUE(stage(p, "material table").kept);
  EXPECT_EQ(p.cfg.y_frac, 16);
  expect_meets_target(p);
}

TEST(Plan, GlossyHasNoMaterialTable) {
  const Plan p = derive_plan(load_scene(kDir + "/glossy.toml"), kOpt);
  EXPECT_FALSE(stage(p, "material table").kept);
  EXPECT_EQ(p.cfg.k_max, 3);
  EXPECT_EQ(p.cost.material_bits, p.cfg.k_bits() + p.cfg.s2_fmt().width + p.cfg.coef_fmt().width);
  // The largest q any material reaches is the chord of its cutoff.
  const double g = gran(300, 3);
  EXPECT_NEAR(p.q_max, 4 * std::sin(g / 2) * std::sin(g / 2), 1e-15);
  expect_meets_target(p);
}

TEST(Plan, MixedSceneKMaxAndAuto) {
  const Plan p = derive_plan(load_scene(kDir + "/mixed.toml"), kOpt);
  ASSERT_EQ(p.materials.size(), 4u);
  EXPECT_EQ(p.cfg.k_max, 4);
  EXPECT_EQ(p.cfg.y_frac, 14);
  EXPECT_TRUE(p.materials[2].k_auto);
  EXPECT_TRUE(stage(p, "normalise").kept);
  // q_max comes from the widest lobe: the rubber, n = 8, k = 1.
  EXPECT_EQ(p.q_max, p.materials[0].q_max);
  expect_meets_target(p);
}

// A material with normalise = false in a unit that keeps the stage: its coef
// is exactly 1, so out is y itself; the others are scaled by their coef.
TEST(Plan, MaterialWithoutNormalisationPassesThrough) {
  const Plan p = derive_plan(load_scene(kDir + "/mixed.toml"), kOpt);
  ASSERT_EQ(p.materials[3].name, "chrome-trim");
  ASSERT_FALSE(p.materials[3].normalise);
  ASSERT_TRUE(p.cfg.normalise);
  const UnitModel model(p.cfg);
  EXPECT_EQ(model.materials()[3].coef, std::int64_t{1} << p.cfg.coef_frac);
  EXPECT_GT(model.materials()[2].coef, std::int64_t{1} << p.cfg.coef_frac);  // lacquer: coef > 1
  const int shift = p.cfg.out_frac - p.cfg.y_frac;
  ASSERT_GE(shift, 0);
  int lit = 0;
  for (const auto& v : lobe_samples(2000, 4, 500, 3)) {
    const UnitOutput o = model.eval(model.quantize(v.N, v.H), 3);
    EXPECT_EQ(o.out, o.y << shift);
    lit += o.y > 0;
  }
  EXPECT_GT(lit, 100);  // the check saw the lobe, not just zeros
  // Its normalise error is measured against y (coef 1), not coef(n, k) y.
  EXPECT_EQ(p.stats[3].norm_max_rel, 0);
  EXPECT_NE(stage(p, "normalise").why.find("coef = 1"), std::string::npos);
}

TEST(Plan, ExtremeNeedsWideInputs) {
  const Plan ext = derive_plan(load_scene(kDir + "/extreme.toml"), kOpt);
  const Plan glossy = derive_plan(load_scene(kDir + "/glossy.toml"), kOpt);
  // DESIGN.md: the input width a given accuracy needs grows with log2(sqrt(n/k)).
  EXPECT_GT(ext.cfg.input_bits, glossy.cfg.input_bits);
  EXPECT_EQ(ext.cfg.k_max, 2);
  expect_meets_target(ext);
}

TEST(Plan, LeavesOutPowerAndNormalise) {
  const Plan p = derive_plan(parse_scene(R"(
[unit]
output_bits = 12
[[material]]
name = "matte"
n = 20
k = 1
normalise = false
[[material]]
name = "semi"
n = 50
k = 1
normalise = false
)"),
                             kOpt);
  EXPECT_EQ(p.cfg.k_max, 1);
  EXPECT_FALSE(stage(p, "power").kept);
  EXPECT_FALSE(stage(p, "normalise").kept);
  EXPECT_FALSE(p.cfg.normalise);
  EXPECT_EQ(p.cost.latency_cycles, 4 + 1);  // four stages, one power register, no normalise
  EXPECT_EQ(p.cost.multipliers.size(), 3u + 4u);  // 3 squares, 2 interpolations, q*R, s2*theta2
  UnitConfig def = default_config();
  EXPECT_LT(p.cost.multipliers.size(), unit_cost(def, def.materials.size()).multipliers.size());
  expect_meets_target(p);
}

TEST(Plan, FixedInputBitsAreKept) {
  const Plan p = derive_plan(parse_scene(R"(
[unit]
input_bits = 16
[[material]]
name = "m"
n = 100
k = 2
)"),
                             kOpt);
  EXPECT_EQ(p.cfg.input_bits, 16);
  for (const auto& t : p.trials) EXPECT_EQ(t.input_bits, 16);
}

TEST(Plan, Errors) {
  EXPECT_THROW(derive_plan(load_scene(kDir + "/glossmap.toml"), kOpt), PlanError);
  try {
    derive_plan(parse_scene("[[material]]\nname = \"m\"\nn = 3\nk = \"auto\"\nmax_delta = 1e-6\n"),
                kOpt);
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("no k in 1..15 meets max_delta"), std::string::npos);
  }
  try {  // 0.95 n < k: the unit needs s2 >= 1 so that t <= 0 always gives 0
    derive_plan(parse_scene("[[material]]\nname = \"m\"\nn = 2.05\nk = 2\n"), kOpt);
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("has 0.95 n < k; allowed: n >= k / 0.95"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lobefx
