// Throughput of the bit-accurate unit model, scalar and batch, against double
// F_mod in the same run (items/s). The same 4096 sample pairs (lobe_samples:
// mostly inside the lobe, plus corners) over four materials feed every
// benchmark. The double reference is timed two ways: F_mod of a precomputed
// angle (the cheapest baseline) and from the vector pair (angle_between +
// F_mod: the same job the unit does). At the end the ratios are printed.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "ratio_reporter.hpp"
#include "error_bound.hpp"
#include "models.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace {

using namespace lobefx;

constexpr std::size_t kCount = 4096;  // power of two

struct Data {
  UnitModel model{default_config()};  // materials (20,1) (100,2) (1000,3) (10000,5)
  std::vector<Vec3> N, H;
  std::vector<double> x, n;
  std::vector<int> k;
  std::vector<InputCodes> codes;
  std::vector<std::int32_t> c[6];
  std::vector<std::uint16_t> mat;
  Data() {
    const auto& mats = model.materials();
    for (std::size_t i = 0; i < kCount; ++i) {
      const std::uint16_t m = static_cast<std::uint16_t>(i % mats.size());
      const auto p = lobe_samples(mats[m].n, mats[m].k, 1, 1000 + i)[0];
      // sample 0 of each call is x = 0; use a second draw for variety
      const auto q = lobe_samples(mats[m].n, mats[m].k, 16, 1000 + i)[5 + i % 11];
      const VectorPair& v = (i % 16 == 0) ? p : q;
      N.push_back(v.N);
      H.push_back(v.H);
      x.push_back(angle_between(v.N, v.H));
      n.push_back(mats[m].n);
      k.push_back(mats[m].k);
      codes.push_back(model.quantize(v.N, v.H));
      for (int j = 0; j < 6; ++j) c[j].push_back(static_cast<std::int32_t>(codes.back()[j]));
      mat.push_back(m);
    }
  }
};

const Data& data() {
  static const Data d;
  return d;
}

// "built-in" is the scene lobefx plans without a scene file; "blinn-glossmap"
// glossmap.toml as a Blinn unit (its per-pixel n through the exp stage);
// any other name a file of sim/scenes.
Scene bench_scene(const std::string& scene) {
  if (scene == "built-in") return default_scene();
  if (scene == "blinn-glossmap") {
    Scene s = load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap.toml");
    s.lobe = Lobe::blinn;
    return s;
  }
  return load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + scene + ".toml");
}

// A scene's planned unit and kCount samples over its materials (lobe_samples
// at each sample's n), with the n codes of the per-pixel ones.
struct PlanData {
  UnitModel model;
  std::vector<InputCodes> codes;
  std::vector<std::int32_t> c[6];
  std::vector<std::uint16_t> mat;
  std::vector<std::uint32_t> n;
  explicit PlanData(const std::string& scene)
      : model(derive_plan(bench_scene(scene)).cfg) {
    const auto& mats = model.materials();
    for (std::size_t i = 0; i < kCount; ++i) {
      const auto m = static_cast<std::uint16_t>(i % mats.size());
      const MaterialConsts& mc = mats[m];
      // per-pixel: n spread over [n_lo, n] (a fixed, uneven step)
      const double nv = mc.per_pixel ? mc.n_lo + (mc.n - mc.n_lo) * static_cast<double>((i * 2654435761u) % 1000) / 999
                                     : mc.n;
      const std::int64_t nc = mc.per_pixel ? model.quantize_n(nv) : 0;
      const auto v = lobe_samples(mc.per_pixel ? model.n_value(nc) : mc.n, mc.k, 16, 5000 + i)[i % 16];
      codes.push_back(model.quantize(v.N, v.H));
      for (int j = 0; j < 6; ++j) c[j].push_back(static_cast<std::int32_t>(codes.back()[j]));
      mat.push_back(m);
      n.push_back(static_cast<std::uint32_t>(nc));
    }
  }
};

const PlanData& plan_data(const std::string& scene) {
  static std::map<std::string, PlanData> d;
  auto it = d.find(scene);
  if (it == d.end()) it = d.try_emplace(scene, scene).first;
  return it->second;
}
// Every example scene's plan (each with the R range cut; the gloss maps with
// per-pixel n) and the built-in scene's; the Blinn units (lobe = blinn: the
// exp stage) with fixed and with per-pixel n; the lut unit (one table read).
const char* const kPlanScenes[] = {"built-in", "glossy",         "extreme", "mixed",
                                   "glossmap", "glossmap-mixed", "blinn",   "blinn-glossmap", "lut"};

void BM_FmodDouble_Angle(benchmark::State& state) {
  const Data& d = data();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f_mod(d.x[i], d.n[i], d.k[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FmodDouble_Vectors(benchmark::State& state) {
  const Data& d = data();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f_mod(angle_between(d.N[i], d.H[i]), d.n[i], d.k[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_UnitScalar(benchmark::State& state) {
  const Data& d = data();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.model.eval(d.codes[i], d.mat[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_UnitBatch(benchmark::State& state) {
  const Data& d = data();
  const InputBatch b{d.c[0].data(), d.c[1].data(), d.c[2].data(), d.c[3].data(),
                     d.c[4].data(), d.c[5].data(), d.mat.data(),  kCount};
  std::vector<std::int64_t> y(kCount);
  for (auto _ : state) {
    d.model.eval_batch(b, y.data());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCount));
}

void BM_PlanScalar(benchmark::State& state, const char* scene) {
  const PlanData& d = plan_data(scene);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.model.eval(d.codes[i], d.mat[i], d.n[i]));
    i = (i + 1) & (kCount - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PlanBatch(benchmark::State& state, const char* scene) {
  const PlanData& d = plan_data(scene);
  const InputBatch b{d.c[0].data(), d.c[1].data(), d.c[2].data(), d.c[3].data(), d.c[4].data(),
                     d.c[5].data(), d.mat.data(),  kCount,        d.n.data()};
  std::vector<std::int64_t> y(kCount), out(kCount);
  for (auto _ : state) {
    d.model.eval_batch(b, y.data(), out.data());
    benchmark::DoNotOptimize(y.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCount));
}

// The unit from q on (eval_q_batch, stage 1 left out), as error_bound.cpp
// runs it: the samples' q codes, a material per quarter of them.
void BM_UnitBatchFromQ(benchmark::State& state) {
  const Data& d = data();
  std::vector<std::int64_t> q(kCount), y(kCount);
  for (std::size_t i = 0; i < kCount; ++i) q[i] = d.model.trace(d.codes[i], 0).q;
  const std::size_t quarter = kCount / 4;
  for (auto _ : state) {
    for (std::uint32_t m = 0; m < 4; ++m) d.model.eval_q_batch(q.data() + m * quarter, quarter, m, 0, y.data() + m * quarter);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCount));
}

// The bounds of one default material over every one of its 2^35 q codes
// (items: q codes covered).
void BM_BoundOverEveryQCode(benchmark::State& state) {
  UnitConfig c = default_config();
  c.materials.clear();
  const UnitModel model(c);
  for (auto _ : state) benchmark::DoNotOptimize(bound_error(model, {300, 4}).q_codes_max_ulp);
  state.SetItemsProcessed(state.iterations() * (std::int64_t{1} << 35));
}

BENCHMARK(BM_FmodDouble_Angle);
BENCHMARK(BM_FmodDouble_Vectors);
BENCHMARK(BM_UnitScalar);
BENCHMARK(BM_UnitBatch);
BENCHMARK(BM_UnitBatchFromQ);
BENCHMARK(BM_BoundOverEveryQCode)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  for (const char* s : kPlanScenes) {  // each plan's scalar and batch side by side
    benchmark::RegisterBenchmark((std::string("BM_PlanScalar/") + s).c_str(), BM_PlanScalar, s);
    benchmark::RegisterBenchmark((std::string("BM_PlanBatch/") + s).c_str(), BM_PlanBatch, s);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  (void)data();  // build tables and samples before timing
  for (const char* s : kPlanScenes) (void)plan_data(s);
  lobefx::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  auto get = [&](const std::string& name) {  // a plain run, else the median of repetitions
    auto it = rep.rate.find(name);
    if (it == rep.rate.end()) it = rep.rate.find(name + "_median");
    return it == rep.rate.end() ? 0.0 : it->second;
  };
  const double fa = get("BM_FmodDouble_Angle"), fv = get("BM_FmodDouble_Vectors");
  const double us = get("BM_UnitScalar"), ub = get("BM_UnitBatch");
  if (fa > 0 && fv > 0 && us > 0 && ub > 0)
    std::printf(
        "ratios (items/s): batch / F_mod(angle) = %.1f, batch / F_mod(vectors) = %.1f, "
        "scalar / F_mod(angle) = %.1f, scalar / F_mod(vectors) = %.1f\n",
        ub / fa, ub / fv, us / fa, us / fv);
  // batch / scalar of the same unit (the default and each plan's)
  std::string line;
  char buf[128];
  if (us > 0 && ub > 0) {
    std::snprintf(buf, sizeof buf, "default = %.1f", ub / us);
    line += buf;
  }
  for (const char* s : kPlanScenes) {
    const double ps = get(std::string("BM_PlanScalar/") + s), pb = get(std::string("BM_PlanBatch/") + s);
    if (ps > 0 && pb > 0) {
      std::snprintf(buf, sizeof buf, "%s%s = %.1f", line.empty() ? "" : ", ", s, pb / ps);
      line += buf;
    }
  }
  if (!line.empty()) std::printf("ratios (items/s): batch / scalar: %s\n", line.c_str());
  if (const double bq = get("BM_UnitBatchFromQ"), bb = get("BM_BoundOverEveryQCode"); bq > 0 && ub > 0 && bb > 0)
    std::printf("ratios (items/s): batch from q / batch = %.2f; the bound covers q codes %.0f times as fast as "
                "the batch from q evaluates them\n",
                bq / ub, bb / bq);
  return 0;
}
