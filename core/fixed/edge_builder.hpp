#pragma once
// The builder of the edges of edge_vectors.hpp (internal to core/fixed):
// edge_vectors.cpp finds the roundings' edges, edge_limits.cpp the table
// intervals' ends and the saturations and clamps. Everything after stage 1
// is a function of the q code (for a material context), monotone in it
// where a search needs it (w_r, theta2 rise with q; c, y fall), so each edge
// is found as a q code by bisection or by solving the rounding's
// congruence, then given input codes (q_codes.hpp). Units with few q codes
// are searched over every one.
#include <algorithm>
#include <bit>
#include <optional>
#include <unordered_map>
#include <vector>

#include "edge_vectors.hpp"
#include "q_codes.hpp"
#include "unit_stages.hpp"

namespace lobefx::detail {

using fx::i128;
using u64 = std::uint64_t;
using u128 = unsigned __int128;

// The inverse of an odd a modulo 2^64 (Newton's iteration).
inline u64 inverse_odd(u64 a) {
  u64 x = a;
  for (int i = 0; i < 6; ++i) x *= 2 - a * x;
  return x;
}

// The f in [0, 2^s) with d f == t (mod 2^s): f0 + k step, k = 0 .. count - 1
// (none when d = 0 or t is not a multiple of d's power of two).
inline std::vector<std::int64_t> solve_linear(std::int64_t d, std::int64_t t, int s, int count) {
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
inline Dropped low(i128 v, int s) {
  if (s <= 0 || s > 62) return {};
  return {static_cast<std::int64_t>(v & ((i128{1} << s) - 1)), s};
}

inline constexpr std::int64_t kWindow = 1024;  // q codes (and stage values) each side of a lobe's centre

class EdgeBuilder {
 public:
  explicit EdgeBuilder(const UnitModel& m)
      : m_(m), K_(m.shape()), R_(m.r_table().entries.data()), C_(m.c_table().entries.data()),
        small_(K_.q_lim < (std::int64_t{1} << 12)) {}

  std::vector<EdgeVector> run();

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
    c.qc = K_.table_lobe ? first(0, K_.q_lim, [&](std::int64_t q) { return detail::stage_lut(K_, R_, c.px.s2, q) <= 0; })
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
  void select(const Ctx& c, EdgePoint p, int j, std::vector<std::int64_t> qs);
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
  void roundings(const Ctx& c);
  // The power chain of the trace b with c replaced by v (k stages used).
  StageTrace chain(const StageTrace& b, std::int64_t v, int k) const;
  void q_round(const Ctx& c);
  // w_r = rnd(s2 theta2): theta2 solves s2 theta2 == half; the q that gives it.
  void w_round(const Ctx& c, const StageTrace& b);
  // C (2^-f) interpolation: f_c solves (c1 - c0) f_c == half; the q whose w gives it.
  void c_interp(const Ctx& c, const StageTrace& b);
  // Blinn's y = rnd(c, ys + e): c within the e of the lobe's centre.
  void blinn_y(const Ctx& c, const StageTrace& b, std::int64_t lobe_hi);

  // --- interval ends -------------------------------------------------------
  void r_table_ends();
  // Ends of the w intervals [wlo, whi] (C's or 2^-f's, or the steps of e).
  void w_interval(const Ctx& c, std::int64_t wlo, std::int64_t whi, EdgePoint p, std::int64_t index);
  void c_table_ends(const Ctx& c);

  // --- saturations and clamps, from both sides ------------------------------
  // The same for every context: stage 1's and stage 2's.
  void shared_clamps();
  void context_clamps(const Ctx& c);
  // A per-pixel material's n: its s2 and coef roundings and clamps (a vector
  // at the lobe's centre for that n).
  void pixel_edges(std::uint32_t mi);

  const UnitModel& m_;
  const DatapathShape& K_;
  const std::int64_t *R_, *C_;
  bool small_;  // few enough q codes to try every one
  std::vector<EdgeVector> out_;
  std::vector<Shared> shared_;
  std::unordered_map<std::int64_t, std::optional<InputCodes>> codes_;
};

}  // namespace lobefx::detail
