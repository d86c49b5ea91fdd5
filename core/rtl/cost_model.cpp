#include "cost_model.hpp"

#include <algorithm>
#include <cstdint>

#include "datapath_shape.hpp"
#include "tables.hpp"

namespace lobefx {

namespace {

// Columns of width-bit words (two's complement, low width bits) that differ
// between some two words; all of them when there is no word.
int varying_columns(const std::vector<std::uint64_t>& words, int width) {
  if (words.empty()) return 0;
  const std::uint64_t mask = width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width) - 1;
  std::uint64_t diff = 0;
  for (std::uint64_t w : words) diff |= (w ^ words[0]) & mask;
  int n = 0;
  for (; diff; diff &= diff - 1) ++n;
  return n;
}

// Columns from the lowest to the highest bit set in some word; 0 when none is.
int set_span(const std::vector<std::uint64_t>& words) {
  std::uint64_t any = 0;
  for (std::uint64_t w : words) any |= w;
  if (!any) return 0;
  int lo = 0, hi = 63;
  while (!((any >> lo) & 1)) ++lo;
  while (!((any >> hi) & 1)) --hi;
  return hi - lo + 1;
}

std::vector<std::uint64_t> words_of(const Table& t) {
  std::vector<std::uint64_t> w;
  for (std::int64_t e : t.entries) w.push_back(static_cast<std::uint64_t>(e));
  return w;
}

}  // namespace

UnitCost unit_cost(const UnitConfig& cfg, std::size_t materials) {
  UnitCost c;
  const DatapathShape S = shape(cfg);
  // The material fields as the RTL's table holds them ({k, s2, coef}, coef 0
  // without normalise); a column equal in every material is a constant.
  std::vector<std::uint64_t> ks, s2s, coefs;
  // Per pixel: s2 and coef leave stage 1 computed (every column can vary);
  // the table holds {pp, s2_slope, coef_slope, coef_offset} beside them.
  std::vector<std::uint64_t> pps, s2_slopes, coef_slopes, coef_offsets;
  bool any_pp = false;
  for (const MaterialSpec& m : cfg.materials) {
    const MaterialConsts q = quantize_material(cfg, m);
    ks.push_back(static_cast<std::uint64_t>(q.k));
    s2s.push_back(static_cast<std::uint64_t>(q.s2));
    coefs.push_back(static_cast<std::uint64_t>(q.coef));
    pps.push_back(q.per_pixel ? 1 : 0);
    s2_slopes.push_back(static_cast<std::uint64_t>(q.s2_slope));
    coef_slopes.push_back(static_cast<std::uint64_t>(q.coef_slope));
    coef_offsets.push_back(static_cast<std::uint64_t>(q.coef_offset));
    any_pp |= q.per_pixel;
  }
  const int b = cfg.input_bits;
  auto add = [&](std::string stage, int a, int bb) { c.multipliers.push_back({stage, a, bb, false, a, bb}); };
  for (const char* axis : {"x", "y", "z"}) {
    if (cfg.mode == AngleMode::chord)
      add(std::string("chord square ") + axis, b + 1, b + 1);
    else
      add(std::string("dot product ") + axis, b, b);
  }
  if (cfg.per_pixel_n) {  // stage 1, beside the chord: s2 and coef from the pixel's n
    const int nb = cfg.n_fmt().width;
    // The slopes' columns that are 0 in every material are constants (as for s2 below).
    add("per-pixel s2 = n * s2_slope", nb, cfg.s2_slope_fmt().width);
    if (any_pp) c.multipliers.back().synth_b_bits = set_span(s2_slopes);
    if (cfg.normalise) {
      add("per-pixel coef = n * coef_slope", nb, cfg.coef_slope_fmt().width);
      if (any_pp) c.multipliers.back().synth_b_bits = set_span(coef_slopes);
    }
  }
  // With the R table's range cut, q's top r_range_bits are 0 past stage 1.
  add("R interpolation", S.r_w + 1, S.rs);  // (r1 - r0) signed by f_r
  c.multipliers.back().signed_mul = true;
  ++c.multipliers.back().synth_b_bits;
  add("theta2 = q * R", S.q_bits, S.r_w);
  add("w = s2 * theta2", S.s2_w, S.t_w);
  if (!s2s.empty() && !any_pp) c.multipliers.back().synth_a_bits = set_span(s2s);
  add("C interpolation", S.ce_w + 1, S.cs);  // (c1 - c0) signed by f_c
  c.multipliers.back().signed_mul = true;
  ++c.multipliers.back().synth_b_bits;
  for (int j = 2; j <= cfg.k_max; ++j)
    add("power p" + std::to_string(j), S.c_w, S.c_w);
  if (cfg.normalise) {
    add("normalise coef * y", S.coef_w, S.y_w);
    if (!coefs.empty() && !any_pp) c.multipliers.back().synth_a_bits = set_span(coefs);
  }

  const Table r = make_r_table(cfg), ct = make_c_table(cfg);
  c.r_table_bits = static_cast<long long>(r.entries.size()) * r.fmt.width;
  c.c_table_bits = static_cast<long long>(ct.entries.size()) * ct.fmt.width;
  int word = cfg.k_bits() + cfg.s2_fmt().width + (cfg.normalise ? cfg.coef_fmt().width : 0);
  if (cfg.per_pixel_n)
    word += 1 + cfg.s2_slope_fmt().width +
            (cfg.normalise ? cfg.coef_slope_fmt().width + cfg.coef_offset_fmt().width : 0);
  c.material_bits = static_cast<long long>(materials) * word;
  c.r_table_stored_bits =
      static_cast<long long>(r.entries.size()) * varying_columns(words_of(r), r.fmt.width);
  c.c_table_stored_bits =
      static_cast<long long>(ct.entries.size()) * varying_columns(words_of(ct), ct.fmt.width);

  const int kb = cfg.k_bits(), s2w = S.s2_w, cw = S.coef_w;
  const int vk = varying_columns(ks, kb);
  int vs2 = varying_columns(s2s, s2w), vc = varying_columns(coefs, cw);
  long long pp_stored = 0;
  if (cfg.per_pixel_n)
    pp_stored = varying_columns(pps, 1) + varying_columns(s2_slopes, cfg.s2_slope_fmt().width) +
                varying_columns(coef_slopes, cfg.coef_slope_fmt().width) +
                varying_columns(coef_offsets, cfg.coef_offset_fmt().width);
  c.material_stored_bits = static_cast<long long>(cfg.materials.size()) * (vk + vs2 + vc + pp_stored);
  if (any_pp) vs2 = s2w, vc = cw;  // the registers after stage 1 hold computed values

  // Registers, stage by stage as hdl/lobefx_stage_*.sv declares them: each
  // stage holds a valid bit, its result, the zero flag and the material
  // fields still ahead of their use (s2 up to the scale stage, k through the
  // power chain, coef to the normalise stage).
  const int qw = S.q_w, tw = S.t_w, ww = S.w_w, cc = S.c_w;
  const int nst = S.power_stages;
  const int qs = S.qs;  // < 0: q = q_full << -qs, low bits 0
  long long declared = 0, constant = 0;
  declared += 1 + qw + 1 + kb + s2w + cw;                // q
  declared += 1 + tw + 1 + kb + s2w + cw;                // angle: theta2
  declared += 1 + ww + 1 + kb + cw;                      // scale: w
  declared += 1 + cc + 1 + kb + cw;                      // cos: c
  declared += static_cast<long long>(nst) * (1 + cc + cc + kb + 1 + cw);  // power: p, c
  if (cfg.normalise) declared += 1 + S.y_w + S.out_w;  // norm: y, out
  const long long unread = cc + kb;  // the last power stage's c and k
  constant += static_cast<long long>(kb - vk) * (4 + nst - 1);
  constant += static_cast<long long>(s2w - vs2) * 2;
  constant += static_cast<long long>(cw - vc) * (4 + nst);
  // The -qs low bits of q are all 0, or all 1 when q saturates: one bit.
  if (qs < -1) constant += -qs - 1;
  // With the R table's range cut, q's top r_range_bits are 0 (stage 1 clamps).
  constant += cfg.r_range_bits;
  c.register_bits_declared = declared;
  c.register_bits = declared - unread - constant;
  c.latency_cycles = S.latency;
  return c;
}

}  // namespace lobefx
