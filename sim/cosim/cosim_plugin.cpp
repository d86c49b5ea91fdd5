// The harness of a unit verilated at run time (runtime_verilate.cpp), built
// into a shared object next to its verilated model. The model's prefix,
// headers, top module and whether it has lobefx_top's stage signals come in
// as macros; everything else (the golden model, Verilator's runtime)
// resolves against the lobefx executable that loads it.
#include LOBEFX_VL_HEADER
#include LOBEFX_VL_ROOT_HEADER
#include "cosim_harness.hpp"

extern "C" __attribute__((visibility("default"))) lobefx::cosim::Harness* lobefx_cosim_make_harness(
    const std::shared_ptr<const lobefx::UnitModel>* model, const char* name) {
  const int latency = (*model)->shape().latency;
  return new lobefx::cosim::detail::HarnessT<LOBEFX_VL_PREFIX>(name, *model, latency);
}

extern "C" __attribute__((visibility("default"))) int lobefx_cosim_stage_probe() { return LOBEFX_STAGE_PROBE; }
