// Co-simulation speed (vectors/s), per configuration, in the same run:
//   BM_Cosim/<cfg>        the full harness (driver, garbage payload, scoreboard
//                         with the C++ model as reference), zero-delay mode,
//                         over a precomputed list of random vectors;
//   BM_CosimRandom/<cfg>  the same, generating the seeded random vectors on the fly
//                         (what `lobefx cosim` does);
//   BM_Bare/<cfg>         the bare verilated model: the same vectors in, clock,
//                         outputs read, no checking;
//   BM_Model/<cfg>        the C++ golden model alone (UnitModel::eval) on them.
// At the end the ratios are printed; the goal is cosim / bare >= 0.7.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "ratio_reporter.hpp"
#include "cosim.hpp"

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

void BM_Cosim(benchmark::State& state, std::string cfg) {
  Data& d = bench_data(cfg);
  RunOptions o;
  o.zero_delay = true;
  const VectorSource src = list_source(d.vs);
  for (auto _ : state) {
    const RunResult r = d.h->run(src, o);
    if (!r.ok()) state.SkipWithError("co-simulation mismatch");
    benchmark::DoNotOptimize(r.cycles);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kVectors));
}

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
    benchmark::RegisterBenchmark(("BM_CosimRandom/" + c).c_str(), BM_CosimRandom, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Bare/" + c).c_str(), BM_Bare, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Model/" + c).c_str(), BM_Model, c)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  lobefx::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  auto get = [&](const std::string& name) {
    auto it = rep.rate.find(name);
    return it == rep.rate.end() ? 0.0 : it->second;
  };
  for (const std::string& c : configs()) {
    const double cs = get("BM_Cosim/" + c), cr = get("BM_CosimRandom/" + c);
    const double b = get("BM_Bare/" + c), m = get("BM_Model/" + c);
    if (cs > 0 && b > 0 && m > 0)
      std::printf(
          "%-8s vectors/s: cosim %.3g, cosim+random %.3g, bare %.3g, model %.3g; "
          "cosim/bare = %.2f (goal >= 0.70), cosim+random/bare = %.2f, model/bare = %.1f\n",
          c.c_str(), cs, cr, b, m, cs / b, cr / b, m / b);
  }
  return 0;
}
