// The vocabulary of edge_vectors.hpp: the names of kinds and points, a
// rounding's dropped bits in a trace, and the stages of a q code.
#include <iterator>
#include <string>

#include "domain.hpp"
#include "edge_builder.hpp"

namespace lobefx {

using fx::i128;

const char* name(EdgeKind k) {
  switch (k) {
    case EdgeKind::corner: return "corner";
    case EdgeKind::rounding_half: return "rounding_half";
    case EdgeKind::rounding_below_half: return "rounding_below_half";
    case EdgeKind::rounding_nearest_above: return "rounding_nearest_above";
    case EdgeKind::rounding_nearest_below: return "rounding_nearest_below";
    case EdgeKind::interval_start: return "interval_start";
    case EdgeKind::interval_end: return "interval_end";
    case EdgeKind::clamp_inside: return "clamp_inside";
    case EdgeKind::clamp_outside: return "clamp_outside";
  }
  return "?";
}

const char* name(EdgePoint p) {
  static const char* const names[] = {"none",      "q_round",   "r_interp",   "theta2_round", "w_round",
                                      "c_interp",  "power_round", "y_round",  "out_round",    "s2_round",
                                      "coef_round", "r_table",  "c_table",    "exp_shift",    "q_sat",
                                      "t_le0",     "q_range",   "theta2_sat", "w_cut",        "c_low",
                                      "c_high",    "out_sat",   "s2_sat",     "coef_low",     "coef_high",
                                      "q_full_zero"};
  const auto i = static_cast<std::size_t>(p);
  return i < std::size(names) ? names[i] : "?";
}


Dropped dropped_bits(const UnitModel& m, const StageTrace& t, EdgePoint point, int j) {
  const DatapathShape& K = m.shape();
  const MaterialConsts& mc = m.materials().at(t.material);
  switch (point) {
    case EdgePoint::q_round: return detail::low(t.q_full, K.qs);
    case EdgePoint::r_interp: return detail::low(i128{t.r1 - t.r0} * t.f_r, K.rs);
    case EdgePoint::theta2_round: return K.table_lobe ? Dropped{} : detail::low(i128{t.q} * t.r, K.ts);
    case EdgePoint::w_round: return K.table_lobe ? Dropped{} : detail::low(i128{t.s2} * t.theta2, K.ws);
    case EdgePoint::c_interp: return K.table_lobe ? Dropped{} : detail::low(i128{t.c1 - t.c0} * t.f_c, K.cs);
    case EdgePoint::power_round:
      if (K.table_lobe || K.exp_stage || j < 2 || j > t.k || j > K.k_max) return {};
      return detail::low(i128{t.p[static_cast<std::size_t>(j - 2)]} * t.c, K.pf);
    case EdgePoint::y_round:
      if (K.table_lobe) return detail::low(t.r, K.ys);
      if (K.exp_stage) return detail::low(t.c, K.ys + static_cast<int>(t.e));
      return detail::low(t.p[static_cast<std::size_t>(K.k_max - 1)], K.ys);
    case EdgePoint::out_round: return K.normalise ? detail::low(i128{t.coef} * t.y, K.os) : Dropped{};
    case EdgePoint::s2_round: return mc.per_pixel ? detail::low(i128{t.n_code} * mc.s2_slope, K.ps) : Dropped{};
    case EdgePoint::coef_round:
      return mc.per_pixel && K.normalise ? detail::low(i128{t.n_code} * mc.coef_slope, K.ps) : Dropped{};
    default: return {};
  }
}

StageTrace stages_of_q(const UnitModel& m, const MaterialConsts& px, std::int64_t q) {
  using namespace detail;
  const DatapathShape& K = m.shape();
  if (q < 0 || q > K.q_lim)
    throw DomainError("q code", static_cast<double>(q), "0.." + std::to_string(K.q_lim) + " (the R table's range)");
  const std::int64_t* R = m.r_table().entries.data();
  const std::int64_t* C = m.c_table().entries.data();
  StageTrace t;
  t.k = px.k, t.k_max = m.config().k_max, t.q = q, t.s2 = px.s2, t.coef = px.coef;
  t.blinn = K.exp_stage, t.lut = K.table_lobe;
  t.i_r = q >> K.rs, t.f_r = q & K.r_mask;
  const std::int64_t base = K.table_lobe ? px.s2 : 0;
  t.r0 = R[base + t.i_r], t.r1 = R[base + t.i_r + 1];
  if (K.table_lobe) {
    t.r = stage_lut(K, R, px.s2, q);
    t.y = t.y_pre = stage_lut_y(K, t.r);
  } else {
    t.r = stage_r(K, R, q);
    t.theta2 = stage_theta2(K, q, t.r);
    t.w_r = stage_w(K, px.s2, t.theta2);
    t.cut = t.w_r >= K.w_cut;
    t.w = t.cut ? 0 : t.w_r;
    const std::int64_t f = K.exp_stage ? (t.w & K.f_mask) : t.w;
    t.e = K.exp_stage ? t.w >> K.wf : 0;
    t.i_c = f >> K.cs, t.f_c = f & K.c_mask;
    t.c0 = C[t.i_c], t.c1 = C[t.i_c + 1];
    if (K.exp_stage) {
      t.c_i = t.c = stage_exp_c(K, C, t.w);
      t.y_pre = stage_exp_y(K, t.c, t.w);
    } else {
      t.c_i = stage_c_interp(K, C, t.w);
      t.c = clamp_c(K, t.c_i);
      std::int64_t p = t.c;
      t.p[0] = p;
      for (int j = 2; j <= K.k_max; ++j) {
        if (j <= px.k) p = power_step(K, p, t.c);
        t.p[static_cast<std::size_t>(j - 1)] = p;
      }
      t.y_pre = stage_y(K, p);
    }
    t.y = t.cut ? 0 : t.y_pre;
  }
  t.out = K.normalise ? stage_out(K, px.coef, t.y) : 0;
  return t;
}

}  // namespace lobefx
