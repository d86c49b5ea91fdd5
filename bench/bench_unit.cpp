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
#include "models.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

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

BENCHMARK(BM_FmodDouble_Angle);
BENCHMARK(BM_FmodDouble_Vectors);
BENCHMARK(BM_UnitScalar);
BENCHMARK(BM_UnitBatch);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  (void)data();  // build tables and samples before timing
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
  return 0;
}
