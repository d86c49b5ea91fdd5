// The asset frame's cost: the primary-ray pass alone (Embree, one core:
// rays per second in packets of 16, beside one ray at a time, and with the
// hit buffer's pages fresh from the system as a run's one pass has them), and the
// whole import + render + evaluation of a 1920 x 1080 frame of the example
// asset scene (sim/scenes/asset-clearcoat.toml) through the batch model
// (eval_batch), its plan made before the timing. The process's peak
// resident memory (getrusage ru_maxrss) is a counter of every benchmark.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "asset_load.hpp"
#include "frame_build.hpp"
#include "frame_eval.hpp"
#include "frame_trace.hpp"
#include "frame_view.hpp"
#include "plan.hpp"
#include "ratio_reporter.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace {

using namespace lobefx;

constexpr int kW = 1920, kH = 1080;
const char* const kAssets[] = {"/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf",
                               "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"};

// User + system CPU seconds of this process or of its waited-for children.
double cpu_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

const LoadedAsset& asset(int i) {
  static const LoadedAsset a[] = {load_asset(kAssets[0]), load_asset(kAssets[1])};
  return a[i];
}

void primary_rays(benchmark::State& state, FrameTracer::Rays rays) {
  const LoadedAsset& a = asset(static_cast<int>(state.range(0)));
  const FrameTracer tracer(a);
  const FrameView view = frame_view(a, kW, kH);
  std::size_t hit = 0;
  for (auto _ : state) {
    const auto hits = tracer.trace(view, rays);
    hit = 0;
    for (const FrameHit& h : hits) hit += h.mesh != kNoHit;
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(state.iterations() * kW * kH);
  state.counters["hit_pct"] = 100.0 * static_cast<double>(hit) / (kW * kH);
  state.counters["triangles"] = static_cast<double>(a.triangles());
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_PrimaryRays(benchmark::State& state) { primary_rays(state, FrameTracer::Rays::packets16); }
// The same pass as a run makes it once: its hit buffer fresh from the
// system (malloc_trim between passes), its pages faulted in by the pass.
void BM_PrimaryRaysCold(benchmark::State& state) {
  const LoadedAsset& a = asset(static_cast<int>(state.range(0)));
  const FrameTracer tracer(a);
  const FrameView view = frame_view(a, kW, kH);
  for (auto _ : state) {
    {
      const auto hits = tracer.trace(view);
      benchmark::DoNotOptimize(hits.data());
    }
    state.PauseTiming();
    malloc_trim(0);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * kW * kH);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
void BM_PrimaryRaysSingle(benchmark::State& state) { primary_rays(state, FrameTracer::Rays::single); }

void BM_ImportRenderEvaluate(benchmark::State& state) {
  Scene scene = load_scene(std::string(LOBEFX_SCENE_DIR) + "/asset-clearcoat.toml");
  scene.width = kW;
  scene.height = kH;
  const Plan plan = derive_plan(scene, {300, 1});
  const UnitModel unit(plan.cfg);
  std::size_t evals = 0;
  const double self0 = cpu_seconds(RUSAGE_SELF), child0 = cpu_seconds(RUSAGE_CHILDREN);
  for (auto _ : state) {
    const LoadedAsset a = load_asset(scene.asset);
    const Frame f = build_frame(scene, a);
    const FrameValues v = evaluate_frame(plan, unit, f);
    evals = f.evals.size();
    benchmark::DoNotOptimize(v.y.data());
  }
  state.SetItemsProcessed(state.iterations());
  // The CPU time an iteration costs, Assimp's trial read in its child included
  // (the CPU column counts this process only): the figure a loaded machine's
  // wall time hides.
  const double it = static_cast<double>(state.iterations());
  state.counters["cpu_ms_self"] = 1e3 * (cpu_seconds(RUSAGE_SELF) - self0) / it;
  state.counters["cpu_ms_child"] = 1e3 * (cpu_seconds(RUSAGE_CHILDREN) - child0) / it;
  state.counters["evaluations"] = static_cast<double>(evals);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

BENCHMARK(BM_PrimaryRaysSingle)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrimaryRays)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrimaryRaysCold)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
// Wall time: Assimp's first read runs in a child process (import_guard.hpp).
BENCHMARK(BM_ImportRenderEvaluate)->Unit(benchmark::kMillisecond)->MinTime(3)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  lobefx::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  for (int i = 0; i < 2; ++i) {
    char one_name[64], rays_name[64];
    std::snprintf(one_name, sizeof one_name, "BM_PrimaryRaysSingle/%d", i);
    std::snprintf(rays_name, sizeof rays_name, "BM_PrimaryRays/%d", i);
    const double one = rep.rate[one_name], rays = rep.rate[rays_name];
    if (one > 0 && rays > 0)
      std::printf("%s: %.2f M rays/s in packets of 16 (goal 10; %.2f with a fresh hit buffer), %.2f M rays/s one at a "
                  "time: packets / single = %.2f\n",
                  kAssets[i], rays * 1e-6, rep.rate[std::string("BM_PrimaryRaysCold/") + char('0' + i)] * 1e-6,
                  one * 1e-6, rays / one);
  }
  return 0;
}
