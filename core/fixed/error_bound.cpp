#include "error_bound.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "models.hpp"

namespace lobefx {

const char* name(BoundScan s) { return s == BoundScan::runs ? "runs" : "every_code"; }

namespace {

// The lobe the datapath error is measured against, as a function of q.
struct LobeOfQ {
  bool cos_power = false;
  double n = 0;
  int k = 1;
  double a = kModA;
  double operator()(double q) const {
    if (cos_power) return q >= 2 ? 0.0 : std::exp(n * std::log1p(-std::max(q, 0.0) / 2));
    return angle_based(2 * std::asin(std::sqrt(std::clamp(q, 0.0, 4.0)) / 2), n, k, a);
  }
};

// A code at a run's end and its y.
struct End {
  std::int64_t q, y;
};

bool non_decreasing(const std::int64_t* e, std::size_t count) {
  for (std::size_t i = 1; i < count; ++i)
    if (e[i] < e[i - 1]) return false;
  return true;
}
bool non_increasing(const std::int64_t* e, std::size_t count) {
  for (std::size_t i = 1; i < count; ++i)
    if (e[i] > e[i - 1]) return false;
  return true;
}

// y of material mi over the q codes [0, top], read as runs, one n code at a
// time (its buffers kept from one to the next).
class Scanner {
 public:
  Scanner(const UnitModel& model, std::uint32_t mi) : model_(model), mi_(mi), top_(model.shape().q_max) {}

  // The ends of every run of equal y at n code n_code (valid until the next call).
  const std::vector<End>& every_code(std::int64_t n_code) {
    constexpr std::int64_t kChunk = 1 << 16;
    n_code_ = n_code;
    ends_.clear();
    std::vector<End>& ends = ends_;
    std::vector<std::int64_t>& q = q_;
    std::vector<std::int64_t>& y = y_;
    std::int64_t prev = 0;
    for (std::int64_t lo = 0; lo <= top_; lo += kChunk) {
      const std::int64_t hi = std::min(top_, lo + kChunk - 1);
      q.resize(static_cast<std::size_t>(hi - lo + 1));
      for (std::size_t i = 0; i < q.size(); ++i) q[i] = lo + static_cast<std::int64_t>(i);
      eval(q, y);
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (q[i] == 0) {
          ends.push_back({0, y[i]});
        } else if (y[i] != prev) {
          ends.push_back({q[i] - 1, prev});
          ends.push_back({q[i], y[i]});
        }
        prev = y[i];
      }
    }
    ends.push_back({top_, prev});
    return ends;
  }

  // The same ends when y is non-increasing in q: a coarse grid first, then
  // every stretch whose ends differ halved until each step of y lies
  // between neighbouring codes (a stretch with equal ends is one run).
  const std::vector<End>& runs(std::int64_t n_code, int y_frac) {
    n_code_ = n_code;
    const std::int64_t points = std::min<std::int64_t>(top_ + 1, std::int64_t{4} << y_frac);
    const std::int64_t stride = std::max<std::int64_t>(1, top_ / std::max<std::int64_t>(1, points - 1));
    std::vector<std::int64_t>& q = q_;
    std::vector<std::int64_t>& y = y_;
    q.clear();
    for (std::int64_t c = 0; c < top_; c += stride) q.push_back(c);
    q.push_back(top_);
    eval(q, y);
    std::vector<End>& ends = ends_;
    ends.assign({{0, y.front()}, {top_, y.back()}});
    std::vector<Stretch>& open = open_;
    std::vector<Stretch>& next = next_;
    next.clear();
    auto split = [&](const Stretch& s) {
      if (s.ya == s.yb) return;
      if (s.b == s.a + 1) {
        ends.push_back({s.a, s.ya});
        ends.push_back({s.b, s.yb});
      } else {
        next.push_back(s);
      }
    };
    for (std::size_t i = 1; i < q.size(); ++i) split({q[i - 1], y[i - 1], q[i], y[i]});
    while (!next.empty()) {
      open.swap(next);
      next.clear();
      q.clear();
      for (const Stretch& s : open) q.push_back(s.a + (s.b - s.a) / 2);
      eval(q, y);
      for (std::size_t i = 0; i < open.size(); ++i) {
        const Stretch& s = open[i];
        split({s.a, s.ya, q[i], y[i]});
        split({q[i], y[i], s.b, s.yb});
      }
    }
    return ends;
  }

  std::uint64_t evaluated() const { return evaluated_; }

 private:
  struct Stretch {
    std::int64_t a, ya, b, yb;
  };

  void eval(const std::vector<std::int64_t>& q, std::vector<std::int64_t>& y) {
    y.resize(q.size());
    model_.eval_q_batch(q.data(), q.size(), mi_, n_code_, y.data());
    evaluated_ += q.size();
  }

  const UnitModel& model_;
  std::uint32_t mi_;
  std::int64_t n_code_ = 0;
  std::int64_t top_;
  std::uint64_t evaluated_ = 0;
  std::vector<std::int64_t> q_, y_;
  std::vector<End> ends_;
  std::vector<Stretch> open_, next_;
};

// The q codes stage 1 can hand on. Where it rounds (QS > 0), every code.
// Where it keeps every bit of q_full (QS <= 0), q = q_full << -QS with q_full
// a sum of three squares of differences (chord; Legendre: not of the form
// 4^a (8b + 7)) or 2^(2F+1) - 2 N.H, even (dot); any such q_full below 2 is
// reached by some pair of input codes.
struct Reachable {
  bool exact = false, chord = true;
  int shift = 0;
  bool operator()(std::int64_t q) const {
    if (!exact) return true;
    if (q & ((std::int64_t{1} << shift) - 1)) return false;
    std::int64_t f = q >> shift;
    if (!chord) return (f & 1) == 0;
    if (f == 0) return true;
    while ((f & 3) == 0) f >>= 2;
    return (f & 7) != 7;
  }
  std::int64_t up(std::int64_t q, std::int64_t top) const {
    while (q <= top && !(*this)(q)) ++q;
    return q;
  }
  std::int64_t down(std::int64_t q) const {
    while (q >= 0 && !(*this)(q)) --q;
    return q;
  }
};

}  // namespace

bool y_monotone_in_q(const UnitModel& model, std::uint32_t mi) {
  const DatapathShape& K = model.shape();
  const std::vector<std::int64_t>& R = model.r_table().entries;
  const std::vector<std::int64_t>& C = model.c_table().entries;
  if (K.table_lobe) {
    // The material's own table, from its base (its s2 field) on.
    const auto base = static_cast<std::size_t>(model.materials().at(mi).s2);
    const std::size_t count = (std::size_t{1} << model.config().r_addr_bits) + 1;
    return base + count <= R.size() && non_increasing(R.data() + base, count);
  }
  if (R.empty() || R.front() < 0 || !non_decreasing(R.data(), R.size())) return false;
  if (!non_increasing(C.data(), C.size())) return false;
  // Blinn: from the end of one step of e to the start of the next, 2^-f
  // doubles back no higher than the shift halves it.
  return !K.exp_stage || 2 * C.back() >= C.front();
}

std::uint64_t bound_n_codes(const UnitModel& model, const MaterialSpec& m) {
  if (!m.per_pixel) return 1;
  return static_cast<std::uint64_t>(model.quantize_n(m.n) - model.quantize_n(m.n_lo) + 1);
}

ErrorBound bound_error(const UnitModel& base, const MaterialSpec& spec, BoundScan scan) {
  UnitModel model = base;
  const std::uint32_t mi = model.add_material(spec);
  const UnitConfig& cfg = model.config();
  const DatapathShape& K = model.shape();
  if (scan == BoundScan::runs && !y_monotone_in_q(model, mi)) scan = BoundScan::every_code;

  ErrorBound b;
  b.n = spec.n;
  b.k = spec.k;
  b.scan = scan;
  b.q_codes = static_cast<std::uint64_t>(K.q_max) + 1;
  const LobeOfQ lobe0{cfg.cos_power(), spec.n, spec.k, cfg.cos_power() ? 1.0 : spec.scale};
  const double q_ulp = std::ldexp(1.0, -cfg.q_frac), y_ulp = std::ldexp(1.0, -cfg.y_frac);
  // The top code also holds q_full up to 2 when stage 1 rounds half-up.
  const bool top_to_two = K.qs > 0 && K.half_up;

  // Stage 1's rounding h and the inputs' dq(q') = |q - q'| of the exact
  // vectors' q from the codes' exact q' (both in q units).
  const double h = K.qs <= 0 ? 0.0 : (K.half_up ? 0.5 : 1.0) * q_ulp;
  const double e = std::sqrt(1.5) * std::ldexp(1.0, -(cfg.input_bits - 1));
  const bool chord = cfg.mode == AngleMode::chord;
  auto dq = [&](double q) { return chord ? 4 * e * std::sqrt(q) + 4 * e * e : 4 * e + 2 * e * e; };

  const Reachable reach{K.qs <= 0, chord, -K.qs};

  std::int64_t n_lo = 0, n_hi = 0;
  if (spec.per_pixel) n_lo = model.quantize_n(spec.n_lo), n_hi = model.quantize_n(spec.n);
  b.n_codes = static_cast<std::uint64_t>(n_hi - n_lo + 1);
  // D and the e2e bound over the n codes [lo, hi].
  struct Part {
    double d = 0, e2e = 0;
    std::int64_t worst_q = 0, worst_n = 0;
    std::uint64_t evaluated = 0;
  };
  auto over = [&](std::int64_t lo, std::int64_t hi) {
    Part r;
    Scanner s(model, mi);
    std::vector<End> ends;
    for (std::int64_t nc = lo; nc <= hi; ++nc) {
      LobeOfQ lobe = lobe0;
      if (spec.per_pixel) lobe.n = model.n_value(nc);
      const std::vector<End>& found = scan == BoundScan::runs ? s.runs(nc, cfg.y_frac) : s.every_code(nc);
      // In code order the ends pair up: each run's first code, then its last;
      // each narrowed to the codes stage 1 can hand on (none left: no run).
      ends.assign(found.begin(), found.end());
      std::sort(ends.begin(), ends.end(), [](const End& x, const End& y) { return x.q < y.q; });
      std::size_t kept = 0;
      for (std::size_t i = 0; i + 1 < ends.size(); i += 2) {
        const std::int64_t f = reach.up(ends[i].q, ends[i + 1].q), l = reach.down(ends[i + 1].q);
        if (f <= l) ends[kept++] = {f, ends[i].y}, ends[kept++] = {l, ends[i + 1].y};
      }
      ends.resize(kept);
      auto err = [&](std::int64_t y, double q) { return std::fabs(static_cast<double>(y) * y_ulp - lobe(q)) / y_ulp; };
      auto note = [&](double d, std::int64_t q) {
        if (d > r.d) r.d = d, r.worst_q = q, r.worst_n = spec.per_pixel ? nc : 0;
      };
      for (std::size_t i = 0; i + 1 < ends.size(); i += 2) {
        const End &first = ends[i], &last = ends[i + 1];
        note(err(first.y, first.q * q_ulp), first.q);
        note(err(last.y, last.q * q_ulp), last.q);
        // The exact vectors' q of any sample in the run: the run's q codes
        // widened by stage 1's rounding (the top code's to 2), then by dq.
        const bool top_run = last.q == K.q_max && top_to_two;
        const double hi_q = top_run ? 2.0 : last.q * q_ulp + h;
        const double lo_q = std::max(0.0, first.q * q_ulp - h - dq(hi_q)), top_q = std::min(4.0, hi_q + dq(hi_q));
        r.e2e = std::max({r.e2e, err(first.y, lo_q), err(last.y, top_q)});
        if (top_run) note(err(last.y, 2.0), last.q);  // so that S E1 bounds the top code's rounding too
      }
      // q_full >= 2 (t_le0): y = 0 where the exact vectors' q may be 2 - dq(2).
      r.e2e = std::max(r.e2e, err(0, 2.0 - dq(2.0)));
    }
    r.evaluated = s.evaluated();
    return r;
  };
  const Part r = over(n_lo, n_hi);
  b.q_codes_max_ulp = r.d, b.worst_q = r.worst_q, b.worst_n_code = r.worst_n;
  b.e2e_max_ulp_bound = r.e2e;
  b.evaluated = r.evaluated;
  const double n_top = spec.per_pixel ? model.n_value(n_hi) : spec.n;

  const double a = cfg.cos_power() ? 1.0 : spec.scale;
  b.slope_ulp = a * n_top / 2 * std::ldexp(1.0, cfg.y_frac - cfg.q_frac);
  b.stage1_q_ulps = h / q_ulp;
  b.input_q_ulps = dq(2.0) / q_ulp;
  b.datapath_max_ulp_bound = b.q_codes_max_ulp + b.slope_ulp * b.stage1_q_ulps;
  return b;
}

}  // namespace lobefx
