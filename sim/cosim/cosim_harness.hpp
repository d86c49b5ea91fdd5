#pragma once
// The harness of one verilated unit, from parts (included by cosim_plugin.cpp
// with the unit's verilated model V):
//
//   tick()      one clock cycle: the low phase evaluated and dumped, the
//               caller's look at the signals before the edge, the high phase
//               evaluated and dumped; the bare run ticks too
//   Driver      offers vectors on the valid/ready input with gaps, holds an
//               offered vector until it is taken, random garbage on the
//               payload while valid is low; the expected outputs computed
//               ahead in chunks (the golden model in batch)
//   Sink        drops out_ready at a probability (back-pressure)
//   Scoreboard  in-order compare of every output with the vector accepted
//               longest ago; lost, extra, latency
//   StageProbe  the RTL's stage outputs of one vector (for a mismatch report):
//               the k-th handshake between two stages since the last reset
//               carries the k-th vector accepted since then
//
// Driver and Sink draw from one RNG, in a fixed order per cycle (gap,
// garbage, stall), so that a run is a function of its seed.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <verilated.h>
#include <verilated_fst_c.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cosim.hpp"
#include "random_vectors.hpp"
#include "rtl_emit.hpp"

// The top module's name (its internal signals are <top>__DOT__<name> in
// the verilated root) and whether it has lobefx_top's stage signals; the
// plugin build sets both (runtime_verilate.cpp).
#ifndef LOBEFX_VL_TOP
#define LOBEFX_VL_TOP lobefx_top
#endif
#ifndef LOBEFX_STAGE_PROBE
#define LOBEFX_STAGE_PROBE 1
#endif
#define LOBEFX_SIG_CAT2(a, b) a##__DOT__##b
#define LOBEFX_SIG_CAT(a, b) LOBEFX_SIG_CAT2(a, b)
#define LOBEFX_SIG(name) LOBEFX_SIG_CAT(LOBEFX_VL_TOP, name)

namespace lobefx::cosim::detail {

// splitmix64: the driver's fast, seedable RNG.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // true with probability p (on = p > 0; off: never, without drawing).
  bool chance(bool on, std::uint64_t threshold) { return on && next() < threshold; }
};
inline std::uint64_t threshold_of(double p) {
  if (p <= 0) return 0;
  if (p >= 1) return ~std::uint64_t{0};
  return static_cast<std::uint64_t>(p * 18446744073709551616.0);
}

// "" when a file can be written at path (created if absent, then removed
// again; an existing file is left as it is), else why not.
inline std::string cannot_create(const std::string& path) {
  struct stat st{};
  const bool existed = ::stat(path.c_str(), &st) == 0;
  if (existed && S_ISDIR(st.st_mode)) return "it is a directory";
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  if (!existed) ::unlink(path.c_str());
  return "";
}
inline void check_creatable(const std::string& path, const char* what) {
  if (const std::string why = cannot_create(path); !why.empty())
    throw std::runtime_error(std::string("cannot create the ") + what + " " + path + ": " + why);
}

// The input pins of lobefx_top.
template <class V>
void set_payload(V& top, const Vector& v, std::int64_t mask) {
  top.in_nx = static_cast<std::uint32_t>(v.in[0] & mask);
  top.in_ny = static_cast<std::uint32_t>(v.in[1] & mask);
  top.in_nz = static_cast<std::uint32_t>(v.in[2] & mask);
  top.in_hx = static_cast<std::uint32_t>(v.in[3] & mask);
  top.in_hy = static_cast<std::uint32_t>(v.in[4] & mask);
  top.in_hz = static_cast<std::uint32_t>(v.in[5] & mask);
  top.in_mat = v.material;
  top.in_n = v.n;
}

// One clock cycle: clk low, evaluated and dumped at 2 cycle; between(), the
// caller's look at the settled signals before the rising edge; clk high,
// evaluated and dumped at 2 cycle + 1. fst may be null; dump_from/to bound
// the dumped cycles.
struct Waves {
  VerilatedFstC* fst = nullptr;
  std::uint64_t from = 0, to = ~std::uint64_t{0};
  void dump(std::uint64_t cycle, std::uint64_t t) const {
    if (fst && cycle >= from && cycle <= to) fst->dump(t);
  }
};
template <class V, class Between>
void tick(V& top, std::uint64_t cycle, const Waves& w, Between&& between) {
  top.clk = 0;
  top.eval();
  w.dump(cycle, 2 * cycle);
  between();
  top.clk = 1;
  top.eval();
  w.dump(cycle, 2 * cycle + 1);
}
// The same with nothing dumped.
template <class V, class Between>
void tick(V& top, Between&& between) {
  top.clk = 0;
  top.eval();
  between();
  top.clk = 1;
  top.eval();
}

// Offers the source's vectors, one held until it is taken, with a gap
// (nothing offered) at probability gap per cycle, and garbage on the payload
// while valid is low. Vectors are fetched and their expected outputs
// computed in chunks ahead (ref, or the golden model in batch when ref is
// empty), held as UnitModel::eval_batch takes them (structure of arrays);
// the seeded random source fills a chunk in one call. Per vector the
// scoreboard's cost is a push and a compare.
class Driver {
 public:
  Driver(const VectorSource& src, const Reference& ref, const UnitModel& model, Rng& rng, double gap,
         bool garbage)
      : src_(src), random_(src.target<RandomSource>()), ref_(ref), model_(model), rng_(rng), gap_on_(gap > 0),
        t_gap_(threshold_of(gap)), garbage_(garbage), mask_((std::int64_t{1} << model.config().input_bits) - 1),
        mat_mask_((1u << rtl_material_index_bits(model.materials().size())) - 1) {}

  // The inputs of this cycle (nothing new while in reset).
  template <class V>
  [[gnu::always_inline]] void drive(V& top, bool in_reset) {
    if (!have_ && !src_done_ && !in_reset && !rng_.chance(gap_on_, t_gap_)) {
      if (pos_ == len_ && !exhausted_) refill();
      if (pos_ < len_) {
        have_ = true;
      } else {
        src_done_ = true;
      }
    }
    if (have_) {
      // All read before any pin is written: a narrow unit's pins are bytes,
      // and a byte store may alias anything, so each would read pos_ and the
      // arrays again.
      const std::size_t p = pos_;
      const auto m = static_cast<std::uint32_t>(mask_);
      const std::uint32_t nx = static_cast<std::uint32_t>(c_[0][p]) & m, ny = static_cast<std::uint32_t>(c_[1][p]) & m,
                          nz = static_cast<std::uint32_t>(c_[2][p]) & m, hx = static_cast<std::uint32_t>(c_[3][p]) & m,
                          hy = static_cast<std::uint32_t>(c_[4][p]) & m, hz = static_cast<std::uint32_t>(c_[5][p]) & m;
      const std::uint32_t mat = mat_[p], n = n_[p];
      top.in_valid = 1;
      top.in_nx = nx;
      top.in_ny = ny;
      top.in_nz = nz;
      top.in_hx = hx;
      top.in_hy = hy;
      top.in_hz = hz;
      top.in_mat = mat;
      top.in_n = n;
      return;
    }
    top.in_valid = 0;
    if (garbage_) {
      const std::uint64_t g = rng_.next(), g2 = rng_.next();
      top.in_nx = static_cast<std::uint32_t>(g & mask_);
      top.in_ny = static_cast<std::uint32_t>((g >> 20) & mask_);
      top.in_nz = static_cast<std::uint32_t>((g >> 40) & mask_);
      top.in_hx = static_cast<std::uint32_t>(g2 & mask_);
      top.in_hy = static_cast<std::uint32_t>((g2 >> 20) & mask_);
      top.in_hz = static_cast<std::uint32_t>((g2 >> 40) & mask_);
      top.in_mat = static_cast<std::uint32_t>(g2 >> 60) & mat_mask_;
    }
  }
  // The offered vector was taken: its index and expected output.
  std::uint64_t take(UnitOutput& expected) {
    expected = UnitOutput{y_[pos_], out_[pos_]};
    ++pos_;
    have_ = false;
    return next_index_++;
  }
  std::uint64_t next_index() const { return next_index_; }
  // Nothing offered and nothing more to offer.
  bool done() const { return src_done_ && !have_; }

 private:
  static constexpr std::size_t kChunk = 256;
  VectorsSoA soa() { return {{c_[0], c_[1], c_[2], c_[3], c_[4], c_[5]}, mat_, n_}; }
  Vector vector_at(std::size_t i) const {
    Vector v;
    for (int j = 0; j < 6; ++j) v.in[j] = c_[j][i];
    v.material = mat_[i];
    v.n = n_[i];
    return v;
  }
  [[gnu::noinline]] void refill() {
    // Vectors next_index_ + i go to element i (the chunk starts where the
    // last one ended: pos_ == len_).
    pos_ = 0;
    len_ = 0;
    if (random_) {  // the seeded random vectors: a chunk in one call
      len_ = random_->fill(next_index_, kChunk, soa());
    } else {
      Vector v;
      while (len_ < kChunk && src_(next_index_ + len_, v)) {
        for (int j = 0; j < 6; ++j) c_[j][len_] = static_cast<std::int32_t>(v.in[j]);
        mat_[len_] = static_cast<std::uint16_t>(v.material);
        n_[len_] = v.n;
        ++len_;
      }
    }
    exhausted_ = len_ < kChunk;
    if (ref_) {
      for (std::size_t i = 0; i < len_; ++i) {
        const UnitOutput u = ref_(vector_at(i));
        y_[i] = u.y;
        out_[i] = u.out;
      }
    } else if (len_ > 0) {
      const InputBatch b{c_[0], c_[1], c_[2], c_[3], c_[4], c_[5], mat_, len_, n_};
      model_.eval_batch(b, y_, out_);
    }
  }

  const VectorSource& src_;
  const RandomSource* random_;  // src_'s target when it is one
  const Reference& ref_;
  const UnitModel& model_;
  Rng& rng_;
  bool gap_on_;
  std::uint64_t t_gap_;
  bool garbage_;
  std::int64_t mask_;
  std::uint32_t mat_mask_;
  std::int32_t c_[6][kChunk];
  std::uint16_t mat_[kChunk];
  std::uint32_t n_[kChunk];
  std::int64_t y_[kChunk], out_[kChunk];
  std::size_t pos_ = 0, len_ = 0;
  bool exhausted_ = false, have_ = false, src_done_ = false;
  std::uint64_t next_index_ = 0;
};

// Drops out_ready at probability stall per cycle.
class Sink {
 public:
  Sink(Rng& rng, double stall) : rng_(rng), on_(stall > 0), t_(threshold_of(stall)) {}
  bool ready() { return !rng_.chance(on_, t_); }

 private:
  Rng& rng_;
  bool on_;
  std::uint64_t t_;
};

// The in-order queue of expected outputs: a ring that grows when full (it
// never holds more than the pipeline's register stages).
struct Expected {
  std::uint64_t index;
  std::uint64_t cycle;
  UnitOutput out;
};
class Ring {
 public:
  Ring() : buf_(64) {}
  bool empty() const { return head_ == tail_; }
  std::size_t size() const { return static_cast<std::size_t>(tail_ - head_); }
  const Expected& front() const { return buf_[head_ & (buf_.size() - 1)]; }
  void pop_front() { ++head_; }
  void clear() { head_ = tail_; }
  void push_back(const Expected& e) {
    if (size() == buf_.size()) [[unlikely]]
      grow();
    buf_[tail_++ & (buf_.size() - 1)] = e;
  }

 private:
  [[gnu::noinline]] void grow() {
    std::vector<Expected> b(2 * buf_.size());
    for (std::uint64_t i = head_; i != tail_; ++i) b[i & (b.size() - 1)] = buf_[i & (buf_.size() - 1)];
    buf_.swap(b);
  }
  std::vector<Expected> buf_;
  std::uint64_t head_ = 0, tail_ = 0;
};

// Every output against the vector accepted longest ago; the counts and the
// first mismatch go into the run's result.
class Scoreboard {
 public:
  Scoreboard(RunResult& r, const VectorSource& src, const UnitModel& model) : r_(r), src_(src), model_(model) {}
  void accepted(std::uint64_t index, std::uint64_t cycle, const UnitOutput& expected) {
    if (r_.vectors == 0) r_.first_input_cycle = cycle;
    q_.push_back(Expected{index, cycle, expected});
    ++r_.vectors;
  }
  void output(std::uint64_t cycle, const UnitOutput& got) {
    ++r_.outputs;
    r_.last_output_cycle = cycle;
    if (q_.empty()) [[unlikely]] {
      ++r_.extra;
      return;
    }
    const Expected& e = q_.front();
    const std::uint64_t lat = cycle - e.cycle;
    if (r_.outputs == 1 || lat < r_.latency_min) r_.latency_min = lat;
    if (lat > r_.latency_max) r_.latency_max = lat;
    if (got.y != e.out.y || got.out != e.out.out) [[unlikely]]
      mismatch(e, cycle, got);
    q_.pop_front();
  }
  // A reset drops what is in flight: forgotten here too.
  void flush() {
    r_.flushed += q_.size();
    q_.clear();
  }
  bool waiting() const { return !q_.empty(); }
  void finish() { r_.lost = q_.size(); }

 private:
  // Out of line: the compare above stays small enough to be inlined in the
  // cycle loop.
  [[gnu::noinline, gnu::cold]] void mismatch(const Expected& e, std::uint64_t cycle, const UnitOutput& got) {
    if (!r_.first) {
      Mismatch m;
      m.index = e.index;
      m.cycle = cycle;
      src_(e.index, m.v);  // sources are functions of the index
      m.rtl = got;
      m.model = e.out;
      m.model_stages = to_string(model_.trace(m.v.in, m.v.material, m.v.n));
      r_.first = m;
    }
    ++r_.mismatches;
  }

  RunResult& r_;
  const VectorSource& src_;
  const UnitModel& model_;
  Ring q_;
};

// The RTL's stage outputs of vector `watch`, read at each handshake between
// two stages of lobefx_top (the signals it marks public_flat_rd).
struct RtlStages {
  bool visible = LOBEFX_STAGE_PROBE;  // the RTL has the signals
  bool q_seen = false, t_seen = false, w_seen = false, c_seen = false, y_seen = false;
  std::uint64_t q = 0, t_le0 = 0, theta2 = 0, w = 0, zero3 = 0, c = 0, y5 = 0;
  std::string str() const {
    if (!visible)
      return "(not visible: the top module has not lobefx_top's stage signals v1..v5, q1, t2, w3, c4, y5)\n";
    std::ostringstream o;
    auto line = [&](const char* n, bool seen, std::uint64_t v) {
      o << n << " = ";
      if (seen) o << v << " (0x" << std::hex << v << std::dec << ")\n";
      else o << "(not captured)\n";
    };
    line("q", q_seen, q);
    line("t_le0", q_seen, t_le0);
    line("theta2", t_seen, theta2);
    line("w", w_seen, w);
    line("t_le0|cut", w_seen, zero3);
    line("c", c_seen, c);
    line("y (power stage)", y_seen, y5);
    return o.str();
  }
};

// The first stage at fault: the first RTL stage value (top-down) that
// differs from the model's; with no stage values, what the outputs say.
inline std::string stage_at_fault(const RtlStages* st, const StageTrace& t, const UnitOutput& rtl) {
  auto differs = [](const char* stage, const char* name, std::uint64_t r, std::int64_t m) {
    return std::string(stage) + ": " + name + " rtl = " + std::to_string(r) + ", model = " + std::to_string(m);
  };
  if (st && st->visible) {
    const bool z1 = t.t_le0 || t.q_hi, z3 = z1 || t.cut;
    if (!st->q_seen) return "(the RTL's stage 1 output was not captured)";
    if (st->q != static_cast<std::uint64_t>(t.q)) return differs("stage 1 (q, lobefx_stage_q)", "q", st->q, t.q);
    if (st->t_le0 != static_cast<std::uint64_t>(z1))
      return differs("stage 1 (q, lobefx_stage_q)", "t_le0|q_hi", st->t_le0, z1);
    // A lut unit's stage 2 (lobefx_stage_lut) gives y itself (y5).
    if (t.lut) {
      if (!st->y_seen) return "(the RTL's stage 2 output was not captured)";
      if (st->y5 != static_cast<std::uint64_t>(t.y)) return differs("stage 2 (lut, lobefx_stage_lut)", "y", st->y5, t.y);
    } else {
    if (!st->t_seen) return "(the RTL's stage 2 output was not captured)";
    if (st->theta2 != static_cast<std::uint64_t>(t.theta2))
      return differs("stage 2 (angle, lobefx_stage_angle)", "theta2", st->theta2, t.theta2);
    if (!st->w_seen) return "(the RTL's stage 3 output was not captured)";
    if (st->w != static_cast<std::uint64_t>(t.w)) return differs("stage 3 (scale, lobefx_stage_scale)", "w", st->w, t.w);
    if (st->zero3 != static_cast<std::uint64_t>(z3))
      return differs("stage 3 (scale, lobefx_stage_scale)", "t_le0|q_hi|cut", st->zero3, z3);
    if (!st->c_seen) return "(the RTL's stage 4 output was not captured)";
    // A Blinn unit's stage 4 is lobefx_stage_exp: c4 and y5 are both its output.
    const char* s4 = t.blinn ? "stage 4 (exp, lobefx_stage_exp)" : "stage 4 (cos, lobefx_stage_cos)";
    if (st->c != static_cast<std::uint64_t>(t.c)) return differs(s4, "c", st->c, t.c);
    if (!st->y_seen) return "(the RTL's stage 5 output was not captured)";
    if (st->y5 != static_cast<std::uint64_t>(t.y))
      return differs(t.blinn ? s4 : "stage 5 (power, lobefx_stage_power)", "y", st->y5, t.y);
    }
    if (rtl.y != t.y) return differs("stage 6 (normalise, lobefx_stage_norm)", "y (passed through)", rtl.y, t.y);
    return differs("stage 6 (normalise, lobefx_stage_norm)", "out", rtl.out, t.out);
  }
  const std::string why = st ? " (the RTL's stages are not visible)" : " (the RTL's stages were not captured)";
  if (rtl.y != t.y) return "stages 1-5 (the lobe y)" + why + ": y rtl = " + std::to_string(rtl.y) +
                           ", model = " + std::to_string(t.y);
  return "stage 6 (normalise): y agrees, out rtl = " + std::to_string(rtl.out) + ", model = " + std::to_string(t.out);
}

template <class V>
class StageProbe {
 public:
  StageProbe(RtlStages& st, std::uint64_t watch) : st_(st), watch_(watch) {}
  // Before the rising edge (after the low phase): the handshakes of this cycle.
  void sample(V& top) {
    if constexpr (LOBEFX_STAGE_PROBE) {
      auto* r = top.rootp;
      if (at(0, r->LOBEFX_SIG(v1) && r->LOBEFX_SIG(r1))) {
        st_.q_seen = true;
        st_.q = r->LOBEFX_SIG(q1);
        st_.t_le0 = r->LOBEFX_SIG(z1);
      }
      if (at(1, r->LOBEFX_SIG(v2) && r->LOBEFX_SIG(r2))) {
        st_.t_seen = true;
        st_.theta2 = r->LOBEFX_SIG(t2);
      }
      if (at(2, r->LOBEFX_SIG(v3) && r->LOBEFX_SIG(r3))) {
        st_.w_seen = true;
        st_.w = r->LOBEFX_SIG(w3);
        st_.zero3 = r->LOBEFX_SIG(z3);
      }
      if (at(3, r->LOBEFX_SIG(v4) && r->LOBEFX_SIG(r4))) {
        st_.c_seen = true;
        st_.c = r->LOBEFX_SIG(c4);
      }
      if (at(4, r->LOBEFX_SIG(v5) && r->LOBEFX_SIG(r5))) {
        st_.y_seen = true;
        st_.y5 = r->LOBEFX_SIG(y5);
      }
    } else {
      (void)top;
    }
  }
  // A reset: the next vector accepted is the first to pass every stage.
  void reset(std::uint64_t next_index) {
    base_ = next_index;
    count_.fill(0);
  }

 private:
  // A handshake at boundary b: true when it carries the watched vector.
  bool at(int b, bool fire) {
    if (!fire) return false;
    return base_ + count_[b]++ == watch_;
  }
  RtlStages& st_;
  std::uint64_t watch_;
  std::uint64_t base_ = 0;
  std::array<std::uint64_t, 5> count_{};
};

template <class V>
class HarnessT final : public Harness {
 public:
  HarnessT(std::string name, std::shared_ptr<const UnitModel> m, int latency)
      : Harness(std::move(name), std::move(m)), latency_(latency) {}
  int latency() const override { return latency_; }
  bool has_stage_probe() const override { return LOBEFX_STAGE_PROBE; }

  RunResult run(const VectorSource& src, const Reference& ref, const RunOptions& o) override {
    if (!o.trace_file.empty()) check_creatable(o.trace_file, "trace file");
    RunResult r = run_once(src, ref, o, nullptr, 0, 0, nullptr);
    if (r.first) {  // what the outputs alone say (the replay below may say more)
      const StageTrace t = model_->trace(r.first->v.in, r.first->v.material, r.first->v.n);
      r.first->stage_at_fault = stage_at_fault(nullptr, t, r.first->rtl);
    }
    if (r.first && !o.mismatch_trace.empty() && !cannot_create(o.mismatch_trace).empty()) {
      r.first->rtl_stages = "(not captured: cannot create the mismatch trace " + o.mismatch_trace + ": " +
                            cannot_create(o.mismatch_trace) + ")\n";
    } else if (r.first && !o.mismatch_trace.empty()) {
      // Replay (deterministic) with a waveform around the first mismatch and
      // the RTL's stage outputs of the failing vector captured.
      const std::uint64_t c = r.first->cycle, w = static_cast<std::uint64_t>(o.trace_window);
      const std::uint64_t from = c > w + 2u * latency_ ? c - w - 2u * latency_ : 0;
      RtlStages st;
      RunOptions ro = o;
      ro.trace_file.clear();
      ro.progress = nullptr;
      run_once(src, ref, ro, &o.mismatch_trace, from, c + w, &st, r.first->index);
      r.first->trace_file = o.mismatch_trace;
      r.first->rtl_stages = st.str();
      r.first->stage_at_fault =
          stage_at_fault(&st, model_->trace(r.first->v.in, r.first->v.material, r.first->v.n), r.first->rtl);
    }
    return r;
  }

  std::uint64_t run_bare(const std::vector<Vector>& vs) override {
    VerilatedContext ctx;
    V top{&ctx, "lobefx"};
    const std::int64_t mask = (std::int64_t{1} << model_->config().input_bits) - 1;
    top.out_ready = 1;
    top.in_valid = 0;
    top.rst = 1;
    for (std::uint64_t i = 0; i < 2; ++i) tick(top, [] {});
    top.rst = 0;
    std::uint64_t cycles = 0, outs = 0;
    std::size_t next = 0;
    while (outs < vs.size()) {
      top.in_valid = next < vs.size() ? 1 : 0;
      if (next < vs.size()) set_payload(top, vs[next], mask);
      tick(top, [&] {
        if (top.in_valid && top.in_ready) ++next;
        if (top.out_valid) {
          ++outs;
          sink_ += top.out_y + top.out_val;
        }
      });
      ++cycles;
    }
    top.final();
    return cycles;
  }

 private:
  // One run. With tr (a file name), FST is written for cycles [from, to] and
  // the run stops after `to`; with st, the RTL stage outputs of vector
  // `watch` are captured. The first mismatch is recorded in the result.
  RunResult run_once(const VectorSource& src, const Reference& ref, const RunOptions& o, const std::string* tr,
                     std::uint64_t from, std::uint64_t to, RtlStages* st, std::uint64_t watch = 0) {
    // A run with no waveform, no stage capture and no reset in mid-stream
    // (a campaign's) has a cycle loop without their checks.
    if (tr || st || !o.trace_file.empty() || !o.reset_after.empty())
      return run_once<true>(src, ref, o, tr, from, to, st, watch);
    return run_once<false>(src, ref, o, tr, from, to, st, watch);
  }
  template <bool kFull>
  RunResult run_once(const VectorSource& src, const Reference& ref, const RunOptions& o, const std::string* tr,
                     std::uint64_t from, std::uint64_t to, RtlStages* st, std::uint64_t watch) {
    const auto t0 = std::chrono::steady_clock::now();
    VerilatedContext ctx;
    ctx.randReset(o.rand_reset);
    if (o.rand_reset) ctx.randSeed(static_cast<int>(o.rand_seed));
    const bool tracing = tr != nullptr || !o.trace_file.empty();
    if (tracing) ctx.traceEverOn(true);
    V top{&ctx, "lobefx"};
    std::unique_ptr<VerilatedFstC> fst;
    Waves waves;
    if (tracing) {
      fst = std::make_unique<VerilatedFstC>();
      top.trace(fst.get(), 99);
      fst->open(tr ? tr->c_str() : o.trace_file.c_str());
      waves.fst = fst.get();
      if (tr) waves.from = from, waves.to = to;
    }
    const bool window = tr != nullptr;

    RunResult r;
    Rng rng(o.seed ^ 0x6c6f626566780001ULL);
    Driver driver(src, ref, *model_, rng, o.zero_delay ? 0 : o.gap, o.garbage);
    Sink sink(rng, o.zero_delay ? 0 : o.stall);
    Scoreboard board(r, src, *model_);
    std::optional<StageProbe<V>> probe;
    if (st) probe.emplace(*st, watch);

    std::uint64_t cycle = 0, idle = 0, empty = 0;
    int reset_left = o.reset_cycles;
    std::size_t next_reset = 0;
    // Progress: the clock is read every 4096 cycles (not on a replay).
    const bool report = o.progress && tr == nullptr;
    auto last_report = t0;
    bool stop = false;
    while (!stop) {
      const bool in_reset = reset_left > 0;
      top.rst = in_reset ? 1 : 0;
      driver.drive(top, in_reset);
      top.out_ready = sink.ready() ? 1 : 0;
      bool in_fire = false, out_fire = false;
      UnitOutput got{};
      auto between = [&] {
        in_fire = top.in_valid && top.in_ready && !in_reset;
        out_fire = top.out_valid && top.out_ready && !in_reset;
        if constexpr (kFull)
          if (probe && !in_reset) probe->sample(top);
        if (top.out_valid && !top.out_ready && !in_reset) ++r.blocked_cycles;
        if (out_fire) {
          got.y = static_cast<std::int64_t>(top.out_y);
          got.out = static_cast<std::int64_t>(top.out_val);
        }
      };
      if constexpr (kFull) tick(top, cycle, waves, between);
      else tick(top, between);
      if (in_reset) {
        --reset_left;
        board.flush();
        if (probe) probe->reset(driver.next_index());
      }
      if (in_fire) {
        UnitOutput expected;
        const std::uint64_t index = driver.take(expected);
        board.accepted(index, cycle, expected);
        if constexpr (kFull)
          if (next_reset < o.reset_after.size() && o.reset_after[next_reset] == index) {
            reset_left = o.reset_cycles;
            ++next_reset;
          }
      }
      if (out_fire) board.output(cycle, got);
      ++cycle;
      if (report && (cycle & 4095) == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_report).count() >= o.progress_interval) {
          last_report = now;
          Progress p;
          p.done = r.vectors;
          p.total = o.progress_total;
          p.seconds = std::chrono::duration<double>(now - t0).count();
          o.progress(p);
        }
      }
      if constexpr (kFull)
        if (window && cycle > to) stop = true;
      if (driver.done() && reset_left == 0) {
        // Drain: wait for what is expected (at most max_idle_cycles without an
        // output), then 2 * latency + 4 more cycles to catch extra outputs.
        if (!board.waiting()) {
          if (++empty > static_cast<std::uint64_t>(2 * latency_ + 4)) stop = true;
        } else {
          empty = 0;
          idle = out_fire ? 0 : idle + 1;
          if (idle > o.max_idle_cycles) stop = true;
        }
      }
    }
    board.finish();
    r.cycles = cycle;
    if (fst) fst->close();
    top.final();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  int latency_;
  std::uint64_t sink_ = 0;  // keeps run_bare's reads alive
};

}  // namespace lobefx::cosim::detail
