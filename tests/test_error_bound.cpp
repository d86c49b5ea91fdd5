// Bounds over every q code (core/fixed/error_bound.hpp): the model's entry
// after stage 1 is the unit's own stages; the runs scan finds what every
// code gives; on narrow the bound is the maximum over every input code; the
// bounds are never below a sampled maximum (named configurations, example
// scenes); the slope the argument uses bounds the lobe's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "domain.hpp"
#include "error_bound.hpp"
#include "example_scenes.hpp"
#include "models.hpp"
#include "named_configs.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

UnitConfig without_materials(UnitConfig c) {
  c.materials.clear();
  return c;
}

// Small units of every kind, so that every q code (and n code) can be swept:
// 8-bit lobes with one guard bit, sized as the planner sizes them.
UnitConfig small(Lobe lobe, AngleMode mode, bool per_pixel) {
  const double n_max = 60;
  UnitConfig c = sized_config(8, 1, 10, mode, lobe == Lobe::fmod ? 3 : 1, true, n_max, 12, 0, lobe);
  if (lobe == Lobe::lut) {
    c.r_addr_bits = 8;
    c.r_frac = 10;
    c.s2_int = 6;
    c.s2_frac = 4;
  }
  if (per_pixel) {
    c.per_pixel_n = true;
    c.n_int_bits = 6;
    c.materials = {{60, lobe == Lobe::fmod ? 3 : 1, true, true, 8}, {40, 1, false, true, 4}};
  } else if (lobe == Lobe::fmod) {
    c.materials = {{3, 1}, {40, 2}, {60, 3}};
  } else {
    c.materials = {{3, 1}, {40, 1}};
  }
  return c;
}

std::vector<std::pair<std::string, UnitConfig>> small_units() {
  return {{"fmod chord", small(Lobe::fmod, AngleMode::chord, false)},
          {"fmod dot", small(Lobe::fmod, AngleMode::dot, false)},
          {"fmod per pixel", small(Lobe::fmod, AngleMode::chord, true)},
          {"blinn", small(Lobe::blinn, AngleMode::chord, false)},
          {"blinn per pixel", small(Lobe::blinn, AngleMode::dot, true)},
          {"lut", small(Lobe::lut, AngleMode::chord, false)},
          {"narrow", rtl_config("narrow")}};
}

TEST(EvalQ, IsTheUnitAfterStage1) {
  std::vector<std::pair<std::string, UnitConfig>> units = small_units();
  for (const auto& name : rtl_config_names()) units.push_back({name, rtl_config(name)});
  std::mt19937_64 rng(7);
  for (const auto& [label, cfg] : units) {
    const UnitModel model(cfg);
    const fx::Format f = cfg.input_fmt();
    std::uniform_int_distribution<std::int64_t> code(f.min_raw(), f.max_raw());
    int compared = 0;
    for (int i = 0; i < 4000; ++i) {
      InputCodes in;
      // Half of them near N = H, where the lobe is.
      for (int j = 0; j < 3; ++j) in[j] = code(rng);
      for (int j = 3; j < 6; ++j) in[j] = i % 2 ? code(rng) : std::clamp(in[j - 3] + code(rng) / 64, f.min_raw(), f.max_raw());
      const std::uint32_t mi = static_cast<std::uint32_t>(i % cfg.materials.size());
      const std::int64_t nc = cfg.per_pixel_n ? model.quantize_n(cfg.materials[mi].n_lo + i % 16) : 0;
      const StageTrace t = model.trace(in, mi, nc);
      if (t.t_le0) continue;  // q_full >= 2: stage 1 outputs 0 whatever q
      const UnitOutput o = model.eval(in, mi, nc), oq = model.eval_q(t.q, mi, nc);
      ASSERT_EQ(oq.y, o.y) << label << " sample " << i;
      ASSERT_EQ(oq.out, o.out) << label << " sample " << i;
      ++compared;
    }
    EXPECT_GT(compared, 1000) << label;
    // The batch entry after stage 1 against the scalar one, over a stretch of codes.
    std::vector<std::int64_t> q, y(3000), out(3000);
    const std::int64_t step = std::max<std::int64_t>(1, model.shape().q_max / 2999);
    for (std::int64_t c = 0; q.size() < 3000; c += step) q.push_back(std::min(c, model.shape().q_max));
    for (std::uint32_t mi = 0; mi < cfg.materials.size(); ++mi) {
      const std::int64_t nc = cfg.per_pixel_n ? model.quantize_n(cfg.materials[mi].n) : 0;
      model.eval_q_batch(q.data(), q.size(), mi, nc, y.data(), out.data());
      for (std::size_t i = 0; i < q.size(); ++i) {
        const UnitOutput o = model.eval_q(q[i], mi, nc);
        ASSERT_EQ(y[i], o.y) << label << " q " << q[i];
        ASSERT_EQ(out[i], o.out) << label << " q " << q[i];
      }
    }
  }
}

TEST(EvalQ, RejectsACodeOutsideQsFormat) {
  const UnitModel model(rtl_config("narrow"));
  const std::int64_t q_max = model.shape().q_max;
  EXPECT_NO_THROW(model.eval_q(q_max, 0));
  for (std::int64_t bad : {std::int64_t{-1}, q_max + 1}) {
    try {
      model.eval_q(bad, 0);
      ADD_FAILURE() << bad;
    } catch (const DomainError& e) {
      EXPECT_NE(std::string(e.what()).find("q code"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(q_max)), std::string::npos) << e.what();
    }
    const std::int64_t q[2] = {0, bad};
    std::int64_t y[2];
    EXPECT_THROW(model.eval_q_batch(q, 2, 0, 0, y), DomainError);
  }
  EXPECT_THROW(model.eval_q(0, 9), DomainError);  // no material 9
}

TEST(ErrorBound, RunsScanFindsWhatEveryCodeGives) {
  for (const auto& [label, cfg] : small_units()) {
    const UnitModel model(without_materials(cfg));
    for (const MaterialSpec& m : cfg.materials) {
      const ErrorBound runs = bound_error(model, m, BoundScan::runs);
      const ErrorBound every = bound_error(model, m, BoundScan::every_code);
      SCOPED_TRACE(label + ", n " + std::to_string(m.n));
      EXPECT_EQ(runs.scan, BoundScan::runs);  // the premise holds for the project's tables
      EXPECT_EQ(every.scan, BoundScan::every_code);
      EXPECT_EQ(runs.q_codes_max_ulp, every.q_codes_max_ulp);
      EXPECT_EQ(runs.worst_q, every.worst_q);
      EXPECT_EQ(runs.worst_n_code, every.worst_n_code);
      EXPECT_EQ(runs.e2e_max_ulp_bound, every.e2e_max_ulp_bound);
      EXPECT_EQ(every.evaluated, every.q_codes * every.n_codes);
      EXPECT_GT(runs.q_codes_max_ulp, 0.0);
      EXPECT_EQ(every.n_codes > 1, m.per_pixel);
    }
  }
}

TEST(ErrorBound, TheRunsScanEvaluatesAFractionOfTheCodes) {
  const UnitModel model(without_materials(default_config()));
  const ErrorBound b = bound_error(model, {1000, 3});
  EXPECT_EQ(b.q_codes, std::uint64_t{1} << 35);
  EXPECT_LT(b.evaluated, b.q_codes / 1000);
  EXPECT_LE(b.q_codes_max_ulp, 1.0);
}

// Narrow's q keeps every bit of q_full (q = q_full << 2), so the codes stage 1
// hands on are those of the q_full some input pair reaches. Every input code
// pair (2^24 a material) through the batch path: the largest datapath error
// (against the lobe at the exact q of the codes) is the bound, exactly.
TEST(ErrorBound, NarrowBoundIsTheMaximumOverEveryInputCode) {
  const UnitConfig cfg = rtl_config("narrow");
  const UnitModel model(cfg);
  ASSERT_LE(model.shape().qs, 0);
  const int B = cfg.input_bits, lo = -(1 << (B - 1));
  const std::size_t total = std::size_t{1} << (6 * B);
  std::vector<std::int32_t> c[6];
  for (auto& v : c) v.resize(total);
  for (std::size_t i = 0; i < total; ++i)
    for (int j = 0; j < 6; ++j) c[j][i] = lo + static_cast<int>((i >> (B * j)) & ((1u << B) - 1));
  std::vector<std::uint16_t> mat(total);
  std::vector<std::int64_t> y(total);
  for (std::uint32_t mi = 0; mi < cfg.materials.size(); ++mi) {
    std::fill(mat.begin(), mat.end(), static_cast<std::uint16_t>(mi));
    model.eval_batch({c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(), mat.data(), total},
                     y.data());
    // y is a function of q_full: one error per q_full reached.
    std::vector<std::int64_t> y_of(3 * (1 << (2 * B)), -1);  // q_full -> y (-1: not reached)
    for (std::size_t i = 0; i < total; ++i) {
      std::int64_t qf = 0;
      for (int j = 0; j < 3; ++j) qf += std::int64_t{c[j][i] - c[j + 3][i]} * (c[j][i] - c[j + 3][i]);
      if (y_of[qf] < 0) y_of[qf] = y[i];
      ASSERT_EQ(y_of[qf], y[i]) << "q_full " << qf;
    }
    const MaterialConsts& m = model.materials()[mi];
    double worst = 0;
    for (std::size_t qf = 0; qf < y_of.size(); ++qf) {
      const std::int64_t yv = y_of[qf];
      if (yv < 0) continue;
      const double q = std::ldexp(static_cast<double>(qf), -2 * (B - 1));
      const double ref = q >= 2 ? 0.0 : angle_based(2 * std::asin(std::sqrt(std::min(q, 4.0)) / 2), m.n, m.k, m.scale);
      worst = std::max(worst, std::fabs(model.y_value(yv) - ref) / std::ldexp(1.0, -cfg.y_frac));
    }
    const ErrorBound b = bound_error(UnitModel(without_materials(cfg)), cfg.materials[mi]);
    EXPECT_EQ(b.stage1_q_ulps, 0.0);
    EXPECT_DOUBLE_EQ(b.datapath_max_ulp_bound, worst) << "material " << mi;
    EXPECT_DOUBLE_EQ(b.q_codes_max_ulp, worst) << "material " << mi;
    RecordProperty("material_" + std::to_string(mi) + "_bound", std::to_string(b.datapath_max_ulp_bound));
  }
}

void expect_bounds_hold(const QuantStats& s, const ErrorBound& b, const std::string& what) {
  EXPECT_GE(b.datapath_max_ulp_bound, s.datapath_max_ulp) << what;
  EXPECT_GE(b.e2e_max_ulp_bound, s.e2e_max_ulp) << what;
  EXPECT_GE(b.datapath_max_ulp_bound, b.q_codes_max_ulp) << what;
  EXPECT_GE(b.e2e_max_ulp_bound, b.datapath_max_ulp_bound - b.slope_ulp * b.stage1_q_ulps) << what;
}

TEST(ErrorBound, NeverBelowTheSampledMaximaOfTheNamedConfigurations) {
  for (const auto& name : rtl_config_names()) {
    const UnitConfig cfg = rtl_config(name);
    const UnitModel model(without_materials(cfg));
    for (const MaterialSpec& m : cfg.materials) {
      const ErrorBound b = bound_error(model, m);
      for (std::uint64_t seed : {1, 2}) {
        const QuantStats s = analyse(model, m, 20000, seed);
        expect_bounds_hold(s, b, name + ", n " + std::to_string(m.n) + ", seed " + std::to_string(seed));
      }
    }
  }
}

class SceneBounds : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(SceneBounds, NeverBelowThePlansSampledMaxima) {
  PlanOptions o{300, 1};
  o.bounds = true;
  const Plan p = derive_plan(load_scene(GetParam().string()), o);
  ASSERT_EQ(p.bounds.size(), p.materials.size());
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    if (!p.bounds[i].not_computed.empty()) {  // a texture's n range past the budget
      EXPECT_GT(p.bounds[i].n_codes, o.bound_max_n_codes) << p.materials[i].name;
      continue;
    }
    expect_bounds_hold(p.stats[i], p.bounds[i], p.materials[i].name);
    EXPECT_EQ(p.bounds[i].n_codes, p.materials[i].per_pixel ? static_cast<std::uint64_t>(p.materials[i].n - p.materials[i].n_lo + 1) : 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, SceneBounds, ::testing::ValuesIn(testing_files::example_scene_files()),
                         [](const auto& info) { return testing_files::scene_test_name(info.param); });

// Only a plan that reports them (`plan`, `run`) pays for the bounds.
TEST(ErrorBound, NoBoundsUnlessThePlanAsksForThem) {
  PlanOptions o{300, 1};
  EXPECT_TRUE(derive_plan(default_scene(), o).bounds.empty());
  o.bounds = true;
  EXPECT_EQ(derive_plan(default_scene(), o).bounds.size(), default_scene().materials.size());
}

// A per-pixel material past the plan's budget of n codes has no bound, and
// says why; a fixed material beside it keeps its bound.
TEST(ErrorBound, ATexturePastTheBudgetHasNoBoundAndSaysWhy) {
  PlanOptions o{300, 1};
  o.bounds = true;
  o.bound_max_n_codes = 1;
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap-mixed.toml"), o);
  ASSERT_EQ(p.bounds.size(), p.materials.size());
  int skipped = 0, kept = 0;
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    if (p.materials[i].per_pixel) {
      ++skipped;
      EXPECT_NE(p.bounds[i].not_computed.find(std::to_string(p.bounds[i].n_codes) + " n codes, past the plan's budget of 1"),
                std::string::npos)
          << p.bounds[i].not_computed;
      EXPECT_GT(p.bounds[i].n_codes, 1u);
    } else {
      ++kept;
      EXPECT_TRUE(p.bounds[i].not_computed.empty()) << p.materials[i].name;
      expect_bounds_hold(p.stats[i], p.bounds[i], p.materials[i].name);
    }
  }
  EXPECT_GT(skipped, 0);
  EXPECT_GT(kept, 0);
}

// The argument's slope a n / 2 against the lobe's own dF/dq, by central
// differences over q in (0, 2): never above it, and close to it near q = 0.
TEST(ErrorBound, TheSlopeBoundsTheLobes) {
  struct Case {
    double n;
    int k;
    double a;
  };
  for (const Case c : {Case{2, 1, 0.95}, Case{20, 1, 0.95}, Case{100, 2, 0.95}, Case{1000, 3, 0.8}, Case{1e4, 5, 0.95}}) {
    const double s = c.a * c.n / 2;
    double top = 0;
    for (int i = 1; i < 20000; ++i) {
      const double q = 2.0 * i / 20000 * std::min(1.0, 40 / c.n), h = 1e-7 * q;
      auto F = [&](double v) { return angle_based(2 * std::asin(std::sqrt(v) / 2), c.n, c.k, c.a); };
      const double d = std::fabs(F(q + h) - F(q - h)) / (2 * h);
      EXPECT_LE(d, s * (1 + 1e-6)) << "n " << c.n << " k " << c.k << " q " << q;
      top = std::max(top, d);
    }
    EXPECT_GT(top, 0.99 * s) << "n " << c.n << " k " << c.k;
  }
  // The bound reports it in y ulps per q ulp.
  UnitConfig cfg = without_materials(default_config());
  const ErrorBound b = bound_error(UnitModel(cfg), {100, 2, true, false, 100, 0.9});
  EXPECT_DOUBLE_EQ(b.slope_ulp, 0.9 * 100 / 2 * std::ldexp(1.0, cfg.y_frac - cfg.q_frac));
}

TEST(ErrorBound, ABadMaterialIsRefused) {
  const UnitModel model(without_materials(rtl_config("narrow")));
  EXPECT_THROW(bound_error(model, {500, 1}), DomainError);  // n past narrow's n_max = 120
  EXPECT_THROW(bound_error(model, {40, 9}), DomainError);   // k past k_max
}

}  // namespace
}  // namespace lobefx
