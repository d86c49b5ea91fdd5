#pragma once
// A co-simulation's result as JSON: `lobefx cosim --json` prints it, and
// `lobefx run` keeps it in summary.json ("cosim"); `lobefx merge` reads the
// JSON of a campaign's shards back and adds them up into the whole run's.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "cosim.hpp"

namespace lobefx::cli {

// What makes two runs runs of one unit (a shard says which unit it ran):
// runtime_verilate's unit_hash() of the golden model (package and tables)
// and VerilatedUnit::rtl_hash() of the RTL verilated.
struct UnitIdentity {
  std::string unit_hash, rtl_hash;
};

// {kind: "cosim", config, seed, jobs, vectors, mismatches, lost, extra,
// latency_cycles, cycles, busy_cycles, blocked_cycles, throughput,
// vectors_per_second, seconds, random_vectors, directed, directed_vectors,
// stall, gap, block_vectors, blocks, shard {index, count, first_block,
// end_block, vectors_per_block}, directed_corners, unit_latency} with
// unit_hash and rtl_hash when `id` has them, and, when one was found,
// first_mismatch {vector, block, cycle, trace, report, stage_at_fault, and
// with `unit_flags` (how `lobefx cosim` names the unit: --config NAME,
// --scene FILE, --rtl DIR --top M) a replay command: that block alone};
// stage_mismatches, output_mismatches, stages_checked, directed_kinds
// {corner, rounding_half, ...: counts} and, when the watchdog fired, hang
// {cycle, block, vector, input_waiting, waited, valid, ready, trace, report}.
nlohmann::ordered_json cosim_json(const cosim::CosimResult& r, const std::string& unit_flags = "",
                                  const UnitIdentity& id = {});

// The command that runs block `block` of r's campaign alone.
std::string cosim_replay(const cosim::CosimResult& r, const std::string& unit_flags, std::uint64_t block);

// The vectors block b of a campaign holds (its random ones, and block 0 the
// directed corners first), from the campaign's parameters.
std::uint64_t block_vector_count(std::uint64_t random_vectors, std::uint64_t directed_corners, std::uint64_t b);
// Those of blocks [first, end) in runs: [{blocks, vectors}, ...] in block
// order, `blocks` consecutive blocks of `vectors` each (at most three runs:
// block 0, the full blocks, the last).
nlohmann::ordered_json vectors_per_block(std::uint64_t random_vectors, std::uint64_t directed_corners,
                                         std::uint64_t first, std::uint64_t end);

}  // namespace lobefx::cli
