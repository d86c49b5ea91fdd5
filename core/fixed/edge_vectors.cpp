// The edges of edge_vectors.hpp. Everything after stage 1 is a function of
// the q code (for a material context), monotone in it where a search needs it
// (w_r, theta2 rise with q; c, y fall), so each edge is found as a q code by
// bisection or by solving the rounding's congruence, then given input codes
// (q_codes.hpp). Units with few q codes are searched over every one.
#include <algorithm>
#include <bit>
#include <unordered_map>

#include "edge_vectors.hpp"
#include "q_codes.hpp"
#include "unit_stages.hpp"

namespace lobefx {

namespace {

using fx::i128;
using u64 = std::uint64_t;
using u128 = unsigned __int128;

// The inverse of an odd a modulo 2^64 (Newton's iteration).
u64 inverse_odd(u64 a) {
  u64 x = a;
  for (int i = 0; i < 6; ++i) x *= 2 - a * x;
  return x;
}

// The f in [0, 2^s) with d f == t (mod 2^s): f0 + k step, k = 0 .. count - 1
// (none when d = 0 or t is not a multiple of d's power of two).
std::vector<std::int64_t> solve_linear(std::int64_t d, std::int64_t t, int s, int count) {
  if (d == 0 || s <= 0 || s > 62) return {};
  const auto ud = static_cast<u64>(d);
  const int a = std::countr_zero(ud);
  if (a >= s || (t & ((std::int64_t{1} << a) - 1)) != 0) return {};
  const u64 mod = u64{1} << (s - a);
  const u64 f0 = (static_cast<u64>(t >> a) * inverse_odd(ud >> a)) & (mod - 1);
  std::vector<std::int64_t> v;
  for (u64 f = f0; f < (u64{1} << s) && static_cast<int>(v.size()) < count; f += mod)
    v.push_back(static_cast<std::int64_t>(f));
  return v;
}

// The low s bits of v, as a rounding by s drops them.
Dropped low(i128 v, int s) {
  if (s <= 0 || s > 62) return {};
  return {static_cast<std::int64_t>(v & ((i128{1} << s) - 1)), s};
}

constexpr std::int64_t kWindow = 1024;  // q codes (and stage values) each side of a lobe's centre

class Builder {
 public:
  explicit Builder(const UnitModel& m)
      : m_(m), K_(m.shape()), R_(m.r_table().entries.data()), C_(m.c_table().entries.data()),
        small_(K_.q_lim < (std::int64_t{1} << 12)) {}

  std::vector<EdgeVector> run() {
    shared_clamps();
    r_table_ends();
    for (const EdgeContext& e : edge_contexts(m_)) {
      const Ctx c = context(e.material, e.n);
      for (const auto& s : shared_) emit_codes(c, s);
      roundings(c);
      if (!K_.lut) c_table_ends(c);
      context_clamps(c);
    }
    for (std::uint32_t mi = 0; mi < m_.materials().size(); ++mi)
      if (m_.materials()[mi].per_pixel) pixel_edges(mi);
    return std::move(out_);
  }

 private:
  struct Ctx {
    std::uint32_t mi = 0, n = 0;
    MaterialConsts px;
    std::int64_t qc = 0;  // the first q at the cut (q_lim + 1: none)
    std::int64_t qb = 0;  // the lobe's centre
  };
  // A vector found once and emitted for every context.
  struct Shared {
    InputCodes in;
    EdgeKind kind;
    EdgePoint point;
    std::int64_t index;
  };

  Ctx context(std::uint32_t mi, std::uint32_t n) const {
    Ctx c;
    c.mi = mi, c.n = n;
    c.px = m_.pixel_consts(m_.materials()[mi], n);
    // The lobe's end: the cut (lut: where the material's table reaches 0).
    c.qc = K_.lut ? first(0, K_.q_lim, [&](std::int64_t q) { return detail::stage_lut(K_, R_, c.px.s2, q) <= 0; })
                  : first(0, K_.q_lim, [&](std::int64_t q) { return w_r(c, q) >= K_.w_cut; });
    c.qb = std::clamp<std::int64_t>(c.qc / 4, std::min<std::int64_t>(1, K_.q_lim), K_.q_lim);
    return c;
  }
  StageTrace S(const Ctx& c, std::int64_t q) const {
    StageTrace t = stages_of_q(m_, c.px, q);
    t.material = c.mi;
    t.per_pixel = m_.materials()[c.mi].per_pixel;
    t.n_code = t.per_pixel ? c.n : 0;
    return t;
  }
  std::int64_t theta2(std::int64_t q) const {
    return detail::stage_theta2(K_, q, detail::stage_r(K_, R_, q));
  }
  std::int64_t w_r(const Ctx& c, std::int64_t q) const { return detail::stage_w(K_, c.px.s2, theta2(q)); }

  // The smallest q in [lo, hi] with pred(q), pred false then true; hi + 1 if none.
  template <class P>
  static std::int64_t first(std::int64_t lo, std::int64_t hi, P pred) {
    std::int64_t a = lo, b = hi + 1;
    while (a < b) {
      const std::int64_t mid = a + (b - a) / 2;
      if (pred(mid)) b = mid;
      else a = mid + 1;
    }
    return a;
  }
  const std::optional<InputCodes>& codes(std::int64_t q) {
    auto it = codes_.find(q);
    if (it == codes_.end()) it = codes_.emplace(q, codes_for_q(m_, q)).first;
    return it->second;
  }
  // q, or the nearest q toward `to` that input codes reach (a few steps at most).
  std::optional<std::int64_t> reach(std::int64_t q, std::int64_t to) {
    const std::int64_t step = to >= q ? 1 : -1;
    for (int i = 0; i < 64; ++i, q += step) {
      if (q < 0 || q > K_.q_lim || (step > 0 ? q > to : q < to)) return std::nullopt;
      if (codes(q)) return q;
    }
    return std::nullopt;
  }

  void emit_codes(const Ctx& c, const Shared& s) { emit_codes(c, s.in, s.kind, s.point, 0, s.index); }
  void emit_codes(const Ctx& c, const InputCodes& in, EdgeKind k, EdgePoint p, int j = 0, std::int64_t index = 0) {
    EdgeVector v;
    v.in = in, v.material = c.mi, v.n = c.n, v.kind = k, v.point = p, v.j = j, v.index = index;
    out_.push_back(v);
  }
  void emit(const Ctx& c, std::optional<std::int64_t> q, EdgeKind k, EdgePoint p, int j = 0, std::int64_t index = 0) {
    if (q && codes(*q)) emit_codes(c, *codes(*q), k, p, j, index);
  }
  void share(const std::optional<InputCodes>& in, EdgeKind k, EdgePoint p, std::int64_t index = 0) {
    if (in) shared_.push_back({*in, k, p, index});
  }

  // --- roundings ---------------------------------------------------------
  // Of the candidate q codes: one whose dropped bits at the point are the
  // half and one at half - 1, or else the nearest on each side.
  void select(const Ctx& c, EdgePoint p, int j, std::vector<std::int64_t> qs) {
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
  // The q codes around centre and a spread over the whole range (every one
  // in a small unit).
  std::vector<std::int64_t> window(std::int64_t centre) const {
    std::vector<std::int64_t> v;
    const std::int64_t lo = small_ ? 0 : std::max<std::int64_t>(0, centre - kWindow);
    const std::int64_t hi = small_ ? K_.q_lim : std::min(K_.q_lim, centre + kWindow);
    for (std::int64_t q = lo; q <= hi; ++q) v.push_back(q);
    if (!small_)
      for (std::int64_t i = 0; i < kWindow; ++i) v.push_back(K_.q_lim / kWindow * i + i % 7);
    return v;
  }
  // q codes for values of a stage value V (falling in q over [lo, hi]) whose
  // rounding at the point comes nearest the half on each side: bits(v) gives
  // the dropped bits and width for the value v.
  template <class Value, class Bits>
  void by_value(std::vector<std::int64_t>& qs, std::int64_t lo, std::int64_t hi, std::int64_t vlo, std::int64_t vhi,
                Value value, Bits bits) const {
    if (small_ || lo > hi) return;
    struct Cand {
      std::int64_t v, dist;
      bool above;
    };
    std::vector<Cand> cs;
    for (std::int64_t v = vlo; v <= vhi; ++v) {
      const Dropped d = bits(v);
      if (d.width == 0) continue;
      const std::int64_t half = std::int64_t{1} << (d.width - 1);
      cs.push_back(d.bits >= half ? Cand{v, d.bits - half, true} : Cand{v, half - 1 - d.bits, false});
    }
    std::stable_sort(cs.begin(), cs.end(), [](const Cand& a, const Cand& b) { return a.dist < b.dist; });
    int n_above = 0, n_below = 0;
    for (const Cand& x : cs) {
      int& n = x.above ? n_above : n_below;
      if (n >= 24) continue;
      const std::int64_t q = first(lo, hi, [&](std::int64_t q) { return value(q) <= x.v; });
      if (q <= hi && value(q) == x.v) {
        qs.push_back(q);
        ++n;
      }
    }
  }
  void roundings(const Ctx& c) {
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
    if (K_.lut) {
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
      if (K_.blinn) {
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
  StageTrace chain(const StageTrace& b, std::int64_t v, int k) const {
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
  void q_round(const Ctx& c) {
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
  void w_round(const Ctx& c, const StageTrace& b) {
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
  void c_interp(const Ctx& c, const StageTrace& b) {
    std::vector<std::int64_t> qs = window(c.qb);
    if (!small_) {
      const std::int64_t e = K_.blinn ? b.w >> K_.wf : 0;
      const std::int64_t n_int = K_.blinn ? std::int64_t{1} << m_.config().c_addr_bits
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
  void blinn_y(const Ctx& c, const StageTrace& b, std::int64_t lobe_hi) {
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

  // --- interval ends -------------------------------------------------------
  void r_table_ends() {
    for (std::int64_t i = 0; (i << K_.rs) <= K_.q_lim; ++i) {
      const std::int64_t lo = i << K_.rs, hi = std::min(K_.q_lim, ((i + 1) << K_.rs) - 1);
      if (const auto q = reach(lo, hi)) share(codes(*q), EdgeKind::interval_start, EdgePoint::r_table, i);
      if (const auto q = reach(hi, lo)) share(codes(*q), EdgeKind::interval_end, EdgePoint::r_table, i);
    }
  }
  // Ends of the w intervals [wlo, whi] (C's or 2^-f's, or the steps of e).
  void w_interval(const Ctx& c, std::int64_t wlo, std::int64_t whi, EdgePoint p, std::int64_t index) {
    auto at = [&](std::int64_t w) { return first(0, K_.q_lim, [&](std::int64_t q) { return w_r(c, q) >= w; }); };
    const std::int64_t qs = at(wlo), qe = at(whi + 1) - 1;
    if (qs > K_.q_lim || qs > qe) return;  // no q lands in it
    emit(c, reach(qs, qe), EdgeKind::interval_start, p, 0, index);
    emit(c, reach(qe, qs), EdgeKind::interval_end, p, 0, index);
  }
  void c_table_ends(const Ctx& c) {
    const std::int64_t span = std::int64_t{1} << K_.cs;
    const std::int64_t f_end = K_.blinn ? std::min(K_.w_cut, std::int64_t{1} << K_.wf) : K_.w_cut;  // e = 0
    for (std::int64_t i = 0; i * span < f_end; ++i)
      w_interval(c, i * span, std::min((i + 1) * span, f_end) - 1, EdgePoint::c_table, i);
    if (K_.blinn)
      for (std::int64_t e = 0; (e << K_.wf) < K_.w_cut; ++e)
        w_interval(c, e << K_.wf, std::min((e + 1) << K_.wf, K_.w_cut) - 1, EdgePoint::exp_shift, e);
  }

  // --- saturations and clamps, from both sides ------------------------------
  // The same for every context: stage 1's and stage 2's.
  void shared_clamps() {
    const std::int64_t two = K_.two;
    if (K_.qs > 0 && K_.half_up) {
      const auto [lo, hi] = q_full_window(m_, K_.q_max + 1);
      share(codes_for_q_full(m_, lo, std::min(hi, two - 1)), EdgeKind::clamp_outside, EdgePoint::q_sat);
      share(codes_for_q_full(m_, lo, lo), EdgeKind::clamp_outside, EdgePoint::q_sat);
      const auto [lo2, hi2] = q_full_window(m_, K_.q_max);
      share(codes_for_q_full(m_, lo2, std::min(hi2, two - 1)), EdgeKind::clamp_inside, EdgePoint::q_sat);
    }
    share(codes_for_q_full(m_, two - 64, two - 1), EdgeKind::clamp_inside, EdgePoint::t_le0);
    share(codes_for_q_full(m_, two, two), EdgeKind::clamp_outside, EdgePoint::t_le0);
    if (m_.config().r_range_bits > 0) {
      if (const auto q = reach(K_.q_lim, 0)) share(codes(*q), EdgeKind::clamp_inside, EdgePoint::q_range);
      for (std::int64_t q = K_.q_lim + 1; q <= std::min(K_.q_max, K_.q_lim + 64); ++q)
        if (const auto in = codes_for_q(m_, q)) {
          share(in, EdgeKind::clamp_outside, EdgePoint::q_range);
          break;
        }
    }
    if (!K_.lut) {
      auto raw = [&](std::int64_t q) {
        const u128 v = static_cast<u128>(q) * static_cast<u128>(detail::stage_r(K_, R_, q)) + K_.t_half;
        return v >> K_.ts > static_cast<u128>(K_.t_max);
      };
      const std::int64_t q0 = first(0, K_.q_lim, raw);
      if (q0 <= K_.q_lim) {
        if (const auto q = reach(q0, K_.q_lim)) share(codes(*q), EdgeKind::clamp_outside, EdgePoint::theta2_sat);
        if (const auto q = reach(q0 - 1, 0)) share(codes(*q), EdgeKind::clamp_inside, EdgePoint::theta2_sat);
      }
    }
    if (!K_.chord) {
      share(codes_for_q_full(m_, 0, 0), EdgeKind::clamp_inside, EdgePoint::q_full_zero);
      share(dot_codes_for_p(m_, two / 2 + 1), EdgeKind::clamp_outside, EdgePoint::q_full_zero);
    }
  }
  void context_clamps(const Ctx& c) {
    if (!K_.lut && c.qc <= K_.q_lim) {
      emit(c, reach(c.qc, K_.q_lim), EdgeKind::clamp_outside, EdgePoint::w_cut);
      emit(c, reach(c.qc - 1, 0), EdgeKind::clamp_inside, EdgePoint::w_cut);
    }
    if (!K_.lut && !K_.blinn && c.qc >= 1) {
      auto c_i = [&](std::int64_t q) { return S(c, q).c_i; };
      const std::int64_t top = c.qc - 1;
      if (c_i(top) < 0) {
        const std::int64_t q0 = first(0, top, [&](std::int64_t q) { return c_i(q) < 0; });
        emit(c, reach(q0, top), EdgeKind::clamp_outside, EdgePoint::c_low);
        emit(c, reach(q0 - 1, 0), EdgeKind::clamp_inside, EdgePoint::c_low);
      }
      if (c_i(0) > K_.one) {
        const std::int64_t q0 = first(0, top, [&](std::int64_t q) { return c_i(q) <= K_.one; });
        emit(c, reach(q0 - 1, 0), EdgeKind::clamp_outside, EdgePoint::c_high);
        emit(c, reach(q0, top), EdgeKind::clamp_inside, EdgePoint::c_high);
      }
    }
    if (K_.normalise) {
      auto sat = [&](std::int64_t q) {
        const StageTrace t = S(c, q);
        return ((static_cast<u128>(t.coef) * static_cast<u128>(t.y) + K_.o_half) >> K_.os) > static_cast<u128>(K_.o_max);
      };
      if (sat(0)) {
        const std::int64_t q0 = first(0, K_.q_lim, [&](std::int64_t q) { return !sat(q); });
        emit(c, reach(q0 - 1, 0), EdgeKind::clamp_outside, EdgePoint::out_sat);
        emit(c, reach(q0, K_.q_lim), EdgeKind::clamp_inside, EdgePoint::out_sat);
      }
    }
  }
  // A per-pixel material's n: its s2 and coef roundings and clamps (a vector
  // at the lobe's centre for that n).
  void pixel_edges(std::uint32_t mi) {
    const MaterialConsts& mc = m_.materials()[mi];
    const std::int64_t n_top = m_.config().n_fmt().max_raw();
    auto at_n = [&](std::int64_t n, EdgeKind k, EdgePoint p) {
      if (n < 0 || n > n_top) return;
      const Ctx c = context(mi, static_cast<std::uint32_t>(n));
      emit(c, reach(c.qb, K_.q_lim), k, p);
    };
    const int ps = K_.ps;
    auto raw = [&](std::int64_t n, std::int64_t slope) {
      return static_cast<std::int64_t>(fx::shift_round(i128{n} * slope, ps, m_.config().rounding));
    };
    // Roundings: over every n code when there are few, else the solved ones.
    for (const EdgePoint p : {EdgePoint::s2_round, EdgePoint::coef_round}) {
      if (p == EdgePoint::coef_round && !K_.normalise) continue;
      const std::int64_t slope = p == EdgePoint::s2_round ? mc.s2_slope : mc.coef_slope;
      if (ps <= 0 || ps > 62) continue;
      const std::int64_t half = std::int64_t{1} << (ps - 1), mask = (half << 1) - 1;
      std::int64_t best_a = -1, da = 0, best_b = -1, db = 0;
      const std::int64_t scan = std::min<std::int64_t>(n_top, (1 << 20) - 1);
      for (std::int64_t n = 0; n <= scan; ++n) {
        const std::int64_t bits = static_cast<std::int64_t>((i128{n} * slope) & mask);
        if (bits >= half && (best_a < 0 || bits - half < da)) best_a = n, da = bits - half;
        if (bits < half && (best_b < 0 || half - 1 - bits < db)) best_b = n, db = half - 1 - bits;
      }
      if (best_a >= 0) at_n(best_a, da == 0 ? EdgeKind::rounding_half : EdgeKind::rounding_nearest_above, p);
      if (best_b >= 0) at_n(best_b, db == 0 ? EdgeKind::rounding_below_half : EdgeKind::rounding_nearest_below, p);
    }
    // Clamps: raw s2 and coef rise with n.
    const std::int64_t s2_max = m_.config().s2_fmt().max_raw(), coef_max = m_.config().coef_fmt().max_raw();
    auto first_n = [&](auto pred) { return first(0, n_top, pred); };
    if (raw(n_top, mc.s2_slope) > s2_max) {
      const std::int64_t n0 = first_n([&](std::int64_t n) { return raw(n, mc.s2_slope) > s2_max; });
      at_n(n0, EdgeKind::clamp_outside, EdgePoint::s2_sat);
      at_n(n0 - 1, EdgeKind::clamp_inside, EdgePoint::s2_sat);
    }
    if (!K_.normalise) return;
    auto coef = [&](std::int64_t n) { return raw(n, mc.coef_slope) + mc.coef_offset; };
    if (coef(0) < 0) {
      const std::int64_t n0 = first_n([&](std::int64_t n) { return coef(n) >= 0; });
      at_n(n0 - 1, EdgeKind::clamp_outside, EdgePoint::coef_low);
      at_n(n0, EdgeKind::clamp_inside, EdgePoint::coef_low);
    }
    if (coef(n_top) > coef_max) {
      const std::int64_t n0 = first_n([&](std::int64_t n) { return coef(n) > coef_max; });
      at_n(n0, EdgeKind::clamp_outside, EdgePoint::coef_high);
      at_n(n0 - 1, EdgeKind::clamp_inside, EdgePoint::coef_high);
    }
  }

  const UnitModel& m_;
  const DatapathShape& K_;
  const std::int64_t *R_, *C_;
  bool small_;  // few enough q codes to try every one
  std::vector<EdgeVector> out_;
  std::vector<Shared> shared_;
  std::unordered_map<std::int64_t, std::optional<InputCodes>> codes_;
};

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
  std::vector<EdgeVector> v = Builder(m).run();
  std::erase_if(v, [&](const EdgeVector& e) { return !confirmed(m, e); });
  return v;
}

}  // namespace lobefx
