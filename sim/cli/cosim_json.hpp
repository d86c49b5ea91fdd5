#pragma once
// A co-simulation's result as JSON: `lobefx cosim --json` prints it, and
// `lobefx run` keeps it in summary.json ("cosim").
#include <nlohmann/json.hpp>

#include "cosim.hpp"

namespace lobefx::cli {

// {config, seed, jobs, vectors, mismatches, lost, extra, latency_cycles,
// cycles, busy_cycles, blocked_cycles, throughput, vectors_per_second} and,
// when one was found, first_mismatch {vector, cycle, trace, report}.
nlohmann::ordered_json cosim_json(const cosim::CosimResult& r);

}  // namespace lobefx::cli
