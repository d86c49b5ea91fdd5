// Plans derived from scenes: what is left out, K_MAX, ranges, and widths that
// meet the accuracy target, re-checked by the model's own error analysis on
// fresh samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cost_model.hpp"
#include "example_scenes.hpp"
#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "quant_error.hpp"
#include "plan.hpp"
#include "scale_fit.hpp"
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
    const QuantStats s = analyse(model, m.spec(), kConfirmFactor * kOpt.samples, 12345);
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

// The R table's range is cut to the largest q any material reaches: a unit
// with the cut gives the very bits of the same unit with a full-range table
// of the same step (2^r_range_bits times the entries), on lobe samples and on
// vectors at any angle; past the range the flag q_hi forces 0.
TEST(Plan, RTableRangeCutLosesNothing) {
  for (const char* scene : {"glossy", "mixed"}) {
    const Plan p = derive_plan(load_scene(kDir + "/" + scene + ".toml"), kOpt);
    const int e = p.cfg.r_range_bits;
    ASSERT_GT(e, 0) << scene;
    EXPECT_GE(std::ldexp(1.0, 1 - e), p.q_max) << scene;       // covers every lobe
    EXPECT_LT(std::ldexp(1.0, -e), 1.05 * p.q_max) << scene;   // and is the tightest such cut
    const UnitModel cut(p.cfg);
    UnitConfig full_cfg = p.cfg;
    full_cfg.r_range_bits = 0;
    full_cfg.r_addr_bits += e;
    const UnitModel full(full_cfg);
    EXPECT_EQ(cut.r_table().entries.size(), (std::size_t{1} << p.cfg.r_addr_bits) + 1);
    for (std::size_t i = 0; i < cut.r_table().entries.size(); ++i)
      ASSERT_EQ(cut.r_table().entries[i], full.r_table().entries[i]) << scene << " entry " << i;
    std::uint64_t s = 99, hi = 0;
    auto u = [&s] {  // splitmix64 in [-1, 1)
      s += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = s;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1;
    };
    for (std::uint32_t mi = 0; mi < p.materials.size(); ++mi) {
      std::vector<InputCodes> codes;
      for (const auto& v : lobe_samples(p.materials[mi].n, p.materials[mi].k, 2000, 5))
        codes.push_back(cut.quantize(v.N, v.H));
      for (int i = 0; i < 2000; ++i) {
        const Vec3 a{u(), u(), u()}, b{u(), u(), u()};
        const Vec3 N = (1 / norm(a)) * a, H = (1 / norm(b)) * b;
        codes.push_back(cut.quantize(N, H));
      }
      for (const auto& c : codes) {
        const UnitOutput a = cut.eval(c, mi), b = full.eval(c, mi);
        ASSERT_EQ(a.y, b.y) << scene << " material " << mi;
        ASSERT_EQ(a.out, b.out) << scene << " material " << mi;
        const StageTrace t = cut.trace(c, mi);
        if (t.q_hi) {
          ++hi;
          EXPECT_EQ(t.y, 0);
        }
      }
    }
    EXPECT_GT(hi, 1000u) << scene;  // the random angles did go past the range
  }
}

// A gloss map: n arrives per pixel; s2 and coef are computed in the unit
// (one multiply each, plus coef's offset) and the widths meet the target
// across the whole n range; the fitted coef line is within its error.
TEST(Plan, GlossMapComputesS2AndCoefPerPixel) {
  const Plan p = derive_plan(load_scene(kDir + "/glossmap.toml"), kOpt);
  ASSERT_EQ(p.materials.size(), 1u);
  const PlannedMaterial& m = p.materials[0];
  EXPECT_TRUE(m.per_pixel);
  EXPECT_EQ(m.n_lo, 8);
  EXPECT_EQ(m.n, 512);
  EXPECT_TRUE(stage(p, "per-pixel").kept);
  EXPECT_TRUE(p.cfg.per_pixel_n);
  EXPECT_EQ(p.cfg.n_int_bits, 10);                  // n up to 512 as an integer
  EXPECT_EQ(p.q_max, m.q_max);
  EXPECT_NEAR(m.q_max, 4 * std::pow(std::sin(gran(8, 2) / 2), 2), 1e-12);  // the widest lobe: n_lo
  EXPECT_GT(m.fit_max_rel, 0);
  EXPECT_LT(m.fit_max_rel, 0.01);
  // Two more multipliers than the same unit with a fixed n.
  UnitConfig fixed = p.cfg;
  fixed.per_pixel_n = false;
  fixed.materials = {{512, 2}};
  EXPECT_EQ(p.cost.multipliers.size(), unit_cost(fixed, 1).multipliers.size() + 2);
  expect_meets_target(p);

  const UnitModel model(p.cfg);
  const MaterialConsts& mc = model.materials()[0];
  ASSERT_TRUE(mc.per_pixel);
  for (int n = 8; n <= 512; ++n) {
    const MaterialConsts px = model.pixel_consts(mc, model.quantize_n(n));
    // s2: within an ulp (and a half for the slope's rounding) of 0.95 n / k.
    EXPECT_NEAR(fx::to_double(px.s2, p.cfg.s2_frac), 0.95 * n / 2, 1.5 * std::ldexp(1.0, -p.cfg.s2_frac)) << n;
    // coef: the fitted line, so within the fit's error (and a few ulps).
    const double c = coef(n, 2);
    EXPECT_LE(std::abs(fx::to_double(px.coef, p.cfg.coef_frac) / c - 1),
              m.fit_max_rel + 4 * std::ldexp(1.0, -p.cfg.coef_frac) / c)
        << n;
  }
  // The sample's n drives the lobe: the same vectors, narrower at larger n.
  const auto pairs = lobe_samples(8, 2, 200, 4);
  int narrower = 0;
  for (const auto& v : pairs) {
    const InputCodes c = model.quantize(v.N, v.H);
    narrower += model.eval(c, 0, model.quantize_n(8)).y > model.eval(c, 0, model.quantize_n(512)).y;
  }
  EXPECT_GT(narrower, 100);
  EXPECT_THROW(model.eval(model.quantize({0, 0, 1}, {0, 0, 1}), 0, 1 << 10), DomainError);  // n code past the input
}

// A per-pixel material without normalisation beside one with it: its coef
// is 1 for every n (out = y), its s2 still follows n.
TEST(Plan, PerPixelMaterialWithoutNormalisation) {
  const Plan p = derive_plan(parse_scene(R"(
[unit]
output_bits = 12
[[material]]
name = "map"
n = { per_pixel = [8, 512] }
k = 2
normalise = false
[[material]]
name = "fixed"
n = 100
k = 2
normalise = true
)"),
                             kOpt);
  ASSERT_TRUE(p.cfg.per_pixel_n);
  ASSERT_TRUE(p.cfg.normalise);
  expect_meets_target(p);
  const UnitModel model(p.cfg);
  const int shift = p.cfg.out_frac - p.cfg.y_frac;
  ASSERT_GE(shift, 0);
  for (int n : {8, 100, 512}) {
    const MaterialConsts px = model.pixel_consts(model.materials()[0], model.quantize_n(n));
    EXPECT_EQ(px.coef, std::int64_t{1} << p.cfg.coef_frac) << n;
    EXPECT_NEAR(fx::to_double(px.s2, p.cfg.s2_frac), 0.95 * n / 2, std::ldexp(1.0, 2 - p.cfg.s2_frac)) << n;
    for (const auto& v : lobe_samples(n, 2, 100, 8)) {
      const UnitOutput o = model.eval(model.quantize(v.N, v.H), 0, model.quantize_n(n));
      EXPECT_EQ(o.out, o.y << shift);
    }
  }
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

// input_bits = 8 in dot mode for n = 1e6: the end-to-end error is the whole
// output range. The plan says so, with the cause and the narrowest input (or
// chord mode) that brings it within 2 x accuracy_ulps, each figure measured.
TEST(Plan, WarnsWhenAMaterialMissesItsPurpose) {
  Scene scene = parse_scene(R"(
[unit]
output_bits = 12
accuracy_ulps = 1
input_bits = 8
angle = "dot"
[[material]]
name = "mirror"
n = 1e6
k = 2
)");
  const PlanOptions opt{300, 1};
  const Plan p = derive_plan(scene, opt);
  ASSERT_EQ(p.warnings.size(), 1u);
  const PlanWarning& w = p.warnings[0];
  EXPECT_EQ(w.material, "mirror");
  EXPECT_EQ(w.e2e_max_ulp, p.stats[0].e2e_max_ulp);
  EXPECT_GT(w.e2e_max_ulp, kWarnFactor * scene.accuracy_ulps);
  EXPECT_EQ(w.limit_ulp, kWarnFactor * scene.accuracy_ulps);
  EXPECT_NE(w.cause.find("input_bits = 8"), std::string::npos) << w.cause;
  ASSERT_GT(w.fix_input_bits, 8) << w.text();
  EXPECT_NE(w.fix.find("input_bits = " + std::to_string(w.fix_input_bits)), std::string::npos) << w.fix;
  EXPECT_LE(w.fix_e2e_max_ulp, 2 * scene.accuracy_ulps);
  for (const std::string& part : {std::string("material 'mirror'"), w.cause, w.fix})
    EXPECT_NE(w.text().find(part), std::string::npos) << w.text();

  // The fix's figure is that of the scene planned with the fix, which has no warning.
  scene.angle = w.fix_angle;
  scene.input_bits = w.fix_input_bits;
  const Plan fixed = derive_plan(scene, opt);
  EXPECT_EQ(fixed.stats[0].e2e_max_ulp, w.fix_e2e_max_ulp);
  EXPECT_TRUE(fixed.warnings.empty()) << fixed.warnings[0].text();

  // Dot mode's length error named as such where chord mode at the same width is far better.
  const Plan dot = derive_plan(parse_scene(R"(
[unit]
output_bits = 12
input_bits = 12
angle = "dot"
[[material]]
name = "varnish"
n = 3000
k = 2
)"),
                               opt);
  ASSERT_EQ(dot.warnings.size(), 1u);
  EXPECT_NE(dot.warnings[0].cause.find("dot mode's length error"), std::string::npos) << dot.warnings[0].text();
}

// No example scene needs a warning.
TEST(Plan, ExampleScenesHaveNoWarnings) {
  for (const char* s : {"glossy", "mixed", "glossmap", "glossmap-mixed", "extreme"}) {
    const Plan p = derive_plan(load_scene(kDir + "/" + s + ".toml"), {300, 1});
    EXPECT_TRUE(p.warnings.empty()) << s << ": " << p.warnings[0].text();
  }
  EXPECT_TRUE(derive_plan(default_scene(), {300, 1}).warnings.empty());
}

// scale = "minimax" beats the paper's a = 0.95 against Blinn for every
// material of every example scene, and the plan's figures are the
// reference's own.
TEST(Plan, MinimaxScaleBeatsThePaperForEveryExampleMaterial) {
  std::vector<Scene> scenes{default_scene()};
  for (const auto& f : testing_files::example_scene_files()) scenes.push_back(load_scene(f.string()));
  for (Scene sc : scenes) {
    if (datapath_of(sc.lobe).cos_power) continue;  // cos^n itself: no angle scale to fit
    for (SceneMaterial& m : sc.materials) m.scale_fit = "minimax";
    const Plan p = derive_plan(sc, {300, 1});
    for (const PlannedMaterial& m : p.materials) {
      SCOPED_TRACE(sc.file + ": " + m.name);
      EXPECT_EQ(m.scale_fit, "minimax");
      EXPECT_NE(m.scale, kModA);
      EXPECT_LT(m.max_err_blinn, m.max_err_blinn_paper);
      if (!m.per_pixel) {
        EXPECT_DOUBLE_EQ(m.max_err_blinn, max_blinn_error(m.n, m.k, m.scale).err);
        EXPECT_DOUBLE_EQ(m.max_err_blinn_paper, max_blinn_error(m.n, m.k, kModA).err);
        EXPECT_DOUBLE_EQ(m.scale, minimax_scale(m.n, m.k).a);
      }
    }
  }
}

// A tuned scale changes only the material's constants: the plan's unit still
// meets its accuracy target against F(a), and s2 = a n / k.
TEST(Plan, TunedScaleMeetsTheTargetAgainstItsOwnLobe) {
  Scene sc = default_scene();
  sc.materials[0].scale = 0.8;
  sc.materials[1].scale_fit = "epicenter";
  const Plan p = derive_plan(sc, kOpt);
  EXPECT_EQ(p.materials[0].scale, 0.8);
  EXPECT_DOUBLE_EQ(p.materials[1].scale, epicenter_scale(p.materials[1].n, p.materials[1].k).a);
  expect_meets_target(p);
  const MaterialConsts c = quantize_material(p.cfg, p.materials[0].spec());
  EXPECT_NEAR(std::ldexp(static_cast<double>(c.s2), -p.cfg.s2_frac), 0.8 * p.materials[0].n / p.materials[0].k,
              std::ldexp(1.0, -p.cfg.s2_frac));
  EXPECT_NEAR(static_cast<double>(c.coef) * std::ldexp(1.0, -p.cfg.coef_fmt().frac),
              coef(p.materials[0].n, p.materials[0].k, 0.8), std::ldexp(1.0, -p.cfg.coef_fmt().frac));
}

// The R table shrinks only as far as the model can build it (a coarser one
// overflows its kernel's words): a wide n range at a fixed input width.
TEST(Plan, TablesShrinkOnlyAsFarAsTheModelBuilds) {
  for (int bits : {14, 23}) {
    const Plan p = derive_plan(parse_scene("[unit]\noutput_bits = 12\ninput_bits = " + std::to_string(bits) +
                                           "\n[[material]]\nname = \"mirror\"\nn = 1e6\nk = 2\n"
                                           "[[material]]\nname = \"broad\"\nn = 4\nk = 1\n"),
                               {300, 1});
    EXPECT_NO_THROW(UnitModel{p.cfg}) << bits;
    EXPECT_GE(p.cfg.r_addr_bits, 2);
  }
}

// Every scene within the limits plans (the README's promise): the corners of
// output_bits and accuracy_ulps, both angle modes, the three lobes, n at its
// ends and spread in one unit. Where no input up to 30 bits brings a
// material within twice the target end to end (dot mode's length error at a
// large n), the plan is at the widest input and warns for it.
struct Corner {
  const char* name;
  int output_bits;
  double accuracy;  // 0: the least the output allows
  const char* angle;
  const char* lobe;
  const char* materials;
};

class PlanCorner : public testing::TestWithParam<Corner> {};

TEST_P(PlanCorner, Plans) {
  const Corner& c = GetParam();
  const double acc = c.accuracy > 0 ? c.accuracy : SceneLimits::accuracy_min(c.output_bits);
  char head[200];
  std::snprintf(head, sizeof head, "[unit]\noutput_bits = %d\naccuracy_ulps = %.17g\nangle = \"%s\"\nlobe = \"%s\"\n",
                c.output_bits, acc, c.angle, c.lobe);
  const Scene scene = parse_scene(std::string(head) + c.materials, std::string(c.name) + ".toml");
  const PlanOptions opt{500, 1};
  const Plan p = derive_plan(scene, opt);
  const UnitModel model(p.cfg);
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    const PlannedMaterial& m = p.materials[i];
    EXPECT_LE(p.stats[i].datapath_max_ulp, acc) << m.name;
    // Fresh samples, as many as the confirmation's, another seed: a sampled
    // maximum only bounds the true one from below, so they may find more,
    // within twice the target's excess over the output's rounding.
    SampleSet fresh(m.spec(), kConfirmFactor * opt.samples, 777);
    EXPECT_LE(analyse(model, static_cast<std::uint32_t>(i), fresh).datapath_max_ulp - 0.5, 2 * (acc - 0.5)) << m.name;
    const bool warned = std::any_of(p.warnings.begin(), p.warnings.end(),
                                    [&](const PlanWarning& w) { return w.material == m.name; });
    if (p.stats[i].e2e_max_ulp > 2 * acc) {
      EXPECT_TRUE(warned) << m.name << ": end to end " << p.stats[i].e2e_max_ulp;
      EXPECT_EQ(p.cfg.input_bits, SceneLimits::kInputBitsMax) << m.name;
    }
  }
}

constexpr const char* kN1_5 = "[[material]]\nname = \"a\"\nn = 1.5\nk = 1\n";
constexpr const char* kN1e6K15 = "[[material]]\nname = \"a\"\nn = 1e6\nk = 15\n";
constexpr const char* kN300 = "[[material]]\nname = \"a\"\nn = 300\nk = 3\n";
constexpr const char* kSpread =
    "[[material]]\nname = \"a\"\nn = 2\nk = 1\n[[material]]\nname = \"b\"\nn = 300\nk = 3\n"
    "[[material]]\nname = \"c\"\nn = 1e6\nk = 15\n";
constexpr const char* kGloss = "[[material]]\nname = \"a\"\nn = { per_pixel = [8, 512] }\nk = 2\n";
constexpr const char* kN2 = "[[material]]\nname = \"a\"\nn = 2\n";
constexpr const char* kN300c = "[[material]]\nname = \"a\"\nn = 300\n";
constexpr const char* kN1e6c = "[[material]]\nname = \"a\"\nn = 1e6\n";
constexpr const char* kSpreadC =
    "[[material]]\nname = \"a\"\nn = 2\n[[material]]\nname = \"b\"\nn = 300\n[[material]]\nname = \"c\"\nn = 1e6\n";
constexpr const char* kGlossC = "[[material]]\nname = \"a\"\nn = { per_pixel = [8, 512] }\n";

// The corners that plan in a few seconds; the others (24-bit outputs at
// their least accuracy, n = 1e6 in dot mode, a gloss map at 20 bits: the
// search's widest widths) are labelled slow.
const auto kCornerName = [](const testing::TestParamInfo<Corner>& info) { return std::string(info.param.name); };
INSTANTIATE_TEST_SUITE_P(
    WithinTheLimits, PlanCorner,
    testing::Values(Corner{"fmod_8_least_dot_n1_5", 8, 0, "dot", "fmod", kN1_5},
                    Corner{"fmod_8_1e6_chord_n1e6", 8, 1e6, "chord", "fmod", kN1e6K15},
                    Corner{"fmod_24_1e6_dot_spread", 24, 1e6, "dot", "fmod", kSpread},
                    Corner{"blinn_8_least_chord_n2", 8, 0, "chord", "blinn", kN2},
                    Corner{"blinn_24_1e6_chord_spread", 24, 1e6, "chord", "blinn", kSpreadC},
                    Corner{"blinn_16_least_dot_gloss", 16, 0, "dot", "blinn", kGlossC},
                    Corner{"lut_8_least_chord_n2", 8, 0, "chord", "lut", kN2},
                    Corner{"lut_24_least_chord_n300", 24, 0, "chord", "lut", kN300c},
                    Corner{"lut_24_1e6_dot_n2", 24, 1e6, "dot", "lut", kN2}),
    kCornerName);
INSTANTIATE_TEST_SUITE_P(
    WithinTheLimitsSlow, PlanCorner,
    testing::Values(Corner{"fmod_24_least_chord_n300", 24, 0, "chord", "fmod", kN300},
                    Corner{"fmod_24_least_dot_n1e6", 24, 0, "dot", "fmod", kN1e6K15},
                    Corner{"fmod_16_1_dot_n1e6", 16, 1, "dot", "fmod", kN1e6K15},
                    Corner{"fmod_20_least_chord_gloss", 20, 0, "chord", "fmod", kGloss},
                    Corner{"blinn_24_least_dot_n1e6", 24, 0, "dot", "blinn", kN1e6c}),
    kCornerName);

// A lut unit's tables share one q range, the widest lobe's, in at most 2^16
// intervals: materials too far apart in n for it are refused with the cause.
TEST(Plan, ALutUnitOfSpreadMaterialsSaysWhy) {
  try {
    derive_plan(parse_scene(std::string("[unit]\nlobe = \"lut\"\n") + kSpreadC, "spread.toml"), {300, 1});
    FAIL();
  } catch (const PlanError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spread.toml: "), std::string::npos) << m;
    EXPECT_NE(m.find("lobe = \"lut\": every material's table spans the widest lobe's range (n = 2"), std::string::npos) << m;
    EXPECT_NE(m.find("interpolation of cos^n at n = 1e+06 errs by up to"), std::string::npos) << m;
    EXPECT_NE(m.find("allowed: materials whose n lie closer together"), std::string::npos) << m;
  }
}

// The most materials a scene may have plan together: every one meets the
// target on the confirmation's samples and has its constants in the unit.
TEST(Plan, TheMostMaterialsPlanTogether) {
  std::string text = "[frame]\nwidth = 16\nheight = 16\n";
  const std::size_t count = SceneLimits::kMaterialsMax;
  for (std::size_t i = 0; i < count; ++i) {
    const double n = 4 * std::pow(5000.0 / 4, static_cast<double>(i) / (count - 1));
    text += "[[material]]\nname = \"m" + std::to_string(i) + "\"\nn = " + std::to_string(n) + "\nk = " +
            std::to_string(1 + i % 4) + "\nnormalise = " + (i % 3 ? "true" : "false") + "\n";
  }
  const Plan p = derive_plan(parse_scene(text, "many.toml"), {200, 1});
  ASSERT_EQ(p.materials.size(), count);
  ASSERT_EQ(p.stats.size(), count);
  ASSERT_EQ(p.cfg.materials.size(), count);
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_LE(p.stats[i].datapath_max_ulp, p.scene.accuracy_ulps) << i;
    EXPECT_LE(p.stats[i].e2e_max_ulp, 2 * p.scene.accuracy_ulps) << i;
    EXPECT_EQ(p.stats[i].samples, kConfirmFactor * 200) << i;
  }
  EXPECT_TRUE(p.warnings.empty());
  const UnitModel model(p.cfg);
  EXPECT_EQ(model.materials().size(), count);
}

TEST(Plan, Errors) {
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
