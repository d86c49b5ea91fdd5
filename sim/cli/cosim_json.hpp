#pragma once
// A co-simulation's result as JSON: `lobefx cosim --json` prints it, and
// `lobefx run` keeps it in summary.json ("cosim"); `lobefx merge` reads the
// JSON of a campaign's shards back and adds them up into the whole run's.
#include <nlohmann/json.hpp>
#include <string>

#include "cosim.hpp"

namespace lobefx::cli {

// {kind: "cosim", config, seed, jobs, vectors, mismatches, lost, extra,
// latency_cycles, cycles, busy_cycles, blocked_cycles, throughput,
// vectors_per_second, seconds, random_vectors, directed, directed_vectors,
// stall, gap, block_vectors, blocks, shard {index, count, first_block,
// end_block}} and, when one was found, first_mismatch {vector, block, cycle,
// trace, report, stage_at_fault, and with `unit_flags` (how `lobefx cosim`
// names the unit: --config NAME, --scene FILE, --rtl DIR --top M) a replay
// command: that block alone}; stage_mismatches, output_mismatches,
// stages_checked, directed_kinds {corner, rounding_half, ...: counts} and,
// when the watchdog fired, hang {cycle, block, vector, input_waiting, waited,
// valid, ready, trace, report}.
nlohmann::ordered_json cosim_json(const cosim::CosimResult& r, const std::string& unit_flags = "");

// The command that runs block `block` of r's campaign alone.
std::string cosim_replay(const cosim::CosimResult& r, const std::string& unit_flags, std::uint64_t block);

}  // namespace lobefx::cli
