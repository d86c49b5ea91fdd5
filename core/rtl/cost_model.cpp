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
  // lut: s2 carries the material's table base m (2^r_addr_bits + 1).
  if (cfg.table_lobe())
    for (std::size_t i = 0; i < s2s.size(); ++i) s2s[i] = i * ((std::uint64_t{1} << cfg.r_addr_bits) + 1);
  const PipelineConfig& pl = cfg.pipeline;
  // A multiplier a * b, b cut into the pipeline's slices for m; sa/sb: signed
  // operands; sync_a: the width synthesis is left with for a (a material
  // constant spans its set columns only); b_eff: b's bits that can be 1 (the
  // rest of the top is 0). A slice of b that holds only 0 bits is no
  // multiplier at all (synthesis drops it).
  auto add_mul = [&](const std::string& stage, Mul m, int a, int bb, bool sa, bool sb, int synth_a, int b_eff) {
    const int nb = pl.at(m);
    for (int j = 0; j < nb; ++j) {
      const int lo = j * slice_width(bb, nb), wj = slice_width(bb, nb, j);
      const int eff = std::clamp(b_eff - lo, 0, wj);
      if (eff == 0 || synth_a == 0) continue;
      Multiplier x{nb > 1 ? stage + " [slice " + std::to_string(j + 1) + "/" + std::to_string(nb) + "]" : stage,
                   a, wj, sa || (sb && j == nb - 1), synth_a, eff, j, nb};
      // A signed product takes an unsigned slice with a 0 sign bit.
      if ((sa || sb) && !(sb && j == nb - 1)) ++x.synth_b_bits;
      x.mul = m;
      c.multipliers.push_back(x);
    }
  };
  const int b = cfg.input_bits;
  const char* axes[] = {"x", "y", "z"};
  for (const char* axis : axes) {
    if (cfg.mode == AngleMode::chord)
      add_mul(std::string("chord square ") + axis, Mul::q_square, b + 1, b + 1, true, true, b + 1, b + 1);
    else
      add_mul(std::string("dot product ") + axis, Mul::q_square, b, b, true, true, b, b);
  }
  const int s2s_span = any_pp ? set_span(s2_slopes) : 0, cs_span = any_pp ? set_span(coef_slopes) : 0;
  if (cfg.per_pixel_n) {  // stage 1, beside the chord: s2 and coef from the pixel's n
    const int nb = cfg.n_fmt().width;
    // The slopes' columns that are 0 in every material are constants (as for s2 below).
    // Blinn: s2 = n, its slope the constant 1.0 in every material (or 0):
    // one column, wires after synthesis, not a multiplier.
    if (!cfg.exp_stage())
      add_mul("per-pixel s2 = n * s2_slope", Mul::q_per_pixel, cfg.s2_slope_fmt().width, nb, false, false,
              any_pp ? s2s_span : cfg.s2_slope_fmt().width, nb);
    if (cfg.normalise)
      add_mul("per-pixel coef = n * coef_slope", Mul::q_per_pixel, cfg.coef_slope_fmt().width, nb, false, false,
              any_pp ? cs_span : cfg.coef_slope_fmt().width, nb);
  }
  // With the R table's range cut, q's top r_range_bits are 0 past stage 1;
  // theta2 = q * r < 2^(1 - r_range_bits) * 2 then leaves theta2's top
  // r_range_bits - 1 bits 0.
  const bool bl = cfg.exp_stage();
  add_mul(bl ? "L/q interpolation" : "R interpolation", Mul::angle_interp, S.r_w + 1, S.rs, true, false, S.r_w + 1, S.rs);
  add_mul(bl ? "L = q * (L/q)" : "theta2 = q * R", Mul::angle_product, S.q_bits, S.r_w, false, false, S.q_bits, S.r_w);
  const int t_eff = S.t_w - std::max(0, cfg.r_range_bits - 1);
  const int s2_span = !s2s.empty() && !any_pp ? set_span(s2s) : S.s2_w;
  add_mul(bl ? "w = n * L" : "w = s2 * theta2", Mul::scale, S.s2_w, S.t_w, false, false, s2_span, t_eff);
  // Blinn: the exp stage's 2^-f interpolation; then a shifter, no power chain (k_max = 1).
  add_mul(bl ? "2^-f interpolation" : "C interpolation", Mul::cos_interp, S.ce_w + 1, S.cs, true, false, S.ce_w + 1, S.cs);
  for (int j = 2; j <= cfg.k_max; ++j)
    add_mul("power p" + std::to_string(j), Mul::power, S.c_w, S.c_w, false, false, S.c_w, S.c_w);
  const int coef_span = !coefs.empty() && !any_pp ? set_span(coefs) : S.coef_w;
  if (cfg.normalise) add_mul("normalise coef * y", Mul::norm, S.coef_w, S.y_w, false, false, coef_span, S.y_w);

  if (cfg.table_lobe()) {
    // The lut unit: stage 1's products, the table's interpolation and the
    // normalise product only.
    std::erase_if(c.multipliers, [](const Multiplier& x) {
      return x.mul != Mul::q_square && x.mul != Mul::q_per_pixel && x.mul != Mul::angle_interp && x.mul != Mul::norm;
    });
    for (Multiplier& x : c.multipliers)
      if (x.mul == Mul::angle_interp) x.stage.replace(0, std::string("R interpolation").size(), "cos^n interpolation");
  }
  const Table r = make_r_table(cfg), ct = make_c_table(cfg);
  c.r_table_bits = static_cast<long long>(r.entries.size()) * r.fmt.width;
  c.c_table_bits = cfg.table_lobe() ? 0 : static_cast<long long>(ct.entries.size()) * ct.fmt.width;  // lut: no C ROM
  int word = cfg.k_bits() + cfg.s2_fmt().width + (cfg.normalise ? cfg.coef_fmt().width : 0);
  if (cfg.per_pixel_n)
    word += 1 + cfg.s2_slope_fmt().width +
            (cfg.normalise ? cfg.coef_slope_fmt().width + cfg.coef_offset_fmt().width : 0);
  c.material_bits = static_cast<long long>(materials) * word;
  const int vr = varying_columns(words_of(r), r.fmt.width), vce = varying_columns(words_of(ct), ct.fmt.width);
  c.r_table_stored_bits = static_cast<long long>(r.entries.size()) * vr;
  c.c_table_stored_bits = cfg.table_lobe() ? 0 : static_cast<long long>(ct.entries.size()) * vce;

  const int kb = cfg.k_bits(), s2w = S.s2_w, cw = S.coef_w;
  const int vk = varying_columns(ks, kb);
  const int vs2t = varying_columns(s2s, s2w), vct = varying_columns(coefs, cw);
  int vpp = 0, vs2s = 0, vcs = 0, vco = 0;
  if (cfg.per_pixel_n) {
    vpp = varying_columns(pps, 1);
    vs2s = varying_columns(s2_slopes, cfg.s2_slope_fmt().width);
    vcs = varying_columns(coef_slopes, cfg.coef_slope_fmt().width);
    vco = varying_columns(coef_offsets, cfg.coef_offset_fmt().width);
  }
  c.material_stored_bits = static_cast<long long>(cfg.materials.size()) * (vk + vs2t + vct + vpp + vs2s + vcs + vco);
  // Past stage 1 s2 and coef are computed (per pixel: every column can vary).
  const int vs2 = any_pp ? s2w : vs2t, vc = any_pp ? cw : vct;

  // Registers, as hdl/lobefx_stage_*.sv declares them (each a lobefx_pipe:
  // a valid bit and its data): the value, the operands still to come and the
  // fields that travel with it (t_le0, k through the power chain, s2 up to
  // the scale stage, coef to the normalise stage). Kept: the bits that vary
  // and are read. Material fields keep their varying columns; a table read
  // its varying columns; a partial product a * b_j the span of a material
  // constant a plus b_j's bits that can be 1.
  const int qw = S.q_w, tw = S.t_w, ww = S.w_w, cc = S.c_w;
  const int nst = S.power_stages;
  const int qs = S.qs, qb = S.q_bits;
  const bool chord = cfg.mode == AngleMode::chord;
  const int ow = chord ? b + 1 : b;
  const int pw = S.qfull_w;
  const bool pp_unit = cfg.per_pixel_n;
  const int nw = pp_unit ? cfg.n_fmt().width : 0;
  // Per-pixel fields (0 bits without PP: the RTL's one constant placeholder bit).
  const int ppf_d = pp_unit ? 1 + cfg.s2_slope_fmt().width + cfg.coef_slope_fmt().width + cfg.coef_offset_fmt().width : 1;
  const int ppf_k = pp_unit ? vpp + vs2s + vcs + vco : 0;
  const int ppt_d = pp_unit ? 1 + cfg.coef_offset_fmt().width : 1, ppt_k = pp_unit ? vpp + vco : 0;
  // The partial products of a * b in the pipeline's slices: declared, kept.
  auto pp_bits = [&](Mul m, int wa, int wb, int a_kept, int b_eff) {
    const int nb = pl.at(m);
    long long d = 0, k = 0;
    for (int j = 0; j < nb; ++j) {
      const int lo = j * slice_width(wb, nb), wj = slice_width(wb, nb, j);
      d += wa + slice_width(wb, nb);  // its slot (a narrower product padded with 0)
      const int eff = std::clamp(b_eff - lo, 0, wj);
      if (eff > 0 && a_kept > 0) k += a_kept + eff;
    }
    return std::pair<long long, long long>{d, k};
  };
  // The partial products' sums in the pipeline's groups for m (at its sum
  // cut): group g is a * b_g, b_g the bits of its slices; declared in
  // lobefx_mul_group's slots, kept as a partial product of that width.
  auto group_bits = [&](Mul m, int wa, int wb, int a_kept, int b_eff) {
    const int nb = pl.at(m), ng = pl.groups_of(m);
    const int gw = group_size(nb, ng) * slice_width(wb, nb);
    long long d = 0, k = 0;
    for (int g = 0; g < ng; ++g) {
      const int lo = g * gw, wg = g == ng - 1 ? wb - lo : gw;
      d += wa + gw;
      const int eff = std::clamp(b_eff - lo, 0, wg);
      if (eff > 0 && a_kept > 0) k += a_kept + eff;
    }
    return std::pair<long long, long long>{d, k};
  };
  const auto ppx_s2 = pp_bits(Mul::q_per_pixel, cfg.s2_slope_fmt().width, nw, s2s_span, nw);
  const auto ppx_co = pp_bits(Mul::q_per_pixel, cfg.coef_slope_fmt().width, nw, cs_span, nw);
  const long long ppx_d = pp_unit ? ppx_s2.first + ppx_co.first : 1, ppx_k = pp_unit ? ppx_s2.second + ppx_co.second : 0;
  const long long pxp_d = pp_unit ? (nw + cfg.s2_slope_fmt().width) + (nw + cfg.coef_slope_fmt().width) : 1;
  const long long pxp_k = pp_unit ? (s2s_span > 0 ? nw + s2s_span : 0) + (cs_span > 0 ? nw + cs_span : 0) : 0;
  const int sbt_d = kb + s2w + cw, sbt_k = vk + vs2t + vct;
  const auto ppq = pp_bits(Mul::q_square, ow, ow, ow, ow);
  const auto gq = group_bits(Mul::q_square, ow, ow, ow, ow);
  const auto gpx_s2 = group_bits(Mul::q_per_pixel, cfg.s2_slope_fmt().width, nw, s2s_span, nw);
  const auto gpx_co = group_bits(Mul::q_per_pixel, cfg.coef_slope_fmt().width, nw, cs_span, nw);
  const long long gpx_d = pp_unit ? gpx_s2.first + gpx_co.first : 1, gpx_k = pp_unit ? gpx_s2.second + gpx_co.second : 0;

  auto reg = [&](const std::string& where, PipeStage st, Reg kind, long long d, long long k, int copies = 1) {
    if (kind == Reg::none) return;
    c.registers.push_back({where, st, kind, copies, d, k});
  };
  auto cut = [&](Cut x, long long d, long long k, int copies = 1) {
    reg(cut_info(x).name, cut_info(x).stage, pl.at(x), d, k, copies);
  };
  // Stage 1.
  cut(Cut::q_operands, ppf_d + (pp_unit ? nw : 1) + sbt_d + (chord ? 3 : 6) * ow,
      ppf_k + nw + sbt_k + (chord ? 3 : 6) * ow);
  cut(Cut::q_partial, ppt_d + sbt_d + ppx_d + 3 * ppq.first, ppt_k + sbt_k + ppx_k + 3 * ppq.second);
  cut(Cut::q_sum, ppt_d + sbt_d + gpx_d + 3 * gq.first, ppt_k + sbt_k + gpx_k + 3 * gq.second);
  cut(Cut::q_products, ppt_d + sbt_d + pxp_d + 3 * 2 * ow, ppt_k + sbt_k + pxp_k + 3 * 2 * ow);
  cut(Cut::q_full, ppt_d + sbt_d + pxp_d + pw - 1, ppt_k + sbt_k + pxp_k + pw - 1);
  // q: the -qs low bits of an exact left shift are all 0, or all 1 when q
  // saturates, which is when t_le0 is set (synthesis keeps that one bit);
  // with the R table's range cut, q's top r_range_bits are 0.
  const int q_kept = qw - (qs < 0 ? -qs : 0) - cfg.r_range_bits;
  reg("q.out", PipeStage::q, pl.at(PipeStage::q), qw + 1 + kb + s2w + cw, q_kept + 1 + vk + vs2 + vc);
  if (S.table_lobe) {
    // Stage 2 of a lut unit (lobefx_stage_lut): {t_le0, coef} travel with
    // f_r and the table reads, then y_full; its output register {coef, y}.
    const int sbl_d = 1 + cw, sbl_k = 1 + vc, rw = S.r_w, rs = S.rs;
    cut(Cut::angle_tables, sbl_d + rs + 2 * rw, sbl_k + rs + 2 * vr);
    cut(Cut::angle_diff, sbl_d + rs + rw + rw + 1, sbl_k + rs + vr + rw + 1);
    const auto ipp = pp_bits(Mul::angle_interp, rw + 1, rs, rw + 1, rs);
    cut(Cut::angle_ipartial, sbl_d + rw + ipp.first, sbl_k + vr + ipp.second);
    const auto gi = group_bits(Mul::angle_interp, rw + 1, rs, rw + 1, rs);
    cut(Cut::angle_isum, sbl_d + rw + gi.first, sbl_k + vr + gi.second);
    cut(Cut::angle_r, sbl_d + rw, sbl_k + rw);
    reg("lut.out", PipeStage::angle, pl.at(PipeStage::angle), cw + S.y_w, vc + S.y_w);
    if (cfg.normalise) {  // stage 6 as the other units'
      cut(Cut::norm_y, S.y_w + cw, S.y_w + vc);
      const auto npp = pp_bits(Mul::norm, cw, S.y_w, S.coef_w, S.y_w);
      cut(Cut::norm_partial, S.y_w + npp.first, S.y_w + npp.second);
      const auto gn = group_bits(Mul::norm, cw, S.y_w, S.coef_w, S.y_w);
      cut(Cut::norm_sum, S.y_w + gn.first, S.y_w + gn.second);
      reg("norm.out", PipeStage::norm, pl.at(PipeStage::norm), S.y_w + S.out_w, S.y_w + S.out_w);
    }
    for (const RegisterGroup& g : c.registers) {
      c.register_bits += g.flops();
      c.register_bits_declared += g.flops_declared();
    }
    c.latency_cycles = S.latency;
    return c;
  }
  // Stage 2.
  const int sba_d = 1 + kb + s2w + cw, sba_k = 1 + vk + vs2 + vc;
  const int rw = S.r_w;
  cut(Cut::angle_tables, sba_d + qb + 2 * rw, sba_k + qb + 2 * vr);
  cut(Cut::angle_diff, sba_d + qb + rw + rw + 1, sba_k + qb + vr + rw + 1);
  const auto ipp = pp_bits(Mul::angle_interp, rw + 1, S.rs, rw + 1, S.rs);
  cut(Cut::angle_ipartial, sba_d + qb + rw + ipp.first, sba_k + qb + vr + ipp.second);
  const auto gi = group_bits(Mul::angle_interp, rw + 1, S.rs, rw + 1, S.rs);
  cut(Cut::angle_isum, sba_d + qb + rw + gi.first, sba_k + qb + vr + gi.second);
  cut(Cut::angle_r, sba_d + qb + rw, sba_k + qb + rw);
  const auto tpp = pp_bits(Mul::angle_product, qb, rw, qb, rw);
  cut(Cut::angle_partial, sba_d + tpp.first, sba_k + tpp.second);
  const auto gt = group_bits(Mul::angle_product, qb, rw, qb, rw);
  cut(Cut::angle_sum, sba_d + gt.first, sba_k + gt.second);
  cut(Cut::angle_product, sba_d + qb + rw, sba_k + qb + rw);
  reg("angle.out", PipeStage::angle, pl.at(PipeStage::angle), sba_d + tw, sba_k + t_eff);
  // Stage 3.
  const int sbs_d = 1 + kb + cw, sbs_k = 1 + vk + vc;
  // A partial product's register keeps every column of a material constant:
  // its constant columns are known only once the material table is
  // optimised, after the last pass that removes flip-flops (Yosys keeps
  // the product's full width there; the multiplier itself narrows).
  // Blinn: s2 = n, an integer or a few fraction bits: its low columns are 0
  // in every material, and Yosys drops those (the product's low bits are 0).
  int s2_low0 = 0;
  if (S.exp_stage && !any_pp && !s2s.empty()) {
    std::uint64_t any = 0;
    for (std::uint64_t w : s2s) any |= w;
    while (s2_low0 < S.s2_w && !((any >> s2_low0) & 1)) ++s2_low0;
  }
  const int s2_top = S.s2_w - s2_low0, coef_top = S.coef_w;
  const auto spp = pp_bits(Mul::scale, s2w, tw, s2_top, t_eff);
  cut(Cut::scale_partial, sbs_d + spp.first, sbs_k + spp.second);
  const auto gsc = group_bits(Mul::scale, s2w, tw, s2_top, t_eff);
  cut(Cut::scale_sum, sbs_d + gsc.first, sbs_k + gsc.second);
  const int wr_d = s2w + tw + 1 - S.ws;
  cut(Cut::scale_product, sbs_d + wr_d, sbs_k + wr_d);
  reg("scale.out", PipeStage::scale, pl.at(PipeStage::scale), sbs_d + ww, sbs_k + ww);
  if (S.exp_stage) {
    // Stage 4 of a Blinn unit, lobefx_stage_exp: the cos stage's cuts with
    // the side band {zero, e, coef} (e, w's integer part, for the shift at
    // the end; every column can vary), the interpolated c in C_W bits; the
    // output register {c, y, coef} (c is the stage probe's, never read); no
    // stage 5.
    const int cew = S.ce_w, cs = S.cs, ew = ww - S.wf;
    const int sbe_d = 1 + ew + cw, sbe_k = 1 + ew + vc;
    cut(Cut::cos_tables, sbe_d + cs + 2 * cew, sbe_k + cs + 2 * vce);
    cut(Cut::cos_diff, sbe_d + cs + cew + cew + 1, sbe_k + cs + vce + cew + 1);
    const auto epp = pp_bits(Mul::cos_interp, cew + 1, cs, cew + 1, cs);
    cut(Cut::cos_ipartial, sbe_d + cew + epp.first, sbe_k + vce + epp.second);
    const auto ge = group_bits(Mul::cos_interp, cew + 1, cs, cew + 1, cs);
    cut(Cut::cos_isum, sbe_d + cew + ge.first, sbe_k + vce + ge.second);
    cut(Cut::cos_interp, sbe_d + cc, sbe_k + cc);
    reg("exp.out", PipeStage::cos, pl.at(PipeStage::cos), cc + S.y_w + cw, S.y_w + vc);
  } else {
  // Stage 4.
  const int cew = S.ce_w, cs = S.cs;
  cut(Cut::cos_tables, sbs_d + cs + 2 * cew, sbs_k + cs + 2 * vce);
  cut(Cut::cos_diff, sbs_d + cs + cew + cew + 1, sbs_k + cs + vce + cew + 1);
  const auto cpp = pp_bits(Mul::cos_interp, cew + 1, cs, cew + 1, cs);
  cut(Cut::cos_ipartial, sbs_d + cew + cpp.first, sbs_k + vce + cpp.second);
  const auto gc = group_bits(Mul::cos_interp, cew + 1, cs, cew + 1, cs);
  cut(Cut::cos_isum, sbs_d + cew + gc.first, sbs_k + vce + gc.second);
  cut(Cut::cos_interp, sbs_d + cew + 2, sbs_k + cew + 2);
  reg("cos.out", PipeStage::cos, pl.at(PipeStage::cos), sbs_d + cc, sbs_k + cc);
  // Stage 5: each register holds {c, k, zero, coef, p}; the last one's c and
  // k are never read. The partial products' cut holds them and p * c's.
  const int slot_d = cc + kb + 1 + cw + cc, slot_k = cc + vk + 1 + vc + cc;
  // In the last power stage the cuts' c is never read (the last register's
  // c goes unread): Yosys drops it there.
  if (cfg.k_max >= 2) {
    const auto ppp = pp_bits(Mul::power, cc, cc, cc, cc);
    const auto gp = group_bits(Mul::power, cc, cc, cc, cc);
    if (nst > 1) {
      cut(Cut::power_partial, slot_d + ppp.first, slot_k + ppp.second, nst - 1);
      cut(Cut::power_sum, slot_d + gp.first, slot_k + gp.second, nst - 1);
    }
    cut(Cut::power_partial, slot_d + ppp.first, slot_k - cc + ppp.second);
    cut(Cut::power_sum, slot_d + gp.first, slot_k - cc + gp.second);
  }
  if (nst > 1) reg("power.regs", PipeStage::power, Reg::reg, slot_d, slot_k, nst - 1);
  reg("power.out", PipeStage::power, pl.at(PipeStage::power), slot_d, slot_k - cc - vk);
  }
  // Stage 6.
  if (cfg.normalise) {
    cut(Cut::norm_y, S.y_w + cw, S.y_w + vc);
    const auto npp = pp_bits(Mul::norm, cw, S.y_w, coef_top, S.y_w);
    cut(Cut::norm_partial, S.y_w + npp.first, S.y_w + npp.second);
    const auto gn = group_bits(Mul::norm, cw, S.y_w, coef_top, S.y_w);
    cut(Cut::norm_sum, S.y_w + gn.first, S.y_w + gn.second);
    reg("norm.out", PipeStage::norm, pl.at(PipeStage::norm), S.y_w + S.out_w, S.y_w + S.out_w);
  }
  for (const RegisterGroup& g : c.registers) {
    c.register_bits += g.flops();
    c.register_bits_declared += g.flops_declared();
  }
  c.latency_cycles = S.latency;
  return c;
}

}  // namespace lobefx
