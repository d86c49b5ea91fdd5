// One evaluation of each double model: the baseline every later speed ratio is
// taken against. Inputs sweep the lobe so branch and table effects average out.
#include <benchmark/benchmark.h>

#include <vector>

#include "models.hpp"
#include "normalisation.hpp"

namespace {

using namespace lobefx;

constexpr double kN = 300;
constexpr int kK = 3;

std::vector<double> angles() {
  std::vector<double> xs(1024);
  const double g = gran(kN, kK);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = g * 1.1 * i / xs.size();
  return xs;
}

template <class F>
void run(benchmark::State& state, F f) {
  const auto xs = angles();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(xs[i]));
    i = (i + 1) & (xs.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Blinn(benchmark::State& s) { run(s, [](double x) { return blinn(x, kN); }); }
void BM_Schlick(benchmark::State& s) {
  run(s, [](double x) { return schlick(std::cos(x), kN); });
}
void BM_Far(benchmark::State& s) { run(s, [](double x) { return f_ar(x, kN, kK); }); }
void BM_Fmod(benchmark::State& s) { run(s, [](double x) { return f_mod(x, kN, kK); }); }
void BM_Phong(benchmark::State& s) {
  const Vec3 N{0, 0, 1}, L{0.3, 0.1, 1};
  run(s, [&](double x) { return phong(N, L, Vec3{std::sin(x), 0, std::cos(x)}, kN); });
}
void BM_Coef(benchmark::State& s) { run(s, [](double x) { return coef(kN + x, kK); }); }

BENCHMARK(BM_Blinn);
BENCHMARK(BM_Schlick);
BENCHMARK(BM_Far);
BENCHMARK(BM_Fmod);
BENCHMARK(BM_Phong);
BENCHMARK(BM_Coef);

}  // namespace

BENCHMARK_MAIN();
