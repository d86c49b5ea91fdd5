#pragma once
// The run half of the per-lobe co-simulation tests (Blinn, lut): a verilated
// unit against its model, bit for bit, with the latency the cost model states.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cosim.hpp"
#include "cost_model.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim::testing_cosim {

// The harness's latency equals the model's and the cost model's; the
// directed vectors `vs` run clean without stalls and with half the cycles
// stalled; 30000 random vectors with stalls and gaps run clean, the
// back-pressure seen in their latency spread.
inline void expect_runs_bit_exact(Harness& h, const UnitModel& model, const std::vector<Vector>& vs,
                                  const std::string& what) {
  EXPECT_EQ(h.latency(), model.shape().latency) << what;
  EXPECT_EQ(unit_cost(model.config(), model.materials().size()).latency_cycles, model.shape().latency) << what;
  for (double stall : {0.0, 0.5}) {
    RunOptions o;
    o.stall = stall;
    o.gap = stall / 2;
    const RunResult r = h.run(list_source(vs), o);
    EXPECT_TRUE(r.ok()) << what << " directed, stall " << stall << "\n" << (r.first ? r.first->report() : "");
    EXPECT_EQ(r.outputs, vs.size()) << what;
  }
  RunOptions o;
  o.seed = 3;
  o.stall = 0.3;
  o.gap = 0.2;
  const std::uint64_t n = 30000;
  const RunResult r = h.run(random_source(model, 9, n), o);
  EXPECT_TRUE(r.ok()) << what << " random\n" << (r.first ? r.first->report() : "");
  EXPECT_EQ(r.outputs, n) << what;
  EXPECT_GT(r.latency_max, r.latency_min) << what << ": back-pressure stalled it";
}

}  // namespace lobefx::cosim::testing_cosim
