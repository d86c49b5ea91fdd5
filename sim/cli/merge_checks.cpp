#include "merge_checks.hpp"

#include <algorithm>
#include <cmath>

#include "cosim.hpp"
#include "cosim_json.hpp"
#include "domain.hpp"
#include "flag_checks.hpp"
#include "merge_fields.hpp"
#include "quant_error.hpp"
#include "unit_config.hpp"

namespace lobefx::cli {
namespace {

using J = nlohmann::ordered_json;
constexpr std::uint64_t K = cosim::kBlockVectors;

std::string blocks_text(std::uint64_t b0, std::uint64_t b1) {
  return b1 > b0 ? "blocks " + std::to_string(b0) + ".." + std::to_string(b1 - 1) : "no block";
}

// x equals `want` to a few ulps (both computed by the same division).
bool same_ratio(double x, double want) { return std::fabs(x - want) <= 1e-12 * std::max(1.0, std::fabs(want)); }

}  // namespace

CosimCampaign check_cosim_campaign(const MergeInput& m) {
  const ShardFields f(m, m.json);
  CosimCampaign c;
  c.random_vectors = f.whole("random_vectors", 1, FlagLimits::kCosimCampaignMax, "cosim --vectors");
  f.whole("block_vectors", K, K, "the blocks of this version of lobefx");
  c.blocks = f.whole("blocks");
  if (c.blocks != cosim::campaign_blocks(c.random_vectors))
    f.refuse("blocks", "does not add up: \"random_vectors\" = " + std::to_string(c.random_vectors) + " make " +
                           std::to_string(cosim::campaign_blocks(c.random_vectors)) + " blocks of " +
                           std::to_string(K));
  const bool directed = f.boolean("directed");
  c.directed_corners = directed ? f.whole("directed_corners", 1, ShardFields::kAny, "\"directed\" runs the corners")
                                : f.whole("directed_corners", 0, 0, "no corners without \"directed\"");
  f.real("stall", 0, 0.99, "cosim --stall");
  f.real("gap", 0, 0.99, "cosim --gap");
  c.unit_latency = f.whole("unit_latency", 1, ShardFields::kAny, "a pipeline's depth");
  c.own_rtl = f.has("rtl");
  return c;
}

void check_cosim_shard(const MergeInput& m, const CosimCampaign& c) {
  const ShardFields f(m, m.json);
  const ShardFields s = f.sub("shard");
  // Its blocks: those of shard index/count (cosim.hpp), nothing else.
  const std::uint64_t count = s.whole("count", 1, FlagLimits::kShardsMax, "cosim --shard I/N: N");
  const std::uint64_t index = s.whole("index", 0, count - 1, "below \"shard.count\"");
  const std::uint64_t b0 = s.whole("first_block"), b1 = s.whole("end_block");
  const std::uint64_t e0 = index * c.blocks / count, e1 = (index + 1) * c.blocks / count;
  if (b0 != e0 || b1 != e1)
    f.fail("\"shard.index\" = " + std::to_string(index) + " and \"shard.count\" = " + std::to_string(count) +
           " give blocks [" + std::to_string(e0) + ", " + std::to_string(e1) + ") of the campaign's " +
           std::to_string(c.blocks) + ", but \"shard.first_block\", \"shard.end_block\" are [" + std::to_string(b0) +
           ", " + std::to_string(b1) + "): does not add up");
  const std::string blocks = blocks_text(b0, b1);

  // Its vectors: those of its blocks, the corners with block 0.
  const std::uint64_t dv = f.whole("directed_vectors");
  const std::uint64_t want_dv = b0 == 0 && b1 > 0 ? c.directed_corners : 0;
  if (dv != want_dv)
    f.refuse("directed_vectors", "does not add up: " + blocks + " hold " + std::to_string(want_dv) +
                                     " of the campaign's " + std::to_string(c.directed_corners) +
                                     " directed corners (\"directed_corners\"; all in block 0)");
  const std::uint64_t random = b1 > b0 ? std::min(c.random_vectors, b1 * K) - b0 * K : 0;
  const std::uint64_t v = f.whole("vectors");
  if (v != random + dv)
    f.refuse("vectors", "does not add up: " + blocks + " of the campaign hold " + std::to_string(random + dv) + " (" +
                            std::to_string(random) + " random, " + std::to_string(dv) + " directed)");
  const J runs = vectors_per_block(c.random_vectors, c.directed_corners, b0, b1);
  // (compared as unordered objects: the order of a run's keys is no count)
  if (nlohmann::json(s.need("vectors_per_block", "the vectors of each of its blocks")) != nlohmann::json(runs))
    s.refuse("vectors_per_block", "does not add up: " + blocks + " hold " + runs.dump());

  // The bounds of what was measured.
  const std::uint64_t lost = f.whole("lost", 0, v, "at most \"vectors\"");
  const std::uint64_t mismatches =
      f.whole("mismatches", 0, v - lost, "at most \"vectors\" less \"lost\": a result that differs came out");
  std::uint64_t latency = f.whole("latency_cycles");
  if (lost < v && !c.own_rtl)  // some result came out, of lobefx's pipeline
    latency = f.whole("latency_cycles", c.unit_latency, ShardFields::kAny,
                      "\"unit_latency\": no result comes out sooner than the pipeline's depth");
  const std::uint64_t busy = f.whole("busy_cycles");
  if (lost == 0 && v > 0) {
    // Each block's span holds each of its inputs (one a cycle) and the last one's latency.
    std::uint64_t span = 0;
    const bool big = __builtin_mul_overflow(b1 - b0, latency, &span) || __builtin_add_overflow(span, v, &span);
    if (big || busy < span)
      f.refuse("busy_cycles", "is out of range; allowed: >= " + (big ? std::string("2^64") : std::to_string(span)) +
                                  " (\"vectors\" and \"latency_cycles\" per block: a block's span holds a cycle per "
                                  "input and the last result's latency)");
  }
  const std::uint64_t cycles =
      f.whole("cycles", std::max(busy, v), ShardFields::kAny,
              "at least \"busy_cycles\" and \"vectors\": a run's cycles hold its span, and an input a cycle");
  f.whole("latency_cycles", 0, cycles, "at most \"cycles\"");
  f.whole("blocked_cycles", 0, cycles, "at most \"cycles\"");
  f.whole("extra", 0, cycles, "at most \"cycles\": a result a cycle");
  f.whole("jobs", 1, static_cast<std::uint64_t>(FlagLimits::kJobsMax), "cosim --jobs");
  const double throughput = f.real("throughput");
  const double want_t = cycles ? static_cast<double>(v) / static_cast<double>(cycles) : 0.0;
  if (!same_ratio(throughput, want_t))
    f.refuse("throughput", "does not add up: \"vectors\" / \"cycles\" = " + format_double(want_t));
  const double seconds = f.real("seconds", 0);
  const double vps = f.real("vectors_per_second");
  const double want_vps = seconds > 0 ? static_cast<double>(v) / seconds : 0.0;
  if (!same_ratio(vps, want_vps))
    f.refuse("vectors_per_second", "does not add up: \"vectors\" / \"seconds\" = " + format_double(want_vps));

  // The first mismatch: one of the file's, in the block it names.
  if (!f.has("first_mismatch")) {
    if (mismatches > 0) f.refuse("mismatches", "has no \"first_mismatch\" (cosim --json writes the first)");
    return;
  }
  if (mismatches == 0) f.fail("\"first_mismatch\" is there, but \"mismatches\" = 0");
  const ShardFields fm = f.sub("first_mismatch");
  const std::uint64_t b = fm.whole("block", b0, b1 - 1, "the file's " + blocks);
  const std::uint64_t lo = b == 0 ? 0 : c.directed_corners + b * K;
  const std::uint64_t hi = c.directed_corners + std::min(c.random_vectors, (b + 1) * K) - 1;
  fm.whole("vector", lo, hi, "the vectors of block " + std::to_string(b));
}

void check_quant_point(const MergeInput& m, std::size_t at) {
  const ShardFields f(m, m.json[at], "[" + std::to_string(at) + "]");
  if (!m.json[at].is_object()) f.fail("\"[" + std::to_string(at) + "]\" is not a grid point (an object)");
  f.need("unit_hash", "lobefx quant --grid --json of this version writes it");
  const std::string lobe = f.text("lobe");
  std::string kinds;
  bool known = false;
  for (const Lobe l : all_kinds()) {
    kinds += std::string(kinds.empty() ? "" : ", ") + "\"" + name(l) + "\"";
    known |= lobe == name(l);
  }
  if (!known) f.refuse("lobe", "is out of range; allowed: " + kinds);
  const std::string mode = f.text("mode");
  if (mode != "chord" && mode != "dot") f.refuse("mode", "is out of range; allowed: \"chord\", \"dot\"");
  const std::vector<MaterialSpec> grid = quant_grid(parse_lobe(lobe));
  const std::uint64_t points = f.whole("grid_points", grid.size(), grid.size(), "the " + lobe + " grid's points");
  const std::uint64_t i = f.whole("grid_index", 0, points - 1, "below \"grid_points\"");
  const double n = f.real("n");
  const std::uint64_t k = f.whole("k");
  if (n != grid[i].n || k != static_cast<std::uint64_t>(grid[i].k))
    f.refuse("n", "and " + f.name("k") + " = " + std::to_string(k) + " do not add up: grid point " + std::to_string(i) +
                      " of the " + lobe + " grid is n = " + format_double(grid[i].n) +
                      ", k = " + std::to_string(grid[i].k));
  f.whole("samples", 1, FlagLimits::kQuantSamplesMax, "quant --samples");
  f.whole("input_bits", 4, 30, "quant --input-bits");
  f.whole("y_frac");
  f.whole("seed");
  for (const std::string e : {"arith", "datapath", "e2e"}) {
    const double max = f.real(e + "_max_ulp", 0, std::numeric_limits<double>::infinity(), "an error in ulps");
    f.real(e + "_rms_ulp", 0, max * (1 + 1e-12),
           "at most " + f.name(e + "_max_ulp") + ": a root mean square is at most the maximum");
    const std::string worst = e == "e2e" ? "worst" : "worst_" + e;
    const ShardFields w = f.sub(worst);
    if (w.real("ulp") != max)
      w.refuse("ulp", "does not add up: the worst input's error is the maximum, " + f.name(e + "_max_ulp") + " = " +
                          format_double(max));
    if (w.real("n") != n || w.whole("k") != k) w.refuse("n", "and k do not add up: they are the point's");
  }
  for (const char* r : {"model_max_rel", "norm_max_rel", "norm_max_rel_y"})
    f.real(r, 0, std::numeric_limits<double>::infinity(), "a relative error");
}

}  // namespace lobefx::cli
