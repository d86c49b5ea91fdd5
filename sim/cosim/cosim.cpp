#include "cosim.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "cosim_harness.hpp"
#include "random_vectors.hpp"
#include "runtime_verilate.hpp"
#include "domain.hpp"
#include "rtl_emit.hpp"

namespace lobefx::cosim {

const std::vector<std::string>& configs() { return rtl_config_names(); }

std::shared_ptr<const UnitModel> golden_model(const std::string& config) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const UnitModel>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(config);
  if (it != cache.end()) return it->second;
  auto m = std::make_shared<const UnitModel>(rtl_config(config));
  cache[config] = m;
  return m;
}

std::unique_ptr<Harness> make_harness(const std::string& config) { return named_unit(config)->make_harness(); }

RunResult Harness::run(const VectorSource& src, const RunOptions& o) {
  return run(src, Reference{}, o);  // empty: the golden model, in batch
}

std::string Mismatch::report() const {
  static const char* const boundary_names[5] = {"q1/z1", "t2", "w3/z3", "c4", "y5"};
  std::ostringstream o;
  o << "MISMATCH at vector " << index;
  if (boundary >= 0 && boundary < 5)
    o << " (a stage output, lobefx_top's " << boundary_names[boundary] << ", handshake in cycle " << cycle << ")\n";
  else
    o << " (output handshake in cycle " << cycle << ")\n";
  o << "  input: nx ny nz hx hy hz = " << v.in[0] << " " << v.in[1] << " " << v.in[2] << " "
    << v.in[3] << " " << v.in[4] << " " << v.in[5] << ", material " << v.material << ", n code " << v.n << "\n";
  if (rtl_output_seen) o << "  rtl:   y = " << rtl.y << " out = " << rtl.out << "\n";
  else o << "  rtl:   (its output did not come before the run ended)\n";
  o << "  model: y = " << model.y << " out = " << model.out << "\n"
    << "--- model stages (core/fixed/unit_model.hpp names) ---\n"
    << model_stages;
  if (!rtl_stages.empty()) o << "--- rtl stage outputs (lobefx_top q1 z1 t2 w3 z3 c4 y5) ---\n" << rtl_stages;
  if (!stage_at_fault.empty()) o << "--- first stage that differs: " << stage_at_fault << "\n";
  if (!trace_file.empty()) o << "--- waveform around it: " << trace_file << "\n";
  return o.str();
}

std::string Hang::report() const {
  std::ostringstream o;
  o << "HANG in cycle " << cycle << ": " << (input_waiting ? "vector " : "the result of vector ") << vector
    << (input_waiting ? " offered and not taken" : " expected and not given") << " for " << waited
    << " cycles with out_ready high\n"
    << "  valid: " << valid << "\n"
    << "  ready: " << ready << "\n";
  if (!trace_file.empty()) o << "--- waveform up to it: " << trace_file << "\n";
  return o.str();
}

Vector random_vector(const UnitModel& m, std::uint64_t seed, std::uint64_t i) {
  return RandomVectors(m, seed).at(i);
}

VectorSource random_source(const UnitModel& m, std::uint64_t seed, std::uint64_t count) {
  return RandomSource{std::make_shared<const RandomVectors>(m, seed), 0, count, nullptr};
}

VectorSource list_source(std::vector<Vector> vs) {
  auto p = std::make_shared<std::vector<Vector>>(std::move(vs));
  return [p](std::uint64_t i, Vector& v) {
    if (i >= p->size()) return false;
    v = (*p)[i];
    return true;
  };
}

std::vector<Vector> directed_vectors(const UnitModel& m) {
  std::vector<Vector> out;
  for (const EdgeVector& e : directed_edge_vectors(m)) out.push_back({e.in, e.material, e.n});
  return out;
}

double Progress::eta_seconds() const {
  if (total == 0 || done == 0 || seconds <= 0) return -1;
  return done >= total ? 0 : static_cast<double>(total - done) / rate();
}

std::string Progress::line() const {
  char b[160];
  const double r = rate();
  const char* unit = r >= 1e6 ? "M" : r >= 1e3 ? "k" : "";
  const double rs = r >= 1e6 ? r / 1e6 : r >= 1e3 ? r / 1e3 : r;
  std::string s = std::to_string(done);
  if (total > 0) {
    std::snprintf(b, sizeof b, " / %llu vectors (%.1f %%)", static_cast<unsigned long long>(total),
                  100.0 * static_cast<double>(done) / static_cast<double>(total));
    s += b;
  } else {
    s += " vectors";
  }
  std::snprintf(b, sizeof b, ", %.3g%s vectors/s", rs, unit);
  s += b;
  const double eta = eta_seconds();
  if (eta >= 0) {
    if (eta < 120) std::snprintf(b, sizeof b, ", ETA %.0f s", eta);
    else std::snprintf(b, sizeof b, ", ETA %.1f min", eta / 60);
    s += b;
  }
  return s;
}

std::uint64_t campaign_blocks(std::uint64_t vectors) { return (vectors + kBlockVectors - 1) / kBlockVectors; }

namespace {

// The driver's seed of block b: the campaign's seed for block 0 (a run of one
// block is the run it always was), a mix of (seed, b) for the others.
std::uint64_t block_seed(std::uint64_t seed, std::uint64_t b) {
  if (b == 0) return seed;
  detail::Rng r(seed ^ (b * 0xd1b54a32d192ed03ULL));
  return r.next();
}

}  // namespace

CosimResult run_cosim(const CosimOptions& o, const Reference* ref) {
  if (o.jobs < 1) throw DomainError("jobs", o.jobs, ">= 1");
  if (!(o.stall >= 0 && o.stall < 1)) throw DomainError("stall", o.stall, "0 <= P < 1");
  if (!(o.gap >= 0 && o.gap < 1)) throw DomainError("gap", o.gap, "0 <= P < 1");
  if (o.shard_count < 1 || o.shard_index >= o.shard_count)
    throw std::invalid_argument("run_cosim: shard " + std::to_string(o.shard_index) + "/" +
                                std::to_string(o.shard_count) + ": the index must be below the count");
  if (!o.model != !o.make_harness) throw std::invalid_argument("run_cosim: model and make_harness go together");
  // Waveform files that cannot be written: an error now, not after the run.
  if (!o.trace_file.empty()) detail::check_creatable(o.trace_file, "trace file");
  if (!o.mismatch_trace.empty()) detail::check_creatable(o.mismatch_trace, "mismatch trace file");
  if (!o.hang_trace.empty()) detail::check_creatable(o.hang_trace, "hang trace file");
  auto model = o.model ? o.model : golden_model(o.config);
  const std::uint64_t nb = campaign_blocks(o.vectors);
  const std::uint64_t b0 = o.shard_index * nb / o.shard_count, b1 = (o.shard_index + 1) * nb / o.shard_count;
  // The corners go first in block 0, and number every vector after them,
  // whether this shard holds block 0 or not.
  std::vector<Vector> directed;
  std::array<std::uint64_t, kEdgeKinds> kinds{};
  if (o.directed)
    for (const EdgeVector& e : directed_edge_vectors(*model)) {
      directed.push_back({e.in, e.material, e.n});
      ++kinds[static_cast<std::size_t>(e.kind)];
    }
  auto corners = std::make_shared<const std::vector<Vector>>(std::move(directed));
  const std::uint64_t d_all = corners->size();
  const std::uint64_t d = b0 == 0 && b1 > 0 ? d_all : 0;  // in this run
  auto gen = std::make_shared<const RandomVectors>(*model, o.seed);
  auto block_source = [&](std::uint64_t b) {
    const std::uint64_t lo = b * kBlockVectors, hi = std::min(o.vectors, lo + kBlockVectors);
    return RandomSource{gen, lo, hi - lo, b == 0 && d > 0 ? corners : nullptr};
  };
  // The campaign's number of a vector at position i of block b.
  auto global_index = [&](std::uint64_t b, std::uint64_t i) { return b == 0 ? i : d_all + b * kBlockVectors + i; };
  const std::string mismatch_trace =
      o.mismatch_trace.empty() ? "lobefx_cosim_" + o.config + "_mismatch.fst" : o.mismatch_trace;
  const std::string hang_trace = o.hang_trace.empty() ? "lobefx_cosim_" + o.config + "_hang.fst" : o.hang_trace;

  const std::uint64_t total = (b1 > b0 ? std::min(o.vectors, b1 * kBlockVectors) - b0 * kBlockVectors : 0) + d;
  const int J = static_cast<int>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(o.jobs, b1 - b0)));
  std::vector<RunResult> rs(b1 - b0);
  std::vector<std::string> errors(J);
  std::atomic<std::uint64_t> next{b0};
  const auto t0 = std::chrono::steady_clock::now();
  // Progress: after each block, at most once an interval.
  std::mutex progress_mu;
  std::uint64_t done = 0;
  auto last_progress = t0;
  auto block_done = [&](std::uint64_t vectors) {
    if (!o.progress) return;
    std::lock_guard<std::mutex> lock(progress_mu);
    done += vectors;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() < o.progress_interval) return;
    last_progress = now;
    Progress all;
    all.done = done;
    all.total = total;
    all.seconds = std::chrono::duration<double>(now - t0).count();
    o.progress(all);
  };
  auto options_of = [&](std::uint64_t b) {
    RunOptions ro;
    ro.seed = block_seed(o.seed, b);
    ro.stall = o.stall;
    ro.gap = o.gap;
    ro.rand_reset = o.rand_reset;
    ro.rand_seed = o.rand_seed + static_cast<std::uint32_t>(b);
    ro.check_stages = o.check_stages;
    return ro;
  };
  auto job = [&](int j) {
    try {
      auto h = o.make_harness ? o.make_harness() : make_harness(o.config);
      for (std::uint64_t b; (b = next++) < b1;) {
        RunOptions ro = options_of(b);
        if (b == b0) ro.trace_file = o.trace_file;
        const VectorSource src = block_source(b);
        rs[b - b0] = ref ? h->run(src, *ref, ro) : h->run(src, ro);
        block_done(rs[b - b0].vectors);
      }
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  };
  if (J == 1) {
    job(0);
  } else {
    std::vector<std::thread> ts;
    for (int j = 0; j < J; ++j) ts.emplace_back(job, j);
    for (auto& t : ts) t.join();
  }
  for (const auto& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
  CosimResult c;
  c.config = o.config;
  c.seed = o.seed;
  c.jobs = o.jobs;
  c.random_vectors = o.vectors;
  c.directed_vectors = d;
  c.directed_corners = d_all;
  c.unit_latency = static_cast<std::uint64_t>(model->shape().latency);
  if (d > 0) c.directed_kinds = kinds;
  c.directed = o.directed;
  c.stall = o.stall;
  c.gap = o.gap;
  c.shard_index = o.shard_index;
  c.shard_count = o.shard_count;
  c.blocks = nb;
  c.first_block = b0;
  c.end_block = b1;
  bool first_lat = true;
  for (std::uint64_t b = b0; b < b1; ++b) {
    const RunResult& r = rs[b - b0];
    c.vectors += r.vectors;
    c.mismatches += r.mismatches;
    c.stage_mismatches += r.stage_mismatches;
    c.output_mismatches += r.output_mismatches;
    c.stages_checked = c.stages_checked || r.stages_checked;
    c.lost += r.lost;
    c.extra += r.extra;
    c.cycles += r.cycles;
    c.busy_cycles += r.busy_cycles();
    c.blocked_cycles += r.blocked_cycles;
    if (r.outputs > 0 && (first_lat || r.latency_min < c.latency_cycles)) {
      c.latency_cycles = r.latency_min;
      first_lat = false;
    }
    const bool new_first = r.first && !c.first, new_hang = r.hang && !c.hang;
    if (new_first || new_hang) {
      // The first failing block again, now with the waveform around the
      // mismatch (or up to the hang) and the RTL's stages of the vector (a
      // deterministic replay).
      RunOptions ro = options_of(b);
      if (new_first) ro.mismatch_trace = mismatch_trace;
      if (new_hang) ro.hang_trace = hang_trace;
      auto h = o.make_harness ? o.make_harness() : make_harness(o.config);
      const VectorSource src = block_source(b);
      const RunResult again = ref ? h->run(src, *ref, ro) : h->run(src, ro);
      if (new_first) {
        c.first = again.first ? *again.first : *r.first;
        c.first->index = global_index(b, c.first->index);
        c.first->block = b;
      }
      if (new_hang) {
        c.hang = again.hang ? *again.hang : *r.hang;
        c.hang->vector = global_index(b, c.hang->vector);
        c.hang->block = b;
      }
    }
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.throughput = c.cycles ? static_cast<double>(c.vectors) / static_cast<double>(c.cycles) : 0;
  c.vectors_per_second = c.seconds > 0 ? static_cast<double>(c.vectors) / c.seconds : 0;
  return c;
}

}  // namespace lobefx::cosim
