#include "cosim_json.hpp"

#include <algorithm>

#include "domain.hpp"

namespace lobefx::cli {

std::string cosim_replay(const cosim::CosimResult& r, const std::string& unit_flags, std::uint64_t block) {
  std::string s = "lobefx cosim " + unit_flags + " --seed " + std::to_string(r.seed) + " --vectors " +
                  std::to_string(r.random_vectors);
  if (r.directed) s += " --directed";
  if (r.stall > 0) s += " --stall " + format_double(r.stall);
  if (r.gap > 0) s += " --gap " + format_double(r.gap);
  s += " --shard " + std::to_string(block) + "/" + std::to_string(r.blocks);
  return s;
}

std::uint64_t block_vector_count(std::uint64_t random_vectors, std::uint64_t directed_corners, std::uint64_t b) {
  const std::uint64_t lo = b * cosim::kBlockVectors;
  const std::uint64_t random = lo < random_vectors ? std::min(random_vectors - lo, cosim::kBlockVectors) : 0;
  return random + (b == 0 ? directed_corners : 0);
}

nlohmann::ordered_json vectors_per_block(std::uint64_t random_vectors, std::uint64_t directed_corners,
                                         std::uint64_t first, std::uint64_t end) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  if (random_vectors == 0) return runs;
  auto add = [&](std::uint64_t b0, std::uint64_t b1) {  // blocks [b0, b1), all of one count
    if (b0 >= b1) return;
    const std::uint64_t n = block_vector_count(random_vectors, directed_corners, b0);
    if (!runs.empty() && runs.back()["vectors"] == n)
      runs.back()["blocks"] = runs.back()["blocks"].get<std::uint64_t>() + (b1 - b0);
    else
      runs.push_back({{"blocks", b1 - b0}, {"vectors", n}});
  };
  // Only block 0 (the corners) and the last block (short) differ from a full one.
  const std::uint64_t last = cosim::campaign_blocks(random_vectors) - 1;
  add(first, std::min<std::uint64_t>(end, 1));
  add(std::max<std::uint64_t>(first, 1), std::min(end, last));
  add(std::max({first, last, std::uint64_t{1}}), end);
  return runs;
}

nlohmann::ordered_json cosim_json(const cosim::CosimResult& r, const std::string& unit_flags,
                                  const UnitIdentity& id) {
  nlohmann::ordered_json j = {{"kind", "cosim"},
                              {"config", r.config},
                              {"seed", r.seed},
                              {"jobs", r.jobs},
                              {"vectors", r.vectors},
                              {"mismatches", r.mismatches},
                              {"lost", r.lost},
                              {"extra", r.extra},
                              {"latency_cycles", r.latency_cycles},
                              {"cycles", r.cycles},
                              {"busy_cycles", r.busy_cycles},
                              {"blocked_cycles", r.blocked_cycles},
                              {"throughput", r.throughput},
                              {"vectors_per_second", r.vectors_per_second},
                              {"seconds", r.seconds},
                              {"random_vectors", r.random_vectors},
                              {"directed", r.directed},
                              {"directed_vectors", r.directed_vectors},
                              {"stall", r.stall},
                              {"gap", r.gap},
                              {"block_vectors", cosim::kBlockVectors},
                              {"blocks", r.blocks},
                              {"shard",
                               {{"index", r.shard_index},
                                {"count", r.shard_count},
                                {"first_block", r.first_block},
                                {"end_block", r.end_block},
                                {"vectors_per_block",
                                 vectors_per_block(r.random_vectors, r.directed_corners, r.first_block, r.end_block)}}},
                              {"directed_corners", r.directed_corners},
                              {"unit_latency", r.unit_latency}};
  if (!id.unit_hash.empty()) j["unit_hash"] = id.unit_hash;
  if (!id.rtl_hash.empty()) j["rtl_hash"] = id.rtl_hash;
  // The stage scoreboard, the directed vectors by kind and the watchdog.
  j["stage_mismatches"] = r.stage_mismatches;
  j["output_mismatches"] = r.output_mismatches;
  j["stages_checked"] = r.stages_checked;
  nlohmann::ordered_json kinds = nlohmann::ordered_json::object();
  for (int k = 0; k < kEdgeKinds; ++k) kinds[name(static_cast<EdgeKind>(k))] = r.directed_kinds[static_cast<std::size_t>(k)];
  j["directed_kinds"] = kinds;
  if (r.hang)
    j["hang"] = {{"cycle", r.hang->cycle},     {"block", r.hang->block},
                 {"vector", r.hang->vector},   {"input_waiting", r.hang->input_waiting},
                 {"waited", r.hang->waited},   {"valid", r.hang->valid},
                 {"ready", r.hang->ready},     {"trace", r.hang->trace_file},
                 {"report", r.hang->report()}};
  if (r.first) {
    j["first_mismatch"] = {{"vector", r.first->index},
                           {"block", r.first->block},
                           {"cycle", r.first->cycle},
                           {"trace", r.first->trace_file},
                           {"report", r.first->report()},
                           {"stage_at_fault", r.first->stage_at_fault}};
    if (!unit_flags.empty()) j["first_mismatch"]["replay"] = cosim_replay(r, unit_flags, r.first->block);
  }
  return j;
}

}  // namespace lobefx::cli
