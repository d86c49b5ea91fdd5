#include "cosim_json.hpp"

namespace lobefx::cli {

nlohmann::ordered_json cosim_json(const cosim::CosimResult& r) {
  nlohmann::ordered_json j = {{"config", r.config},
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
                              {"vectors_per_second", r.vectors_per_second}};
  if (r.first)
    j["first_mismatch"] = {{"vector", r.first->index},
                           {"cycle", r.first->cycle},
                           {"trace", r.first->trace_file},
                           {"report", r.first->report()}};
  return j;
}

}  // namespace lobefx::cli
