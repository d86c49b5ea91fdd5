// The edges of the roundings (edge_builder.hpp), and edge_vectors(): all the
// builder's edges, each confirmed on the model's trace.
#include "edge_builder.hpp"

namespace lobefx {
namespace detail {

std::vector<EdgeVector> EdgeBuilder::run() {
  shared_clamps();
  r_table_ends();
  for (const EdgeContext& e : edge_contexts(m_)) {
    const Ctx c = context(e.material, e.n);
    for (const auto& s : shared_) emit_codes(c, s);
    roundings(c);
    if (!K_.table_lobe) c_table_ends(c);
    context_clamps(c);
  }
  for (std::uint32_t mi = 0; mi < m_.materials().size(); ++mi)
    if (m_.materials()[mi].per_pixel) pixel_edges(mi);
  return std::move(out_);
}

// Of the candidate q codes: one whose dropped bits at the point are the
// half and one at half - 1, or else the nearest on each side.
void EdgeBuilder::select(const Ctx& c, EdgePoint p, int j, std::vector<std::int64_t> qs) {
  std::sort(qs.begin(), qs.end());
  qs.erase(std::unique(qs.begin(), qs.end()), qs.end());
  struct Cand {
    std::int64_t q, dist;
  };
  std::vector<Cand> above, below;
  for (const std::int64_t q : qs) {
    if (q < 0 || q > K_.q_lim) continue;
    const Dropped d = dropped_bits(m_, S(c, q), p, j);
    if (d.width == 0) continue;
    const std::int64_t half = std::int64_t{1} << (d.width - 1);
    if (d.bits >= half) above.push_back({q, d.bits - half});
    else below.push_back({q, half - 1 - d.bits});
  }
  auto pick = [&](std::vector<Cand>& v, EdgeKind exact, EdgeKind nearest) {
    std::stable_sort(v.begin(), v.end(), [](const Cand& a, const Cand& b) { return a.dist < b.dist; });
    for (const Cand& x : v)
      if (codes(x.q)) {
        emit(c, x.q, x.dist == 0 ? exact : nearest, p, j);
        return;
      }
  };
  pick(above, EdgeKind::rounding_half, EdgeKind::rounding_nearest_above);
  pick(below, EdgeKind::rounding_below_half, EdgeKind::rounding_nearest_below);
}

void EdgeBuilder::roundings(const Ctx& c) {
  const StageTrace b = S(c, c.qb);
  const std::int64_t lobe_hi = std::max<std::int64_t>(0, std::min(K_.q_lim, c.qc - 1));
  // Stage 1: q_full = (q << qs) + the half (or half - 1), exactly.
  if (K_.qs > 0) q_round(c);
  // The R (L/q, lut) table's interpolation: f_r solves (r1 - r0) f_r == half.
  {
    std::vector<std::int64_t> qs = window(c.qb);
    if (!small_)
      for (std::int64_t di = -8; di <= 8; ++di) {  // (half - 1 needs an odd step)
        const std::int64_t i = (c.qb >> K_.rs) + di;
        if (i < 0 || (i << K_.rs) > K_.q_lim) continue;
        const StageTrace t = S(c, i << K_.rs);
        for (const std::int64_t tgt : {K_.r_half, K_.r_half - 1})
          for (const std::int64_t f : solve_linear(t.r1 - t.r0, tgt, K_.rs, 8)) qs.push_back((i << K_.rs) + f);
      }
    select(c, EdgePoint::r_interp, 0, qs);
  }
  if (K_.table_lobe) {
    std::vector<std::int64_t> qs = window(c.qb);
    by_value(qs, 0, K_.q_lim, b.r - kWindow, b.r + kWindow, [&](std::int64_t q) { return S(c, q).r; },
             [&](std::int64_t v) { return low(v, K_.ys); });
    select(c, EdgePoint::y_round, 0, qs);
  } else {
    // theta2 = rnd(q r): no congruence to solve (r moves with q); the nearest in two windows.
    std::vector<std::int64_t> qs = window(c.qb);
    const std::vector<std::int64_t> more = window(c.qb / 3);
    qs.insert(qs.end(), more.begin(), more.end());
    select(c, EdgePoint::theta2_round, 0, qs);
    w_round(c, b);
    c_interp(c, b);
    if (K_.exp_stage) {
      blinn_y(c, b, lobe_hi);
    } else {
      const std::int64_t clo = std::max<std::int64_t>(0, b.c - kWindow), chi = std::min(K_.one, b.c + kWindow);
      auto c_of = [&](std::int64_t q) { return S(c, q).c; };
      for (int j = 2; j <= std::min(c.px.k, K_.k_max); ++j) {
        std::vector<std::int64_t> qp = window(c.qb);
        by_value(qp, 0, lobe_hi, clo, chi, c_of,
                 [&](std::int64_t v) { return dropped_bits(m_, chain(b, v, c.px.k), EdgePoint::power_round, j); });
        select(c, EdgePoint::power_round, j, qp);
      }
      std::vector<std::int64_t> qy = window(c.qb);
      by_value(qy, 0, lobe_hi, clo, chi, c_of,
               [&](std::int64_t v) { return dropped_bits(m_, chain(b, v, c.px.k), EdgePoint::y_round); });
      select(c, EdgePoint::y_round, 0, qy);
    }
  }
  if (K_.normalise) {
    // out = rnd(coef y): y solves coef y == half where it can (y <= 1), else the nearest.
    std::vector<std::int64_t> qs = window(c.qb);
    const std::int64_t ymax = std::int64_t{1} << m_.config().y_frac;
    auto y_of = [&](std::int64_t q) { return S(c, q).y; };
    auto bits = [&](std::int64_t v) { return low(i128{c.px.coef} * v, K_.os); };
    by_value(qs, 0, K_.q_lim, std::max<std::int64_t>(0, b.y - kWindow), std::min(ymax, b.y + kWindow), y_of, bits);
    for (const std::int64_t tgt : {static_cast<std::int64_t>(K_.o_half), static_cast<std::int64_t>(K_.o_half) - 1})
      for (const std::int64_t y : solve_linear(c.px.coef, tgt, K_.os, 4))
        if (y <= ymax) by_value(qs, 0, K_.q_lim, y, y, y_of, bits);
    select(c, EdgePoint::out_round, 0, qs);
  }
}

// The power chain of the trace b with c replaced by v (k stages used).
StageTrace EdgeBuilder::chain(const StageTrace& b, std::int64_t v, int k) const {
  StageTrace t = b;
  t.c = v;
  std::int64_t p = v;
  t.p[0] = p;
  for (int j = 2; j <= K_.k_max; ++j) {
    if (j <= k) p = detail::power_step(K_, p, v);
    t.p[static_cast<std::size_t>(j - 1)] = p;
  }
  return t;
}

void EdgeBuilder::q_round(const Ctx& c) {
  const std::int64_t mask = (std::int64_t{1} << K_.qs) - 1;
  auto try_bits = [&](std::int64_t bits, EdgeKind k) {
    for (std::int64_t a = c.qb; a < c.qb + 8 && a <= K_.q_lim; ++a) {
      const std::int64_t v = (a << K_.qs) + bits;
      if (v >= K_.two) return false;
      if (const auto in = codes_for_q_full(m_, v, v)) {
        emit_codes(c, *in, k, EdgePoint::q_round);
        return true;
      }
    }
    return false;
  };
  // The exact value, else the nearest on its side (dot mode: q_full is even).
  if (!try_bits(K_.q_half, EdgeKind::rounding_half))
    for (std::int64_t d = 1; d <= 8 && K_.q_half + d <= mask; ++d)
      if (try_bits(K_.q_half + d, EdgeKind::rounding_nearest_above)) break;
  if (!try_bits(K_.q_half - 1, EdgeKind::rounding_below_half))
    for (std::int64_t d = 1; d <= 8 && K_.q_half - 1 - d >= 0; ++d)
      if (try_bits(K_.q_half - 1 - d, EdgeKind::rounding_nearest_below)) break;
}

// w_r = rnd(s2 theta2): theta2 solves s2 theta2 == half; the q that gives it.
void EdgeBuilder::w_round(const Ctx& c, const StageTrace& b) {
  std::vector<std::int64_t> qs = window(c.qb);
  if (!small_ && c.px.s2 != 0) {
    const int a = std::countr_zero(static_cast<u64>(c.px.s2));
    const std::int64_t step = a < K_.ws ? std::int64_t{1} << (K_.ws - a) : 0;
    for (const std::int64_t tgt : {static_cast<std::int64_t>(K_.w_half), static_cast<std::int64_t>(K_.w_half) - 1}) {
      const auto sol = solve_linear(c.px.s2, tgt, K_.ws, 1);
      if (sol.empty() || step == 0) continue;
      const std::int64_t base = b.theta2 - (((b.theta2 - sol[0]) % step) + step) % step;
      for (std::int64_t k = -8; k <= 8; ++k) {
        const std::int64_t th = base + k * step;
        if (th < 0) continue;
        const std::int64_t q = first(0, K_.q_lim, [&](std::int64_t x) { return theta2(x) >= th; });
        if (q <= K_.q_lim && theta2(q) == th) qs.push_back(q);
      }
    }
  }
  select(c, EdgePoint::w_round, 0, qs);
}

// C (2^-f) interpolation: f_c solves (c1 - c0) f_c == half; the q whose w gives it.
void EdgeBuilder::c_interp(const Ctx& c, const StageTrace& b) {
  std::vector<std::int64_t> qs = window(c.qb);
  if (!small_) {
    const std::int64_t e = K_.exp_stage ? b.w >> K_.wf : 0;
    const std::int64_t n_int = K_.exp_stage ? std::int64_t{1} << m_.config().c_addr_bits
                                        : static_cast<std::int64_t>(m_.c_table().entries.size()) - 1;
    // Every interval: w lands on a given value only at some q codes.
    for (std::int64_t i = 0; i < n_int; ++i) {
      const std::int64_t w0 = (e << K_.wf) + (i << K_.cs);
      for (const std::int64_t tgt : {K_.c_half, K_.c_half - 1})
        for (const std::int64_t fc : solve_linear(C_[i + 1] - C_[i], tgt, K_.cs, 4)) {
          const std::int64_t w = w0 + fc;
          if (w >= K_.w_cut) continue;
          const std::int64_t q = first(0, K_.q_lim, [&](std::int64_t x) { return w_r(c, x) >= w; });
          if (q <= K_.q_lim && w_r(c, q) == w) qs.push_back(q);
        }
    }
  }
  select(c, EdgePoint::c_interp, 0, qs);
}

// Blinn's y = rnd(c, ys + e): c within the e of the lobe's centre.
void EdgeBuilder::blinn_y(const Ctx& c, const StageTrace& b, std::int64_t lobe_hi) {
  std::vector<std::int64_t> qs = window(c.qb);
  const std::int64_t e = b.w >> K_.wf;
  const std::int64_t lo = first(0, lobe_hi, [&](std::int64_t q) { return w_r(c, q) >= (e << K_.wf); });
  const std::int64_t hi = first(0, lobe_hi, [&](std::int64_t q) { return w_r(c, q) >= ((e + 1) << K_.wf); }) - 1;
  const std::int64_t half1 = std::int64_t{1} << (m_.config().c_frac - 1);
  by_value(qs, lo, hi, std::max(half1, b.c - kWindow), std::min(K_.one, b.c + kWindow),
           [&](std::int64_t q) { return S(c, q).c; },
           [&](std::int64_t v) { return low(v, K_.ys + static_cast<int>(e)); });
  select(c, EdgePoint::y_round, 0, qs);
}

}  // namespace detail

namespace {

// Whether the model computes what v's label says (the rounding and interval
// labels; the clamps are checked by the tests against the model's trace).
bool confirmed(const UnitModel& m, const EdgeVector& v) {
  const StageTrace t = m.trace(v.in, v.material, v.n);
  switch (v.kind) {
    case EdgeKind::rounding_half:
    case EdgeKind::rounding_below_half:
    case EdgeKind::rounding_nearest_above:
    case EdgeKind::rounding_nearest_below: {
      const Dropped d = dropped_bits(m, t, v.point, v.j);
      if (d.width == 0) return false;
      const std::int64_t half = std::int64_t{1} << (d.width - 1);
      if (v.kind == EdgeKind::rounding_half) return d.bits == half;
      if (v.kind == EdgeKind::rounding_below_half) return d.bits == half - 1;
      if (v.kind == EdgeKind::rounding_nearest_above) return d.bits > half;
      return d.bits < half - 1;
    }
    case EdgeKind::interval_start:
    case EdgeKind::interval_end:
      if (v.point == EdgePoint::r_table) return t.i_r == v.index && !t.t_le0 && !t.q_hi;
      if (v.point == EdgePoint::exp_shift) return t.e == v.index && !t.cut;
      return t.i_c == v.index && t.e == 0 && !t.cut && !t.t_le0;
    default: return true;
  }
}

}  // namespace

std::vector<EdgeVector> edge_vectors(const UnitModel& m) {
  std::vector<EdgeVector> v = detail::EdgeBuilder(m).run();
  std::erase_if(v, [&](const EdgeVector& e) { return !confirmed(m, e); });
  return v;
}

}  // namespace lobefx
