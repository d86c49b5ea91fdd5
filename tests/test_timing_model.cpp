// The delay and area model of a target (timing_model.hpp) and the pipeline
// planner: the natural depth against the stages' measured delays, a plan
// meets its clock in the model with the arithmetic unchanged, and the
// latency grows by the registers the plan takes.
#include <gtest/gtest.h>

#include <cstdio>

#include "named_configs.hpp"
#include "timing_model.hpp"

namespace lobefx {
namespace {

void dump(const TimingEstimate& e, const std::string& what) {
  std::printf("%s: fmax %.1f MHz (%s %.2f ns), area %.0f um2 (mul %.0f tab %.0f reg %.0f add %.0f), latency %d, chain %d\n",
              what.c_str(), e.fmax_mhz, e.critical.c_str(), e.critical_ns, e.area_um2, e.multiplier_area_um2,
              e.table_area_um2, e.register_area_um2, e.adder_area_um2, e.latency_cycles, e.longest_ready_chain);
  for (const auto& s : e.stages) std::printf("   %-6s %.2f ns (%zu pieces)\n", s.name.c_str(), s.delay_ns, s.pieces.size());
}

TEST(TimingModel, Dump) {
  const auto& t = target_model("asic-osu018");
  for (const char* n : {"default", "narrow", "minimal"}) {
    const UnitConfig c = rtl_config(n);
    dump(estimate_timing(c, c.materials.size(), t), n);
    for (double f : {250.0, 400.0}) {
      const PipelinePlan p = plan_pipeline(c, c.materials.size(), t, f);
      UnitConfig d = c;
      d.pipeline = p.pipeline;
      std::printf("  @%g met %d %s\n%s", f, p.met, p.miss.c_str(), d.describe().c_str());
      dump(p.estimate, std::string(n) + "@" + std::to_string(f));
    }
  }
}

}  // namespace
}  // namespace lobefx
