#pragma once
// The checking side of the harness (cosim_harness.hpp):
//
//   Scoreboard  in-order compare of every output with the vector accepted
//               longest ago (lost, extra, latency) and, where the stages are
//               scoreboarded, of every handshake between two stages with the
//               vector it carries: the k-th handshake at a stage boundary
//               since the last reset carries the k-th vector accepted since
//               then, whatever the pipeline's registers and stalls
//   RtlStages   the RTL's stage outputs of one vector, for a mismatch report
//
// The stage boundaries b = 0..4 are lobefx_top's handshakes v1/r1 .. v5/r5,
// each carrying a stage's output: q1/z1 (stage 1), t2 (2), w3/z3 (3), c4
// (4), y5 (5; a Blinn unit's stage 4, a lut unit's stage 2). A lut unit's
// t2, w3, z3 and c4 are held at 0 (as its model's), a Blinn unit's v4
// mirrors v5.
#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cosim.hpp"
#include "cosim_driver.hpp"

namespace lobefx::cosim::detail {

// The stage (module) whose output boundary b carries, for a unit traced as t.
inline const char* boundary_stage(int b, const StageTrace& t) {
  if (b == 0) return "stage 1 (q, lobefx_stage_q)";
  if (t.lut) return "stage 2 (lut, lobefx_stage_lut)";
  if (b == 1) return "stage 2 (angle, lobefx_stage_angle)";
  if (b == 2) return "stage 3 (scale, lobefx_stage_scale)";
  if (t.blinn) return "stage 4 (exp, lobefx_stage_exp)";
  return b == 3 ? "stage 4 (cos, lobefx_stage_cos)" : "stage 5 (power, lobefx_stage_power)";
}

// The model's values at boundary b (its value and flag; the flag 0 where
// the boundary has none).
inline StageExpect expect_of(const StageTrace& t) {
  const bool z1 = t.t_le0 || t.q_hi;
  return StageExpect{t.q, t.theta2, t.w, t.c, t.y, static_cast<std::uint8_t>(z1),
                     static_cast<std::uint8_t>(t.lut ? 0 : (z1 || t.cut))};
}

// "stage 2 (angle, lobefx_stage_angle): theta2 rtl = X, model = Y" when the
// RTL's value v (and flag z) at boundary b differ from the model's, else "".
inline std::string boundary_differs(int b, const StageTrace& t, std::uint64_t v, std::uint64_t z) {
  const StageExpect e = expect_of(t);
  auto differs = [&](const char* name, std::uint64_t r, std::int64_t m) {
    return std::string(boundary_stage(b, t)) + ": " + name + " rtl = " + std::to_string(r) +
           ", model = " + std::to_string(m);
  };
  switch (b) {
    case 0:
      if (v != static_cast<std::uint64_t>(e.q)) return differs("q", v, e.q);
      if (z != e.zero1) return differs("t_le0|q_hi", z, e.zero1);
      return "";
    case 1: return v != static_cast<std::uint64_t>(e.theta2) ? differs(t.lut ? "theta2 (held at 0)" : "theta2", v, e.theta2) : "";
    case 2:
      if (v != static_cast<std::uint64_t>(e.w)) return differs(t.lut ? "w (held at 0)" : "w", v, e.w);
      if (z != e.zero3) return differs("t_le0|q_hi|cut", z, e.zero3);
      return "";
    case 3: return v != static_cast<std::uint64_t>(e.c) ? differs(t.lut ? "c (held at 0)" : "c", v, e.c) : "";
    default: return v != static_cast<std::uint64_t>(e.y) ? differs("y", v, e.y) : "";
  }
}

// The RTL's stage outputs of vector `watch`, read at each handshake between
// two stages of lobefx_top (the signals it marks public_flat_rd).
struct RtlStages {
  bool visible = true;  // the RTL has the signals
  bool seen[5] = {};
  std::uint64_t value[5] = {}, flag[5] = {};  // boundary b's value (q, theta2, w, c, y) and flag (z1, -, z3)
  std::string str() const {
    if (!visible)
      return "(not visible: the top module has not lobefx_top's stage signals v1..v5, q1, t2, w3, c4, y5)\n";
    std::ostringstream o;
    auto line = [&](const char* n, int b, std::uint64_t v) {
      o << n << " = ";
      if (seen[b]) o << v << " (0x" << std::hex << v << std::dec << ")\n";
      else o << "(not captured)\n";
    };
    line("q", 0, value[0]);
    line("t_le0", 0, flag[0]);
    line("theta2", 1, value[1]);
    line("w", 2, value[2]);
    line("t_le0|cut", 2, flag[2]);
    line("c", 3, value[3]);
    line("y (power stage)", 4, value[4]);
    return o.str();
  }
};

// The first stage at fault: the first RTL stage value (top-down) that
// differs from the model's; with no stage values, what the outputs say.
inline std::string stage_at_fault(const RtlStages* st, const StageTrace& t, const UnitOutput& rtl) {
  if (st && st->visible) {
    // A lut unit's stage 2 (lobefx_stage_lut) gives y itself (y5).
    for (int b : t.lut ? std::vector<int>{0, 4} : std::vector<int>{0, 1, 2, 3, 4}) {
      if (!st->seen[b])
        return "(the RTL's stage " + std::to_string(b == 0 ? 1 : t.lut ? 2 : b + 1) + " output was not captured)";
      if (std::string d = boundary_differs(b, t, st->value[b], st->flag[b]); !d.empty()) return d;
    }
    auto differs = [](const char* name, std::int64_t r, std::int64_t m) {
      return std::string("stage 6 (normalise, lobefx_stage_norm): ") + name + " rtl = " + std::to_string(r) +
             ", model = " + std::to_string(m);
    };
    if (rtl.y != t.y) return differs("y (passed through)", rtl.y, t.y);
    return differs("out", rtl.out, t.out);
  }
  const std::string why = st ? " (the RTL's stages are not visible)" : " (the RTL's stages were not captured)";
  if (rtl.y != t.y) return "stages 1-5 (the lobe y)" + why + ": y rtl = " + std::to_string(rtl.y) +
                           ", model = " + std::to_string(t.y);
  return "stage 6 (normalise): y agrees, out rtl = " + std::to_string(rtl.out) + ", model = " + std::to_string(t.out);
}

// The in-order queue of expected outputs: a ring that grows when full (it
// never holds more than the pipeline's register stages). Entries keep their
// sequence number (pushes since the ring was made): the stage boundaries
// read the entry they are at by it.
struct Expected {
  std::uint64_t index;
  std::uint64_t cycle;
  UnitOutput out;
  StageExpect st;
  std::uint8_t counted;  // bit 0: counted in mismatches, bit 1: in stage_mismatches
};
class Ring {
 public:
  Ring() : buf_(64) {}
  bool empty() const { return head_ == tail_; }
  std::size_t size() const { return static_cast<std::size_t>(tail_ - head_); }
  std::uint64_t head() const { return head_; }
  std::uint64_t tail() const { return tail_; }
  Expected& at(std::uint64_t seq) { return buf_[seq & (buf_.size() - 1)]; }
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

// Every output against the vector accepted longest ago, every stage
// boundary's handshake against the vector it carries; the counts and the
// first mismatch (the first seen, in time) go into the run's result.
class Scoreboard {
 public:
  Scoreboard(RunResult& r, const VectorSource& src, const UnitModel& model) : r_(r), src_(src), model_(model) {}
  void accepted(std::uint64_t index, std::uint64_t cycle, const UnitOutput& expected, const StageExpect& st) {
    if (r_.vectors == 0) r_.first_input_cycle = cycle;
    q_.push_back(Expected{index, cycle, expected, st, 0});
    ++r_.vectors;
  }
  // A handshake at boundary B carrying value v and flag z.
  template <int B>
  [[gnu::always_inline]] void stage(std::uint64_t cycle, std::uint64_t v, std::uint64_t z) {
    std::uint64_t& s = seq_[B];
    if (s >= q_.tail() || s < q_.head()) [[unlikely]] {
      // Nothing in flight to carry, or carried past the output: an RTL fault
      // that the outputs' count (extra, lost) shows.
      s = std::max(q_.head(), std::min(s, q_.tail()));
      return;
    }
    Expected& e = q_.at(s++);
    const StageExpect& x = e.st;
    bool bad;
    if constexpr (B == 0) bad = v != static_cast<std::uint64_t>(x.q) || z != x.zero1;
    else if constexpr (B == 1) bad = v != static_cast<std::uint64_t>(x.theta2);
    else if constexpr (B == 2) bad = v != static_cast<std::uint64_t>(x.w) || z != x.zero3;
    else if constexpr (B == 3) bad = v != static_cast<std::uint64_t>(x.c);
    else bad = v != static_cast<std::uint64_t>(x.y);
    if (bad) [[unlikely]]
      stage_mismatch(B, e, s - 1, cycle, v, z);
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
      mismatch(q_.at(q_.head()), cycle, got);
    if (awaiting_ && q_.head() == first_seq_) [[unlikely]] {
      r_.first->rtl = got;
      r_.first->rtl_output_seen = true;
      awaiting_ = false;
    }
    q_.pop_front();
  }
  // A reset drops what is in flight: forgotten here too.
  void flush() {
    r_.flushed += q_.size();
    q_.clear();
    for (auto& s : seq_) s = q_.tail();
    awaiting_ = false;
  }
  bool waiting() const { return !q_.empty(); }
  std::uint64_t oldest_index() const { return q_.empty() ? 0 : q_.front().index; }
  void finish() { r_.lost = q_.size(); }

 private:
  // Out of line: the compares above stay small enough to be inlined in the
  // cycle loop.
  [[gnu::noinline, gnu::cold]] Mismatch record(const Expected& e, std::uint64_t cycle, int boundary) {
    Mismatch m;
    m.index = e.index;
    m.cycle = cycle;
    m.boundary = boundary;
    src_(e.index, m.v);  // sources are functions of the index
    m.model = e.out;
    m.model_stages = to_string(model_.trace(m.v.in, m.v.material, m.v.n));
    return m;
  }
  [[gnu::noinline, gnu::cold]] void mismatch(Expected& e, std::uint64_t cycle, const UnitOutput& got) {
    if (!r_.first) {
      r_.first = record(e, cycle, -1);
      r_.first->rtl = got;
    }
    ++r_.output_mismatches;
    if (!(e.counted & 1)) ++r_.mismatches;
    e.counted |= 1;
  }
  [[gnu::noinline, gnu::cold]] void stage_mismatch(int b, Expected& e, std::uint64_t seq, std::uint64_t cycle,
                                                   std::uint64_t v, std::uint64_t z) {
    if (!r_.first) {
      r_.first = record(e, cycle, b);
      r_.first->rtl_output_seen = false;  // until its output comes
      r_.first->stage_at_fault = boundary_differs(b, model_.trace(r_.first->v.in, r_.first->v.material, r_.first->v.n), v, z);
      first_seq_ = seq;
      awaiting_ = true;
    }
    if (!(e.counted & 2)) ++r_.stage_mismatches;
    if (!(e.counted & 1)) ++r_.mismatches;
    e.counted |= 3;
  }

  RunResult& r_;
  const VectorSource& src_;
  const UnitModel& model_;
  Ring q_;
  std::uint64_t seq_[5] = {};  // the ring entry each boundary's next handshake carries
  std::uint64_t first_seq_ = 0;
  bool awaiting_ = false;  // the first mismatch was a stage's: its output not yet seen
};

}  // namespace lobefx::cosim::detail
