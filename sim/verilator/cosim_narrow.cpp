// The harness of the "narrow" configuration, verilated as Vlobefx_narrow.
#include "Vlobefx_narrow.h"
#include "Vlobefx_narrow___024root.h"
#include "cosim_impl.hpp"

namespace lobefx::cosim {

std::unique_ptr<Harness> make_harness_narrow(std::shared_ptr<const UnitModel> m) {
  const int latency = m->shape().latency;
  return std::make_unique<detail::HarnessT<Vlobefx_narrow>>("narrow", std::move(m), latency);
}

}  // namespace lobefx::cosim
