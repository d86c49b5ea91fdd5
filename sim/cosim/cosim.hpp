#pragma once
// Co-simulation of the verilated RTL (hdl/) against the C++ golden model
// (core/fixed/unit_model.hpp), bit for bit, on every vector. The harness is
// built from parts (cosim_harness.hpp): driver, sink, scoreboard, stage probe.
//
// A Harness owns one verilated model of a unit (runtime_verilate.hpp: each
// verilated with its own prefix in a cache entry). Its driver presents vectors on a
// valid/ready input with gaps at a settable probability and random garbage on
// the payload while valid is low; its sink drops out_ready at a settable
// probability (back-pressure); zero_delay turns both off. The in-order
// scoreboard computes each accepted vector's expected output with the
// reference (by default UnitModel::eval) and fails on a mismatch, on an
// output with nothing expected (extra) and on expected outputs still missing
// when the run ends (lost). A reset in mid-stream drops what is in flight:
// the scoreboard forgets it too (counted in `flushed`). Where the RTL has
// lobefx_top's stage signals and the reference is the golden model, every
// stage's output is compared too, at each handshake between two stages,
// with the model's stage outputs of that vector (stage_outputs.hpp); a
// watchdog stops a run whose handshake stopped moving (Hang).
//
// Waveforms: RunOptions::trace_file records the whole run as FST; on the
// first mismatch, the run is replayed (it is deterministic in its seeds) with
// an FST written around that mismatch (mismatch_trace), and the RTL's stage
// outputs for the failing vector are captured for the report.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "edge_vectors.hpp"
#include "q_codes.hpp"
#include "unit_model.hpp"

namespace lobefx::cosim {

struct Vector {
  InputCodes in{};
  std::uint32_t material = 0;
  std::uint32_t n = 0;  // the per-pixel n code (per_pixel_n units; else 0)
};

// Fills v with vector number i; returns false when there are no more. A
// source must be a function of i (the harness fetches ahead, and re-reads a
// failing vector for its report).
using VectorSource = std::function<bool(std::uint64_t i, Vector& v)>;
// The expected output of a vector.
using Reference = std::function<UnitOutput(const Vector& v)>;

// How far a long co-simulation is (a line on standard error in the CLI).
struct Progress {
  std::uint64_t done = 0;   // vectors accepted so far
  std::uint64_t total = 0;  // all of them (0: not known)
  double seconds = 0;       // since the run started
  double rate() const { return seconds > 0 ? static_cast<double>(done) / seconds : 0; }
  double eta_seconds() const;  // < 0: not known
  // "1234567 / 2000000 vectors (61.7 %), 812k vectors/s, ETA 1 s"
  std::string line() const;
};
using ProgressFn = std::function<void(const Progress&)>;

struct RunOptions {
  std::uint64_t seed = 1;  // the driver's RNG: gaps, back-pressure, garbage
  double stall = 0;        // P(out_ready low) per cycle
  double gap = 0;          // P(no new input offered) per cycle
  bool zero_delay = false; // no gaps, no back-pressure
  bool garbage = true;     // random payload while in_valid is low
  int rand_reset = 0;      // Verilator +verilator+rand+reset+N: 0 zeros, 2 random initial state
  std::uint32_t rand_seed = 0;  // +verilator+seed+N (rand_reset = 2)
  int reset_cycles = 2;         // synchronous reset at the start
  // Reset in mid-stream: assert reset for reset_cycles just after the input
  // handshake of each of these vector indices.
  std::vector<std::uint64_t> reset_after;
  // FST of the whole run ("" none); a path that cannot be created is an
  // error before the run starts.
  std::string trace_file;
  // FST around the first mismatch ("" none); if it cannot be created then,
  // the report says so.
  std::string mismatch_trace;
  int trace_window = 40;        // cycles before and after it
  // FST of the cycles up to a hang ("" none; not written where it cannot be created).
  std::string hang_trace;
  std::uint64_t max_idle_cycles = 10000;  // drain limit after the last input
  // The watchdog: an input offered and not taken, or results expected and
  // none given, for latency + watchdog_cycles cycles in which out_ready was
  // high is a hang (RunResult::hang): the run stops there.
  std::uint64_t watchdog_cycles = 1000;
  // Compare every stage's output where the RTL has lobefx_top's stage
  // signals and the reference is the golden model (false: the outputs alone,
  // the baseline of bench_cosim's cost of the stage scoreboard).
  bool check_stages = true;
  // Called every progress_interval seconds of wall clock while the run goes
  // on (never for a shorter run); progress_total is Progress::total.
  ProgressFn progress;
  double progress_interval = 2.0;
  std::uint64_t progress_total = 0;
};

// Both sides' values of one vector, stage by stage.
struct Mismatch {
  std::uint64_t index = 0;  // vector number (in run_cosim: in the whole campaign)
  std::uint64_t block = 0;  // run_cosim: the block it is in (replay: --shard block/blocks)
  std::uint64_t cycle = 0;  // cycle of the handshake where it was seen
  // Where it was seen: -1 at the outputs (y, out); 0..4 at the output of a
  // stage (lobefx_top's q1/z1, t2, w3/z3, c4, y5), compared with the
  // model's on every vector when the RTL has those signals.
  int boundary = -1;
  Vector v;
  UnitOutput rtl, model;
  bool rtl_output_seen = true;  // false: its output handshake did not come (rtl is 0)
  std::string model_stages;  // UnitModel::trace of the vector
  std::string rtl_stages;    // the RTL's stage outputs for the vector (replay)
  // The first stage whose RTL value differs from the model's ("stage 3
  // (scale, lobefx_stage_scale): w rtl = ... model = ..."), or, where the
  // RTL's stages are not visible, what the outputs alone say.
  std::string stage_at_fault;
  std::string trace_file;    // FST written around it ("" none)
  std::string report() const;
};

// The watchdog fired: the handshake stopped moving.
struct Hang {
  std::uint64_t cycle = 0;   // the cycle it fired in
  std::uint64_t waited = 0;  // cycles with out_ready high and no progress
  bool input_waiting = false;  // a vector offered and not taken (else: results expected, none given)
  std::uint64_t vector = 0;  // the vector offered, or the oldest expected (in run_cosim: the campaign's number)
  std::uint64_t block = 0;   // run_cosim: its block
  // The stages holding valid data (lobefx_top's v1..v5 and out_valid) and
  // the ready chain (in_ready, r1..r5, out_ready) in that cycle ("v1=1 ...").
  std::string valid, ready;
  std::string trace_file;  // FST of the cycles up to it ("" none)
  std::string report() const;
};

struct RunResult {
  std::uint64_t vectors = 0;     // accepted by the RTL
  std::uint64_t outputs = 0;     // output handshakes
  // Vectors with any compared value that differs: a stage output or y, out.
  std::uint64_t mismatches = 0;
  std::uint64_t stage_mismatches = 0;   // of those, with a stage output that differs
  std::uint64_t output_mismatches = 0;  // of those, with y or out that differ
  bool stages_checked = false;  // every stage's output compared (the RTL's probe, the golden model)
  std::uint64_t lost = 0;
  std::uint64_t extra = 0;
  std::uint64_t flushed = 0;     // dropped by a mid-stream reset
  std::uint64_t latency_min = 0, latency_max = 0;  // input to output handshake
  std::uint64_t cycles = 0;      // simulated, including reset and the drain's watch
  // The workload's own span: from the first input handshake to the last
  // output handshake, both counted (what the cost model's cycles_for gives).
  std::uint64_t first_input_cycle = 0, last_output_cycle = 0;
  std::uint64_t busy_cycles() const {
    return outputs ? last_output_cycle - first_input_cycle + 1 : 0;
  }
  // Cycles with a result offered and refused (out_valid && !out_ready).
  std::uint64_t blocked_cycles = 0;
  double seconds = 0;
  std::optional<Mismatch> first;
  std::optional<Hang> hang;
  bool ok() const { return mismatches == 0 && lost == 0 && extra == 0 && !hang; }
};

class Harness {
 public:
  virtual ~Harness() = default;
  // The golden model of this configuration (rtl_config(name)).
  const UnitModel& model() const { return *model_; }
  const std::string& config() const { return config_; }
  virtual int latency() const = 0;  // lobefx_cfg_pkg::LATENCY as verilated
  // Whether the RTL has lobefx_top's stage signals (a user's RTL may not):
  // without them a mismatch report has the outputs but no stage values.
  virtual bool has_stage_probe() const = 0;
  // Runs a fresh model instance over the vectors of src, checked against
  // ref; an empty ref is the golden model (UnitModel::eval_batch, the same
  // bits as eval).
  virtual RunResult run(const VectorSource& src, const Reference& ref, const RunOptions& o) = 0;
  RunResult run(const VectorSource& src, const RunOptions& o);  // the golden model
  // The bare verilated model: vectors in, clock, no checking; returns cycles.
  virtual std::uint64_t run_bare(const std::vector<Vector>& vs) = 0;

 protected:
  Harness(std::string config, std::shared_ptr<const UnitModel> m)
      : config_(std::move(config)), model_(std::move(m)) {}
  std::string config_;
  std::shared_ptr<const UnitModel> model_;
};

// The named configurations (named_configs.hpp): default, narrow, minimal.
const std::vector<std::string>& configs();
// A harness for a named configuration (DomainError for an unknown name),
// verilated at run time like any unit (runtime_verilate.hpp) on first use,
// once per process. The golden model is built once per configuration and shared.
std::unique_ptr<Harness> make_harness(const std::string& config);
std::shared_ptr<const UnitModel> golden_model(const std::string& config);

// Seeded random vectors: unit N, H at an angle spread around each material's
// cutoff (most), any angle (some), raw random codes (some); materials uniform.
// Vector i depends on (seed, i) only, so any vector is replayable
// (random_vectors.hpp: how, and made in blocks).
VectorSource random_source(const UnitModel& m, std::uint64_t seed, std::uint64_t count);
Vector random_vector(const UnitModel& m, std::uint64_t seed, std::uint64_t i);
// The directed vectors of the unit (core/fixed/edge_vectors.hpp): the corners
// (x = 0, around the cutoff, t <= 0, the largest |N-H|, extreme codes) and
// the datapath's edges (every rounding's dropped bits at one half and one
// below, every table interval's ends, every saturation and clamp from both
// sides), each for every material (per-pixel: at the ends of its n range).
std::vector<Vector> directed_vectors(const UnitModel& m);
// Aiming at stage 1's values (core/fixed/q_codes.hpp).
using lobefx::codes_for_q;
using lobefx::codes_for_q_full;
using lobefx::q_full_window;
VectorSource list_source(std::vector<Vector> vs);

// lobefx cosim: a campaign of `vectors` random vectors, vector i from (seed,
// i), cut into blocks of kBlockVectors: block b holds vectors b K .. (b+1) K - 1
// (block 0 the directed corners first, with `directed`). Each block is an
// independent run on a fresh model: its own reset, its own gap, stall and
// garbage pattern (the driver seeded by (seed, b); block 0 by seed itself), so
// a block's counts do not depend on which thread, process or machine runs it.
// The jobs take blocks in turn; a shard I/N runs blocks [I nb / N, (I+1) nb / N)
// of the nb blocks (shards never overlap and together cover the campaign), and
// the counts of the shards add up to those of the whole run (lobefx merge).
// A mismatch's replay: the shard block/nb (that block alone).
inline constexpr std::uint64_t kBlockVectors = std::uint64_t{1} << 18;
// The default length of a command-line campaign (cosim --vectors, run's
// co-simulation): sized in time, about a second of the harness on one core
// (bench_cosim: ~5 M vectors/s), 16 blocks.
inline constexpr std::uint64_t kDefaultCampaignVectors = 16 * kBlockVectors;
std::uint64_t campaign_blocks(std::uint64_t vectors);  // nb: ceil(vectors / kBlockVectors)

struct CosimOptions {
  std::string config = "default";
  std::uint64_t vectors = 100000;  // random vectors of the whole campaign
  std::uint64_t seed = 1;
  double stall = 0;
  double gap = 0;
  int jobs = 1;
  // This process's share: shard shard_index of shard_count (0 of 1: all).
  std::uint64_t shard_index = 0, shard_count = 1;
  // Both are checked before the run: a given path that cannot be created
  // is an error (std::runtime_error naming it).
  std::string trace_file;      // the shard's first block only
  std::string mismatch_trace;  // default: lobefx_cosim_<config>_mismatch.fst
  std::string hang_trace;      // default: lobefx_cosim_<config>_hang.fst
  int rand_reset = 0;
  std::uint32_t rand_seed = 0;
  bool directed = false;  // job 0 runs directed_vectors() ahead of its random ones
  bool check_stages = true;  // RunOptions::check_stages
  // A unit that is not a named configuration (runtime_verilate.hpp): its
  // golden model and a factory of harnesses; unset: `config` names it.
  std::shared_ptr<const UnitModel> model;
  std::function<std::unique_ptr<Harness>()> make_harness;
  // All jobs together, every progress_interval seconds (none for a run
  // shorter than that).
  ProgressFn progress;
  double progress_interval = 2.0;
};
struct CosimResult {
  std::string config;
  std::uint64_t seed = 0;
  int jobs = 1;
  // The campaign and this run's part of it.
  std::uint64_t random_vectors = 0;    // CosimOptions::vectors
  std::uint64_t directed_vectors = 0;  // the corners, if this run holds block 0
  std::uint64_t directed_corners = 0;  // the campaign's corners (0 without `directed`)
  bool directed = false;
  double stall = 0, gap = 0;
  std::uint64_t shard_index = 0, shard_count = 1;
  std::uint64_t blocks = 0;                 // of the whole campaign
  std::uint64_t first_block = 0, end_block = 0;  // this run's: [first, end)
  std::uint64_t vectors = 0, mismatches = 0, lost = 0, extra = 0;
  std::uint64_t stage_mismatches = 0, output_mismatches = 0;  // RunResult's, summed
  bool stages_checked = false;
  // The directed vectors of this run by kind (EdgeKind's order; name(EdgeKind)).
  std::array<std::uint64_t, kEdgeKinds> directed_kinds{};
  std::uint64_t latency_cycles = 0;  // measured minimum (no stall: the pipeline depth)
  std::uint64_t unit_latency = 0;    // the golden model's pipeline depth (lobefx_cfg_pkg::LATENCY)
  std::uint64_t cycles = 0;          // summed over jobs
  std::uint64_t busy_cycles = 0;     // first input to last output, summed over jobs
  std::uint64_t blocked_cycles = 0;  // results refused by the sink, summed over jobs
  double throughput = 0;             // results per cycle
  double vectors_per_second = 0;     // wall clock, all jobs
  double seconds = 0;
  std::optional<Mismatch> first;
  std::optional<Hang> hang;  // the first block that hung (its waveform in hang_trace)
  bool ok() const { return mismatches == 0 && lost == 0 && extra == 0 && !hang; }
};
CosimResult run_cosim(const CosimOptions& o, const Reference* ref = nullptr);

}  // namespace lobefx::cosim
