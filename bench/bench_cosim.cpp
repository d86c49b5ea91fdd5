// Co-simulation speed (vectors/s), per configuration, in the same run:
//   BM_Cosim/<cfg>        the full harness (driver, garbage payload, scoreboard
//                         with the C++ model as reference, every stage's
//                         output compared), zero-delay mode, over a
//                         precomputed list of random vectors;
//   BM_CosimOutputs/<cfg> the same comparing y and out alone (the baseline of
//                         the stage scoreboard's cost);
//   BM_CosimRandom/<cfg>  the same, generating the seeded random vectors on the fly
//                         (what `lobefx cosim` does: random_vectors.hpp, a chunk at a time);
//   BM_Generate/<cfg>     the random vectors alone (RandomVectors::fill);
//   BM_Bare/<cfg>         the bare verilated model: the same vectors in, clock,
//                         outputs read, no checking;
//   BM_Model/<cfg>        the C++ golden model alone (UnitModel::eval) on them.
// At the end the ratios are printed; the goals are cosim / bare >= 0.7 and,
// with the random vectors made on the fly, cosim+random / bare >= 0.8, and
// the stage scoreboard's cost small: cosim / cosim-outputs >= 0.9.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "ratio_reporter.hpp"
#include "cosim.hpp"
#include "random_vectors.hpp"

namespace {

using namespace lobefx;
using namespace lobefx::cosim;

constexpr std::uint64_t kVectors = 20000;

struct Data {
  std::unique_ptr<Harness> h;
  std::vector<Vector> vs;
};

Data& bench_data(const std::string& cfg) {
  static std::map<std::string, Data> d;
  auto it = d.find(cfg);
  if (it != d.end()) return it->second;
  Data x;
  x.h = make_harness(cfg);
  for (std::uint64_t i = 0; i < kVectors; ++i) x.vs.push_back(random_vector(x.h->model(), 1, i));
  return d.emplace(cfg, std::move(x)).first->second;
}

// The harness over the precomputed list, every stage compared or the outputs alone.
void cosim_list(benchmark::State& state, const std::string& cfg, bool check_stages) {
  Data& d = bench_data(cfg);
  RunOptions o;
  o.zero_delay = true;
  o.check_stages = check_stages;
  const VectorSource src = list_source(d.vs);
  for (auto _ : state) {
    const RunResult r = d.h->run(src, o);
    if (!r.ok()) state.SkipWithError("co-simulation mismatch");
    benchmark::DoNotOptimize(r.cycles);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}
void BM_Cosim(benchmark::State& state, std::string cfg) { cosim_list(state, cfg, true); }
void BM_CosimOutputs(benchmark::State& state, std::string cfg) { cosim_list(state, cfg, false); }

void BM_CosimRandom(benchmark::State& state, std::string cfg) {
  Data& d = bench_data(cfg);
  RunOptions o;
  o.zero_delay = true;
  const VectorSource src = random_source(d.h->model(), 1, kVectors);
  for (auto _ : state) {
    const RunResult r = d.h->run(src, o);
    if (!r.ok()) state.SkipWithError("co-simulation mismatch");
    benchmark::DoNotOptimize(r.cycles);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}

void BM_Generate(benchmark::State& state, std::string cfg) {
  Data& d = bench_data(cfg);
  const RandomVectors gen(d.h->model(), 1);
  std::vector<std::int32_t> c[6];
  for (auto& a : c) a.resize(kVectors);
  std::vector<std::uint16_t> mat(kVectors);
  std::vector<std::uint32_t> n(kVectors);
  const VectorsSoA out{{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data()}, mat.data(),
                       n.data()};
  for (auto _ : state) {
    gen.fill(0, kVectors, out);
    benchmark::DoNotOptimize(c[0][kVectors - 1]);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}

void BM_Bare(benchmark::State& state, std::string cfg) {
  Data& d = bench_data(cfg);
  for (auto _ : state) benchmark::DoNotOptimize(d.h->run_bare(d.vs));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}

void BM_Model(benchmark::State& state, std::string cfg) {
  Data& d = bench_data(cfg);
  const UnitModel& m = d.h->model();
  for (auto _ : state) {
    std::int64_t s = 0;
    for (const Vector& v : d.vs) {
      const UnitOutput u = m.eval(v.in, v.material);
      s += u.y + u.out;
    }
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string& c : configs()) {
    benchmark::RegisterBenchmark(("BM_Cosim/" + c).c_str(), BM_Cosim, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CosimOutputs/" + c).c_str(), BM_CosimOutputs, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CosimRandom/" + c).c_str(), BM_CosimRandom, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Generate/" + c).c_str(), BM_Generate, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Bare/" + c).c_str(), BM_Bare, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Model/" + c).c_str(), BM_Model, c)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  lobefx::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  // With --benchmark_repetitions, the median of the repetitions.
  auto get = [&](const std::string& name) {
    auto it = rep.rate.find(name + "_median");
    if (it == rep.rate.end()) it = rep.rate.find(name);
    return it == rep.rate.end() ? 0.0 : it->second;
  };
  for (const std::string& c : configs()) {
    const double cs = get("BM_Cosim/" + c), cr = get("BM_CosimRandom/" + c), co = get("BM_CosimOutputs/" + c);
    const double b = get("BM_Bare/" + c), m = get("BM_Model/" + c), g = get("BM_Generate/" + c);
    if (cs > 0 && b > 0 && m > 0)
      std::printf(
          "%-8s vectors/s: cosim %.3g, cosim+random %.3g, bare %.3g, model %.3g, random vectors %.3g; "
          "cosim/bare = %.2f (goal >= 0.70), cosim+random/bare = %.2f (goal >= 0.80), model/bare = %.1f\n",
          c.c_str(), cs, cr, b, m, g, cs / b, cr / b, m / b);
    if (cs > 0 && co > 0)
      std::printf("%-8s stage scoreboard: cosim %.3g, outputs alone %.3g vectors/s; cosim/cosim-outputs = %.3f "
                  "(goal >= 0.90)\n",
                  c.c_str(), cs, co, cs / co);
  }
  return 0;
}
