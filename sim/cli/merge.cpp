#include "merge.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>

#include "cosim_json.hpp"
#include "merge_checks.hpp"
#include "merge_fields.hpp"

namespace lobefx::cli {
namespace {

using J = nlohmann::ordered_json;

// Keys that name the campaign: equal in every shard.
void same_campaign(const std::vector<MergeInput>& in, const std::vector<std::string>& keys,
                   const std::function<const J&(const MergeInput&)>& obj) {
  const J& ref = obj(in[0]);
  for (const auto& k : keys) {
    const J a = ref.contains(k) ? ref[k] : J();
    for (std::size_t i = 1; i < in.size(); ++i) {
      const J& o = obj(in[i]);
      const J b = o.contains(k) ? o[k] : J();
      if (a != b)
        throw MergeError(in[i].file + ": \"" + k + "\" = " + show(b) + ", but " + in[0].file + " has " + show(a) +
                         ": not shards of one campaign");
    }
  }
}

// The stage scoreboard's counts and the directed vectors by kind, summed
// (where the shards have them), stages_checked where any shard checked
// them, and the first hang (of the lowest block).
void merge_scoreboard(const std::vector<MergeInput>& in, J& out) {
  for (const char* k : {"stage_mismatches", "output_mismatches"}) {
    if (!in[0].json.contains(k)) continue;
    std::uint64_t sum = 0;
    for (const auto& m : in) {
      ShardFields(m, m.json).whole(k);
      sum = add_count(sum, m, k);
    }
    out[k] = sum;
  }
  if (in[0].json.contains("stages_checked")) {
    bool any = false;
    for (const auto& m : in) any = any || (m.json.contains("stages_checked") && m.json["stages_checked"] == true);
    out["stages_checked"] = any;
  }
  if (in[0].json.contains("directed_kinds") && in[0].json["directed_kinds"].is_object()) {
    J kinds = J::object();
    for (const auto& [k, v] : in[0].json["directed_kinds"].items()) {
      std::uint64_t sum = 0;
      for (const auto& m : in) {
        const std::uint64_t x = ShardFields(m, m.json).sub("directed_kinds").whole(k);
        if (__builtin_add_overflow(sum, x, &sum))
          throw MergeError(m.file + ": \"directed_kinds." + k + "\" takes the files' sum past 2^64 - 1");
      }
      kinds[k] = sum;
    }
    out["directed_kinds"] = kinds;
  }
  out.erase("hang");
  const J* hang = nullptr;
  for (const auto& m : in)
    if (m.json.contains("hang") &&
        (!hang || ShardFields(m, m.json).sub("hang").whole("block") < (*hang)["block"].get<std::uint64_t>()))
      hang = &m.json["hang"];
  if (hang) out["hang"] = *hang;
}

J merge_cosim(const std::vector<MergeInput>& in) {
  for (const auto& m : in) {
    const ShardFields f(m, m.json);
    const J& kind = f.need("kind", "lobefx cosim --json writes \"cosim\"");
    if (kind != "cosim") throw MergeError(m.file + ": \"kind\" = " + kind.dump() + ", but " + in[0].file + " is a cosim");
    for (const char* k : {"shard", "unit_hash", "rtl_hash"}) f.need(k, "lobefx cosim --json of this version writes it");
  }
  // One unit (by its hashes, wherever its scene or RTL is), one campaign.
  same_campaign(in,
                {"unit_hash", "rtl_hash", "top", "seed", "random_vectors", "directed", "directed_corners", "stall",
                 "gap", "block_vectors", "blocks", "unit_latency"},
                [](const MergeInput& m) -> const J& { return m.json; });
  const CosimCampaign campaign = check_cosim_campaign(in[0]);
  for (const auto& m : in) check_cosim_shard(m, campaign);
  const std::uint64_t blocks = campaign.blocks;
  // Each block in exactly one file.
  struct Range {
    std::uint64_t b0, b1;
    const MergeInput* m;
  };
  std::vector<Range> rs;
  for (const auto& m : in) {
    const J& s = m.json["shard"];
    rs.push_back({s["first_block"].get<std::uint64_t>(), s["end_block"].get<std::uint64_t>(), &m});
  }
  std::stable_sort(rs.begin(), rs.end(), [](const Range& a, const Range& b) { return a.b0 < b.b0; });
  std::uint64_t at = 0;
  const MergeInput* prev = nullptr;
  for (const auto& r : rs) {
    if (r.b0 == r.b1) continue;  // a shard with no block (more shards than blocks)
    if (r.b0 < at)
      throw MergeError(r.m->file + ": blocks " + std::to_string(r.b0) + ".." + std::to_string(std::min(at, r.b1) - 1) +
                       " are in " + prev->file + " too (the same shard twice, or shards of different N?)");
    if (r.b0 > at)
      throw MergeError("blocks " + std::to_string(at) + ".." + std::to_string(r.b0 - 1) +
                       " are in no file: a shard is missing (of " + std::to_string(blocks) + " blocks)");
    at = r.b1;
    prev = r.m;
  }
  if (at < blocks)
    throw MergeError("blocks " + std::to_string(at) + ".." + std::to_string(blocks - 1) +
                     " are in no file: a shard is missing (of " + std::to_string(blocks) + " blocks)");

  J out = in[0].json;
  std::uint64_t sums[8] = {};
  const char* summed[8] = {"vectors", "mismatches", "lost", "extra", "cycles",
                           "busy_cycles", "blocked_cycles", "directed_vectors"};
  double seconds = 0;
  std::optional<std::uint64_t> latency;
  std::uint64_t jobs = 0;
  const J* first = nullptr;
  std::uint64_t first_vector = 0;
  auto count = [](const MergeInput& m, const char* key) { return m.json[key].get<std::uint64_t>(); };
  for (const auto& m : in) {
    for (int k = 0; k < 8; ++k) sums[k] = add_count(sums[k], m, summed[k]);
    jobs = std::max(jobs, count(m, "jobs"));
    seconds += m.json["seconds"].get<double>();
    if (count(m, "vectors") > 0) {
      const std::uint64_t l = count(m, "latency_cycles");
      latency = latency ? std::min(*latency, l) : l;
    }
    if (m.json.contains("first_mismatch")) {
      const std::uint64_t v = m.json["first_mismatch"]["vector"].get<std::uint64_t>();
      if (!first || v < first_vector) {
        first = &m.json["first_mismatch"];
        first_vector = v;
      }
    }
  }
  for (int k = 0; k < 8; ++k) out[summed[k]] = sums[k];
  out["jobs"] = jobs;
  out["latency_cycles"] = latency.value_or(0);
  out["throughput"] = sums[4] ? static_cast<double>(sums[0]) / static_cast<double>(sums[4]) : 0.0;
  out["seconds"] = seconds;
  out["vectors_per_second"] = seconds > 0 ? static_cast<double>(sums[0]) / seconds : 0.0;
  out["shard"] = {{"index", 0},
                  {"count", 1},
                  {"first_block", 0},
                  {"end_block", blocks},
                  {"vectors_per_block", vectors_per_block(campaign.random_vectors, campaign.directed_corners, 0, blocks)}};
  out.erase("first_mismatch");
  if (first) out["first_mismatch"] = *first;
  merge_scoreboard(in, out);
  out["merged_files"] = in.size();
  return out;
}

J merge_quant(const std::vector<MergeInput>& in) {
  std::map<std::uint64_t, std::pair<J, const MergeInput*>> points;
  std::optional<std::uint64_t> total;
  std::vector<MergeInput> flat;  // one per point, for the campaign's keys
  for (const auto& m : in) {
    if (!m.json.is_array())
      throw MergeError(m.file + ": not a quant --grid --json array, but " + in[0].file + " is one");
    if (m.json.empty())
      throw MergeError(m.file + ": an empty grid (no points)");
    for (std::size_t at = 0; at < m.json.size(); ++at) {
      check_quant_point(m, at);
      const J& p = m.json[at];
      const std::uint64_t i = p["grid_index"].get<std::uint64_t>(), n = p["grid_points"].get<std::uint64_t>();
      if (total && n != *total)
        throw MergeError(m.file + ": \"grid_points\" = " + std::to_string(n) + ", but the other files have " +
                         std::to_string(*total) + ": not shards of one grid");
      total = n;
      if (i >= n)
        throw MergeError(m.file + ": \"grid_index\" = " + std::to_string(i) + " is not below grid_points = " +
                         std::to_string(n));
      if (const auto it = points.find(i); it != points.end())
        throw MergeError(m.file + ": grid point " + std::to_string(i) + " (n = " + show(p.value("n", J())) +
                         ", k = " + show(p.value("k", J())) + ") is in " + it->second.second->file +
                         " too (the same shard twice, or shards of different N?)");
      points.emplace(i, std::make_pair(p, &m));
      flat.push_back({m.file, p});
    }
  }
  same_campaign(flat, {"lobe", "mode", "input_bits", "y_frac", "samples", "seed", "unit_hash"},
                [](const MergeInput& m) -> const J& { return m.json; });
  std::string missing;
  for (std::uint64_t i = 0; i < *total; ++i)
    if (!points.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw MergeError("grid points " + missing + " (of " + std::to_string(*total) +
                     ") are in no file: a shard is missing");
  J out = J::array();
  for (auto& [i, p] : points) out.push_back(p.first);
  return out;
}

}  // namespace

nlohmann::ordered_json merge_shards(const std::vector<MergeInput>& in) {
  if (in.empty()) throw MergeError("no file to merge");
  return in[0].json.is_array() ? merge_quant(in) : merge_cosim(in);
}

}  // namespace lobefx::cli
