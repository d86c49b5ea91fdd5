#pragma once
// The harness of one verilated unit, from parts (included by cosim_plugin.cpp
// with the unit's verilated model V):
//
//   tick()      one clock cycle: the low phase evaluated and dumped, the
//               caller's look at the signals before the edge, the high phase
//               evaluated and dumped; the bare run ticks too
//   Driver, Sink        the stimulus (cosim_driver.hpp)
//   Scoreboard          outputs and, where the RTL has lobefx_top's stage
//                       signals, every stage boundary (cosim_scoreboard.hpp)
//   Probed, StageProbe  the stage boundaries' handshakes and values of a
//                       cycle; the stage outputs of one vector (a replay's
//                       mismatch report)
//   Watchdog    a handshake that stopped moving: an input offered and not
//               taken, or results expected and none given, through latency
//               + a bound of cycles in which out_ready was high
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <verilated.h>
#include <verilated_fst_c.h>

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
#include "cosim_driver.hpp"
#include "cosim_scoreboard.hpp"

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

// The five stage boundaries of a cycle: handshake, value and flag of each.
struct Probed {
  bool fire[5] = {};
  std::uint64_t v[5] = {}, z[5] = {};
};
template <class V>
[[gnu::always_inline]] inline void read_stages(V& top, Probed& p) {
  if constexpr (LOBEFX_STAGE_PROBE) {
    auto* r = top.rootp;
    p.fire[0] = r->LOBEFX_SIG(v1) && r->LOBEFX_SIG(r1);
    p.fire[1] = r->LOBEFX_SIG(v2) && r->LOBEFX_SIG(r2);
    p.fire[2] = r->LOBEFX_SIG(v3) && r->LOBEFX_SIG(r3);
    p.fire[3] = r->LOBEFX_SIG(v4) && r->LOBEFX_SIG(r4);
    p.fire[4] = r->LOBEFX_SIG(v5) && r->LOBEFX_SIG(r5);
    p.v[0] = r->LOBEFX_SIG(q1);
    p.z[0] = r->LOBEFX_SIG(z1);
    p.v[1] = r->LOBEFX_SIG(t2);
    p.v[2] = r->LOBEFX_SIG(w3);
    p.z[2] = r->LOBEFX_SIG(z3);
    p.v[3] = r->LOBEFX_SIG(c4);
    p.v[4] = r->LOBEFX_SIG(y5);
  } else {
    (void)top, (void)p;
  }
}
// The valid bits and the ready chain, for a hang's report.
template <class V>
void handshake_state(V& top, std::string& valid, std::string& ready) {
  std::ostringstream v, r;
  r << "in_ready=" << int(top.in_ready);
  if constexpr (LOBEFX_STAGE_PROBE) {
    auto* x = top.rootp;
    v << "v1=" << int(x->LOBEFX_SIG(v1)) << " v2=" << int(x->LOBEFX_SIG(v2)) << " v3=" << int(x->LOBEFX_SIG(v3))
      << " v4=" << int(x->LOBEFX_SIG(v4)) << " v5=" << int(x->LOBEFX_SIG(v5)) << " ";
    r << " r1=" << int(x->LOBEFX_SIG(r1)) << " r2=" << int(x->LOBEFX_SIG(r2)) << " r3=" << int(x->LOBEFX_SIG(r3))
      << " r4=" << int(x->LOBEFX_SIG(r4)) << " r5=" << int(x->LOBEFX_SIG(r5));
  }
  v << "in_valid=" << int(top.in_valid) << " out_valid=" << int(top.out_valid);
  r << " out_ready=" << int(top.out_ready);
  valid = v.str();
  ready = r.str();
}

// Captures the stage outputs of vector `watch`: the k-th handshake at a
// boundary since the last reset carries the k-th vector accepted since then.
class StageProbe {
 public:
  StageProbe(RtlStages& st, std::uint64_t watch) : st_(st), watch_(watch) { st_.visible = LOBEFX_STAGE_PROBE; }
  void sample(const Probed& p) {
    for (int b = 0; b < 5; ++b)
      if (p.fire[b] && base_ + count_[b]++ == watch_) {
        st_.seen[b] = true;
        st_.value[b] = p.v[b];
        st_.flag[b] = p.z[b];
      }
  }
  // A reset: the next vector accepted is the first to pass every stage.
  void reset(std::uint64_t next_index) {
    base_ = next_index;
    for (auto& c : count_) c = 0;
  }

 private:
  RtlStages& st_;
  std::uint64_t watch_;
  std::uint64_t base_ = 0;
  std::uint64_t count_[5] = {};
};

// Counts the cycles in which the sink was ready and nothing moved that
// should have: an offered input not taken, or an expected result not given.
struct Watchdog {
  std::uint64_t limit;
  std::uint64_t in_wait = 0, out_wait = 0;
  bool step(bool sink_ready, bool offered, bool in_fire, bool expecting, bool result) {
    in_wait = in_fire ? 0 : in_wait + (sink_ready && offered);
    out_wait = result ? 0 : out_wait + (sink_ready && expecting);
    return in_wait > limit || out_wait > limit;
  }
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
    if (r.first && r.first->boundary < 0) {  // what the outputs alone say (the replay below may say more)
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
      run_once(src, ref, ro, &o.mismatch_trace, from, c + w + 2u * latency_, &st, r.first->index);
      r.first->trace_file = o.mismatch_trace;
      r.first->rtl_stages = st.str();
      if (r.first->boundary < 0)  // (a stage's mismatch names its stage already)
        r.first->stage_at_fault =
            stage_at_fault(&st, model_->trace(r.first->v.in, r.first->v.material, r.first->v.n), r.first->rtl);
    }
    if (r.hang && !o.hang_trace.empty() && cannot_create(o.hang_trace).empty()) {
      // The cycles up to the hang, replayed with a waveform.
      const std::uint64_t c = r.hang->cycle, w = static_cast<std::uint64_t>(o.trace_window) + r.hang->waited;
      RunOptions ro = o;
      ro.trace_file.clear();
      ro.progress = nullptr;
      run_once(src, ref, ro, &o.hang_trace, c > w ? c - w : 0, c, nullptr);
      r.hang->trace_file = o.hang_trace;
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
    // Every stage is compared where the RTL shows its stages and the
    // reference is the golden model. A run with no waveform, no stage
    // capture and no reset in mid-stream (a campaign's) has a cycle loop
    // without their checks.
    const bool stages = LOBEFX_STAGE_PROBE && !ref && o.check_stages;
    const bool full = tr || st || !o.trace_file.empty() || !o.reset_after.empty();
    if (full) return stages ? loop<true, true>(src, ref, o, tr, from, to, st, watch)
                            : loop<true, false>(src, ref, o, tr, from, to, st, watch);
    return stages ? loop<false, true>(src, ref, o, tr, from, to, st, watch)
                  : loop<false, false>(src, ref, o, tr, from, to, st, watch);
  }
  template <bool kFull, bool kStages>
  RunResult loop(const VectorSource& src, const Reference& ref, const RunOptions& o, const std::string* tr,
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
    r.stages_checked = kStages;
    Rng rng(o.seed ^ 0x6c6f626566780001ULL);
    Driver driver(src, ref, *model_, rng, o.zero_delay ? 0 : o.gap, o.garbage, kStages);
    Sink sink(rng, o.zero_delay ? 0 : o.stall);
    Scoreboard board(r, src, *model_);
    std::optional<StageProbe> probe;
    if (st) probe.emplace(*st, watch);
    Watchdog dog{static_cast<std::uint64_t>(latency_) + o.watchdog_cycles};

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
      const bool sink_ready = sink.ready();
      top.out_ready = sink_ready ? 1 : 0;
      bool in_fire = false, out_fire = false;
      UnitOutput got{};
      Probed p;
      auto between = [&] {
        in_fire = top.in_valid && top.in_ready && !in_reset;
        out_fire = top.out_valid && top.out_ready && !in_reset;
        if constexpr (kStages || kFull)
          if (!in_reset) read_stages(top, p);
        if constexpr (kFull)
          if (probe && !in_reset) probe->sample(p);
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
        StageExpect se;
        const std::uint64_t index = driver.take(expected, se);
        board.accepted(index, cycle, expected, se);
        if constexpr (kFull)
          if (next_reset < o.reset_after.size() && o.reset_after[next_reset] == index) {
            reset_left = o.reset_cycles;
            ++next_reset;
          }
      }
      // The boundaries in order, before the output: a vector leaves the
      // last stage and the unit in one cycle where there is no stage 6.
      if constexpr (kStages) {
        if (p.fire[0]) board.stage<0>(cycle, p.v[0], p.z[0]);
        if (p.fire[1]) board.stage<1>(cycle, p.v[1], 0);
        if (p.fire[2]) board.stage<2>(cycle, p.v[2], p.z[2]);
        if (p.fire[3]) board.stage<3>(cycle, p.v[3], 0);
        if (p.fire[4]) board.stage<4>(cycle, p.v[4], 0);
      }
      const bool expecting = board.waiting();
      if (out_fire) board.output(cycle, got);
      if (!in_reset && dog.step(sink_ready, top.in_valid && !in_fire, in_fire, expecting && !out_fire,
                                out_fire && expecting)) [[unlikely]] {
        hang(r, top, cycle, dog, driver, board);
        stop = true;
      }
      ++cycle;
      if (report && (cycle & 4095) == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_report).count() >= o.progress_interval) {
          last_report = now;
          Progress pr;
          pr.done = r.vectors;
          pr.total = o.progress_total;
          pr.seconds = std::chrono::duration<double>(now - t0).count();
          o.progress(pr);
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

  // The watchdog fired in this cycle: what the handshake shows.
  [[gnu::noinline, gnu::cold]] void hang(RunResult& r, V& top, std::uint64_t cycle, const Watchdog& dog,
                                         const Driver& driver, const Scoreboard& board) {
    Hang h;
    h.cycle = cycle;
    h.input_waiting = dog.in_wait > dog.limit;
    h.waited = h.input_waiting ? dog.in_wait : dog.out_wait;
    h.vector = h.input_waiting ? driver.next_index() : board.oldest_index();
    handshake_state(top, h.valid, h.ready);
    r.hang = h;
  }

  int latency_;
  std::uint64_t sink_ = 0;  // keeps run_bare's reads alive
};

}  // namespace lobefx::cosim::detail
