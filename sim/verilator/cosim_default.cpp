// The harness of the "default" configuration, verilated as Vlobefx_default.
#include "Vlobefx_default.h"
#include "Vlobefx_default___024root.h"
#include "cosim_impl.hpp"

namespace lobefx::cosim {

std::unique_ptr<Harness> make_harness_default(std::shared_ptr<const UnitModel> m) {
  const int latency = m->shape().latency;
  return std::make_unique<detail::HarnessT<Vlobefx_default>>("default", std::move(m), latency);
}

}  // namespace lobefx::cosim
