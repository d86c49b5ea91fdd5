// The harness of the "minimal" configuration, verilated as Vlobefx_minimal.
#include "Vlobefx_minimal.h"
#include "Vlobefx_minimal___024root.h"
#include "cosim_impl.hpp"

namespace lobefx::cosim {

std::unique_ptr<Harness> make_harness_minimal(std::shared_ptr<const UnitModel> m) {
  const int latency = m->shape().latency;
  return std::make_unique<detail::HarnessT<Vlobefx_minimal>>("minimal", std::move(m), latency);
}

}  // namespace lobefx::cosim
