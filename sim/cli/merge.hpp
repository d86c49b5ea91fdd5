#pragma once
// lobefx merge: the JSON of a campaign's shards (cosim --shard I/N --json,
// quant --grid --shard I/N --json) added up into the whole run's. The shards
// must be of one campaign (the same unit, seed, vectors, ... ) and together
// cover it exactly once; anything else is an error naming the file and key.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace lobefx::cli {

struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MergeInput {
  std::string file;  // named in errors
  nlohmann::ordered_json json;
};

// cosim: the counts summed (vectors, mismatches, lost, extra, cycles,
// busy_cycles, blocked_cycles, directed_vectors, seconds: process seconds),
// latency_cycles the least, throughput recomputed, vectors_per_second per
// process second, the shard the whole campaign, first_mismatch the one
// first in the campaign (its replay command kept), merged_files added.
// quant grids: the points in grid order. MergeError for shards of different
// campaigns (a cosim unit is its unit_hash and rtl_hash, not the path of its
// scene or RTL), shards that overlap, a campaign not covered, a shard whose
// counts do not add up (merge_checks.hpp) and sums past 2^64 - 1.
nlohmann::ordered_json merge_shards(const std::vector<MergeInput>& in);

}  // namespace lobefx::cli
