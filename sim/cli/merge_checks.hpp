#pragma once
// What lobefx merge recomputes of each shard before it adds anything up:
// the counts the campaign's parameters give exactly (a cosim shard's blocks,
// their vectors, the directed corners; a quant point's n and k), and the
// bounds every true count keeps (a run has at least a cycle per vector, no
// result sooner than the pipeline's depth, an RMS error at most the
// maximum). A MergeError names the file, the field and what it should be.
#include <cstdint>

#include "merge.hpp"

namespace lobefx::cli {

// A cosim campaign as one shard's file describes it.
struct CosimCampaign {
  std::uint64_t random_vectors = 0, blocks = 0, directed_corners = 0, unit_latency = 0;
  bool own_rtl = false;  // a user's RTL (--rtl): its latency may be anything
};

// The campaign's parameters of one file, checked against each other
// (blocks from random_vectors and block_vectors, corners only with directed).
CosimCampaign check_cosim_campaign(const MergeInput& m);

// The shard's own counts against its campaign: its blocks from shard.index
// and shard.count, its vectors, directed_vectors and vectors_per_block from
// those blocks, then the bounds of mismatches, lost, latency_cycles, cycles,
// busy_cycles, blocked_cycles, extra, first_mismatch, and throughput and
// vectors_per_second from the counts.
void check_cosim_shard(const MergeInput& m, const CosimCampaign& c);

// Point `at` (of m's array) of a quant grid: grid_points from its lobe, its
// n and k the grid's at grid_index, every error a number >= 0 (an RMS at
// most its maximum, each worst input's error the maximum).
void check_quant_point(const MergeInput& m, std::size_t at);

}  // namespace lobefx::cli
