#include "cosim_json.hpp"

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

nlohmann::ordered_json cosim_json(const cosim::CosimResult& r, const std::string& unit_flags) {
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
                                {"end_block", r.end_block}}}};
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
