// The edges of the tables' intervals and of the saturations and clamps
// (edge_builder.hpp).
#include "edge_builder.hpp"

namespace lobefx::detail {

void EdgeBuilder::r_table_ends() {
  for (std::int64_t i = 0; (i << K_.rs) <= K_.q_lim; ++i) {
    const std::int64_t lo = i << K_.rs, hi = std::min(K_.q_lim, ((i + 1) << K_.rs) - 1);
    if (const auto q = reach(lo, hi)) share(codes(*q), EdgeKind::interval_start, EdgePoint::r_table, i);
    if (const auto q = reach(hi, lo)) share(codes(*q), EdgeKind::interval_end, EdgePoint::r_table, i);
  }
}

// Ends of the w intervals [wlo, whi] (C's or 2^-f's, or the steps of e).
void EdgeBuilder::w_interval(const Ctx& c, std::int64_t wlo, std::int64_t whi, EdgePoint p, std::int64_t index) {
  auto at = [&](std::int64_t w) { return first(0, K_.q_lim, [&](std::int64_t q) { return w_r(c, q) >= w; }); };
  const std::int64_t qs = at(wlo), qe = at(whi + 1) - 1;
  if (qs > K_.q_lim || qs > qe) return;  // no q lands in it
  emit(c, reach(qs, qe), EdgeKind::interval_start, p, 0, index);
  emit(c, reach(qe, qs), EdgeKind::interval_end, p, 0, index);
}

void EdgeBuilder::c_table_ends(const Ctx& c) {
  const std::int64_t span = std::int64_t{1} << K_.cs;
  const std::int64_t f_end = K_.exp_stage ? std::min(K_.w_cut, std::int64_t{1} << K_.wf) : K_.w_cut;  // e = 0
  for (std::int64_t i = 0; i * span < f_end; ++i)
    w_interval(c, i * span, std::min((i + 1) * span, f_end) - 1, EdgePoint::c_table, i);
  if (K_.exp_stage)
    for (std::int64_t e = 0; (e << K_.wf) < K_.w_cut; ++e)
      w_interval(c, e << K_.wf, std::min((e + 1) << K_.wf, K_.w_cut) - 1, EdgePoint::exp_shift, e);
}

// The same for every context: stage 1's and stage 2's.
void EdgeBuilder::shared_clamps() {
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
  if (!K_.table_lobe) {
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

void EdgeBuilder::context_clamps(const Ctx& c) {
  if (!K_.table_lobe && c.qc <= K_.q_lim) {
    emit(c, reach(c.qc, K_.q_lim), EdgeKind::clamp_outside, EdgePoint::w_cut);
    emit(c, reach(c.qc - 1, 0), EdgeKind::clamp_inside, EdgePoint::w_cut);
  }
  if (!K_.table_lobe && !K_.exp_stage && c.qc >= 1) {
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
void EdgeBuilder::pixel_edges(std::uint32_t mi) {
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

}  // namespace lobefx::detail
