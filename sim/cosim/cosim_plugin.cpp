// The harness of a unit verilated at run time (runtime_verilate.cpp), built
// into a shared object next to its verilated model. The model's prefix,
// headers, top module and whether it has lobefx_top's stage signals come in
// as macros; everything else (the golden model, Verilator's runtime)
// resolves against the lobefx executable that loads it. A coverage unit
// (VM_COVERAGE) also carries Verilator's coverage runtime, which the
// executable has not.
#include LOBEFX_VL_HEADER
#include LOBEFX_VL_ROOT_HEADER
#include "cosim_harness.hpp"
#include "coverage_counts.hpp"

#if VM_COVERAGE
#include <verilated_cov.h>

#include <atomic>

namespace {

std::atomic<lobefx::cosim::CoverageCounts*> g_counts{nullptr};

// The verilated model of a coverage unit: each harness run has its own model
// and context, and the counters live in the model, so its counts are added
// to the unit's as it is destroyed (this destructor runs before the
// model's, while they are there).
class Covered final : public LOBEFX_VL_PREFIX {
 public:
  Covered(VerilatedContext* ctx, const char* name) : LOBEFX_VL_PREFIX(ctx, name) {}
  ~Covered() {
    if (lobefx::cosim::CoverageCounts* c = g_counts.load()) {
      VerilatedCovContext* cov = contextp()->coveragep();
      cov->forcePerInstance(true);  // every instance's points apart: a stage's holes are its own
      const std::string file = c->scratch_file();
      cov->write(file.c_str());
      c->add_file(file);
    }
  }
};
using Model = Covered;

}  // namespace
#else
using Model = LOBEFX_VL_PREFIX;
#endif

extern "C" __attribute__((visibility("default"))) lobefx::cosim::Harness* lobefx_cosim_make_harness(
    const std::shared_ptr<const lobefx::UnitModel>* model, const char* name) {
  const int latency = (*model)->shape().latency;
  return new lobefx::cosim::detail::HarnessT<Model>(name, *model, latency);
}

extern "C" __attribute__((visibility("default"))) int lobefx_cosim_stage_probe() { return LOBEFX_STAGE_PROBE; }

// Where the runs' coverage counts go (nullptr: nowhere); 1 for a coverage
// unit, 0 (and nothing done) for another.
extern "C" __attribute__((visibility("default"))) int lobefx_cosim_coverage(lobefx::cosim::CoverageCounts* counts) {
#if VM_COVERAGE
  g_counts.store(counts);
  return 1;
#else
  (void)counts;
  return 0;
#endif
}
