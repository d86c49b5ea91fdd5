#pragma once
// The harness template: one instantiation per verilated configuration
// (cosim_<name>.cpp includes its Vlobefx_<name>.h and this file).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <verilated.h>
#include <verilated_fst_c.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <cstdint>
#include <deque>
#include <memory>
#include <sstream>
#include <string>

#include "cosim.hpp"
#include "rtl_emit.hpp"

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
  // true with probability p (p = 0: never, without drawing).
  bool chance(double p, std::uint64_t threshold) { return p > 0 && next() < threshold; }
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

struct Expected {
  std::uint64_t index;
  std::uint64_t cycle;
  UnitOutput out;
};

// The scoreboard's in-order queue: a ring that grows when full (it never
// holds more than the pipeline's register stages).
class Ring {
 public:
  Ring() : buf_(64) {}
  bool empty() const { return head_ == tail_; }
  std::size_t size() const { return static_cast<std::size_t>(tail_ - head_); }
  const Expected& front() const { return buf_[head_ & (buf_.size() - 1)]; }
  void pop_front() { ++head_; }
  void clear() { head_ = tail_; }
  void push_back(const Expected& e) {
    if (size() == buf_.size()) {
      std::vector<Expected> b(2 * buf_.size());
      for (std::uint64_t i = head_; i != tail_; ++i) b[i & (b.size() - 1)] = buf_[i & (buf_.size() - 1)];
      buf_.swap(b);
    }
    buf_[tail_++ & (buf_.size() - 1)] = e;
  }

 private:
  std::vector<Expected> buf_;
  std::uint64_t head_ = 0, tail_ = 0;
};

// What the replay captures of the RTL for one vector, stage by stage.
struct RtlStages {
  bool q_seen = false, t_seen = false, w_seen = false, c_seen = false, y_seen = false;
  std::uint64_t q = 0, t_le0 = 0, theta2 = 0, w = 0, zero3 = 0, c = 0, y5 = 0;
  std::string str() const {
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

// SoA buffers for UnitModel::eval_batch.
struct Batch {
  std::vector<std::int32_t> c[6];
  std::vector<std::uint16_t> mat;
  std::vector<std::uint32_t> nn;
  std::vector<std::int64_t> y, out;
  void eval(const UnitModel& m, const std::vector<Vector>& vs, std::size_t n,
            std::vector<UnitOutput>& res) {
    for (auto& a : c) a.resize(n);
    mat.resize(n);
    nn.resize(n);
    y.resize(n);
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int j = 0; j < 6; ++j) c[j][i] = static_cast<std::int32_t>(vs[i].in[j]);
      mat[i] = static_cast<std::uint16_t>(vs[i].material);
      nn[i] = vs[i].n;
    }
    InputBatch b{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(), mat.data(), n,
                 nn.data()};
    m.eval_batch(b, y.data(), out.data());
    for (std::size_t i = 0; i < n; ++i) res[i] = UnitOutput{y[i], out[i]};
  }
};

template <class V>
class HarnessT final : public Harness {
 public:
  HarnessT(std::string name, std::shared_ptr<const UnitModel> m, int latency)
      : Harness(std::move(name), std::move(m)), latency_(latency) {}
  int latency() const override { return latency_; }

  RunResult run(const VectorSource& src, const Reference& ref, const RunOptions& o) override {
    if (!o.trace_file.empty()) check_creatable(o.trace_file, "trace file");
    RunResult r = run_once(src, ref, o, nullptr, 0, 0, nullptr);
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
    for (int i = 0; i < 2; ++i) tick(top);
    top.rst = 0;
    std::uint64_t cycles = 0, outs = 0;
    std::size_t next = 0;
    while (outs < vs.size()) {
      if (next < vs.size()) {
        const Vector& v = vs[next];
        top.in_valid = 1;
        set_payload(top, v, mask);
      } else {
        top.in_valid = 0;
      }
      top.clk = 0;
      top.eval();
      if (top.in_valid && top.in_ready) ++next;
      if (top.out_valid) {
        ++outs;
        sink_ += top.out_y + top.out_val;
      }
      top.clk = 1;
      top.eval();
      ++cycles;
    }
    top.final();
    return cycles;
  }

 private:
  static void tick(V& top) {
    top.clk = 0;
    top.eval();
    top.clk = 1;
    top.eval();
  }
  static void set_payload(V& top, const Vector& v, std::int64_t mask) {
    top.in_nx = static_cast<std::uint32_t>(v.in[0] & mask);
    top.in_ny = static_cast<std::uint32_t>(v.in[1] & mask);
    top.in_nz = static_cast<std::uint32_t>(v.in[2] & mask);
    top.in_hx = static_cast<std::uint32_t>(v.in[3] & mask);
    top.in_hy = static_cast<std::uint32_t>(v.in[4] & mask);
    top.in_hz = static_cast<std::uint32_t>(v.in[5] & mask);
    top.in_mat = v.material;
    top.in_n = v.n;
  }

  // One run. With tr (a file name), FST is written for cycles [from, to] and
  // the run stops after `to`; with st, the RTL stage outputs of vector
  // `watch` are captured. The first mismatch is recorded in the result.
  RunResult run_once(const VectorSource& src, const Reference& ref, const RunOptions& o,
                     const std::string* tr, std::uint64_t from, std::uint64_t to, RtlStages* st,
                     std::uint64_t watch = 0) {
    const auto t0 = std::chrono::steady_clock::now();
    VerilatedContext ctx;
    ctx.randReset(o.rand_reset);
    if (o.rand_reset) ctx.randSeed(static_cast<int>(o.rand_seed));
    const bool tracing = tr != nullptr || !o.trace_file.empty();
    if (tracing) ctx.traceEverOn(true);
    V top{&ctx, "lobefx"};
    std::unique_ptr<VerilatedFstC> fst;
    if (tracing) {
      fst = std::make_unique<VerilatedFstC>();
      top.trace(fst.get(), 99);
      fst->open(tr ? tr->c_str() : o.trace_file.c_str());
    }
    const bool window = tr != nullptr;
    const std::int64_t mask = (std::int64_t{1} << model_->config().input_bits) - 1;
    const std::uint32_t mat_mask = (1u << mat_bits()) - 1;
    Rng rng(o.seed ^ 0x6c6f626566780001ULL);
    const std::uint64_t t_stall = o.zero_delay ? 0 : threshold_of(o.stall);
    const std::uint64_t t_gap = o.zero_delay ? 0 : threshold_of(o.gap);
    const double p_stall = o.zero_delay ? 0 : o.stall, p_gap = o.zero_delay ? 0 : o.gap;

    RunResult r;
    Ring q;
    std::uint64_t cycle = 0, next_index = 0, idle = 0, empty = 0;
    bool have = false, src_done = false;
    // Vectors are fetched from src and their expected outputs computed in
    // chunks ahead of the driver (the golden model in batch when ref is
    // empty): the scoreboard's per-vector cost is a ring push and a compare.
    constexpr std::size_t kChunk = 256;
    std::vector<Vector> cv(kChunk);
    std::vector<UnitOutput> ce(kChunk);
    std::size_t cpos = 0, clen = 0;
    bool exhausted = false;
    Batch batch;
    auto refill = [&] {
      cpos = 0;
      clen = 0;
      while (clen < kChunk && src(next_index + clen, cv[clen])) ++clen;
      exhausted = clen < kChunk;
      if (ref) {
        for (std::size_t i = 0; i < clen; ++i) ce[i] = ref(cv[i]);
      } else {
        batch.eval(*model_, cv, clen, ce);
      }
    };
    int reset_left = o.reset_cycles;
    std::size_t next_reset = 0;
    // Replay shadow: which vector each stage register holds.
    std::int64_t id1 = -1, id2 = -1, id3 = -1, id4 = -1;
    std::deque<std::int64_t> in_power;
    auto* root = top.rootp;
    bool stop = false;

    // Progress: the clock is read every 4096 cycles (not on a replay).
    const bool report = o.progress && tr == nullptr;
    auto last_report = t0;
    auto dump = [&](std::uint64_t t) {
      if (fst && (!window || (cycle >= from && cycle <= to))) fst->dump(t);
    };
    while (!stop) {
      const bool in_reset = reset_left > 0;
      top.rst = in_reset ? 1 : 0;
      // Driver: offer a vector (held until accepted) or garbage.
      if (!have && !src_done && !in_reset && !rng.chance(p_gap, t_gap)) {
        if (cpos == clen && !exhausted) refill();
        if (cpos < clen) {
          have = true;
        } else {
          src_done = true;
        }
      }
      const Vector& cur = cv[cpos < clen ? cpos : 0];
      top.in_valid = have ? 1 : 0;
      if (have) {
        set_payload(top, cur, mask);
      } else if (o.garbage) {
        const std::uint64_t g = rng.next(), g2 = rng.next();
        top.in_nx = static_cast<std::uint32_t>(g & mask);
        top.in_ny = static_cast<std::uint32_t>((g >> 20) & mask);
        top.in_nz = static_cast<std::uint32_t>((g >> 40) & mask);
        top.in_hx = static_cast<std::uint32_t>(g2 & mask);
        top.in_hy = static_cast<std::uint32_t>((g2 >> 20) & mask);
        top.in_hz = static_cast<std::uint32_t>((g2 >> 40) & mask);
        top.in_mat = static_cast<std::uint32_t>(g2 >> 60) & mat_mask;
      }
      top.out_ready = rng.chance(p_stall, t_stall) ? 0 : 1;
      top.clk = 0;
      top.eval();
      dump(2 * cycle);
      const bool in_fire = top.in_valid && top.in_ready && !in_reset;
      const bool out_fire = top.out_valid && top.out_ready && !in_reset;
      if (st) {  // the loads at this edge, stage by stage (back to front)
        if (root->lobefx_top__DOT__v5 && root->lobefx_top__DOT__r5 && !in_power.empty()) {
          if (in_power.front() == std::int64_t(watch)) {
            st->y_seen = true;
            st->y5 = root->lobefx_top__DOT__y5;
          }
          in_power.pop_front();
        }
        if (root->lobefx_top__DOT__v4 && root->lobefx_top__DOT__r4) {
          in_power.push_back(id4);  // the power stage is in order: a FIFO of ids
          id4 = id3;
        }
        if (root->lobefx_top__DOT__v3 && root->lobefx_top__DOT__r3) id3 = id2;
        if (root->lobefx_top__DOT__v2 && root->lobefx_top__DOT__r2) id2 = id1;
        if (root->lobefx_top__DOT__v1 && root->lobefx_top__DOT__r1) id1 = -1;
        if (in_fire) id1 = static_cast<std::int64_t>(next_index);
      }
      if (top.out_valid && !top.out_ready && !in_reset) ++r.blocked_cycles;
      UnitOutput got{};
      if (out_fire) {
        got.y = static_cast<std::int64_t>(top.out_y);
        got.out = static_cast<std::int64_t>(top.out_val);
      }
      top.clk = 1;
      top.eval();
      dump(2 * cycle + 1);
      if (st) {  // registers just loaded
        if (id1 == std::int64_t(watch) && !st->q_seen) {
          st->q_seen = true;
          st->q = root->lobefx_top__DOT__q1;
          st->t_le0 = root->lobefx_top__DOT__z1;
        }
        if (id2 == std::int64_t(watch) && !st->t_seen) {
          st->t_seen = true;
          st->theta2 = root->lobefx_top__DOT__t2;
        }
        if (id3 == std::int64_t(watch) && !st->w_seen) {
          st->w_seen = true;
          st->w = root->lobefx_top__DOT__w3;
          st->zero3 = root->lobefx_top__DOT__z3;
        }
        if (id4 == std::int64_t(watch) && !st->c_seen) {
          st->c_seen = true;
          st->c = root->lobefx_top__DOT__c4;
        }
      }
      if (in_reset) {
        --reset_left;
        r.flushed += q.size();
        q.clear();
        id1 = id2 = id3 = id4 = -1;
        in_power.clear();
      }
      if (in_fire) {
        if (r.vectors == 0) r.first_input_cycle = cycle;
        q.push_back(Expected{next_index, cycle, ce[cpos]});
        ++cpos;
        ++r.vectors;
        have = false;
        if (next_reset < o.reset_after.size() && o.reset_after[next_reset] == next_index) {
          reset_left = o.reset_cycles;
          ++next_reset;
        }
        ++next_index;
      }
      if (out_fire) {
        ++r.outputs;
        r.last_output_cycle = cycle;
        if (q.empty()) {
          ++r.extra;
        } else {
          const Expected& e = q.front();
          const std::uint64_t lat = cycle - e.cycle;
          if (r.outputs == 1 || lat < r.latency_min) r.latency_min = lat;
          if (lat > r.latency_max) r.latency_max = lat;
          if (got.y != e.out.y || got.out != e.out.out) {
            if (!r.first) {
              Mismatch m;
              m.index = e.index;
              m.cycle = cycle;
              src(e.index, m.v);  // sources are functions of the index
              m.rtl = got;
              m.model = e.out;
              m.model_stages = to_string(model_->trace(m.v.in, m.v.material, m.v.n));
              r.first = m;
            }
            ++r.mismatches;
          }
          q.pop_front();
        }
      }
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
      if (window && cycle > to) stop = true;
      if (src_done && !have && reset_left == 0) {
        // Drain: wait for what is expected (at most max_idle_cycles without an
        // output), then 2 * latency + 4 more cycles to catch extra outputs.
        if (q.empty()) {
          if (++empty > static_cast<std::uint64_t>(2 * latency_ + 4)) stop = true;
        } else {
          empty = 0;
          idle = out_fire ? 0 : idle + 1;
          if (idle > o.max_idle_cycles) stop = true;
        }
      }
    }
    r.lost = q.size();
    r.cycles = cycle;
    if (fst) fst->close();
    top.final();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  int mat_bits() const { return rtl_material_index_bits(model_->materials().size()); }

  int latency_;
  std::uint64_t sink_ = 0;  // keeps run_bare's reads alive
};

}  // namespace lobefx::cosim::detail
