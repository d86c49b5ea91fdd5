#pragma once
// The datapath's shape: every shift, width, rounding constant, limit and the
// pipeline depth that follows from a UnitConfig's fields, derived in one
// place. The model's paths (unit_model.cpp, unit_batch.cpp, unit_avx2.cpp),
// the generated RTL package (rtl_emit.cpp), the tables and the cost model
// all read it, so that no two of them can disagree on a shift. The names
// are those of the datapath description in unit_model.hpp.
#include <cstdint>

#include "unit_config.hpp"

namespace lobefx {

struct DatapathShape {
  // Switches.
  bool chord = true;
  bool half_up = true;
  bool normalise = true;
  bool per_pixel_n = false;
  // The kind's datapath (unit_kind.hpp): stage 4 is the exp stage, no stage 5
  // (blinn); stage 2 reads y from the material's table, no stages 3-5 (lut).
  bool exp_stage = false;
  bool table_lobe = false;
  int k_max = 5;

  // Stage 1: N, H sB.F; q_full u(2B+3).2F; q = sat(rnd(q_full, qs)) uq_w.q_frac.
  int input_bits = 0, in_frac = 0;
  int qfull_frac = 0, qfull_w = 0;
  std::int64_t two = 0;  // 2.0 in q_full's format: 2^(2F+1)
  int qs = 0;            // qs < 0: an exact left shift
  std::int64_t q_half = 0, q_max = 0;
  int q_w = 0;
  // Per-pixel n: s2 = rnd(n * s2_slope, ps), coef = rnd(n * coef_slope, ps) + offset.
  int ps = 0;

  // Stage 2: the R table over q < 2^(1 - r_range_bits), interpolated.
  int q_bits = 0;          // q's bits that can be 1 past the range clamp
  std::int64_t q_lim = 0;  // the largest q the R table covers (q_max when not cut)
  int rs = 0;              // f_r bits: i_r = q >> rs
  std::int64_t r_mask = 0, r_half = 0;
  int r_w = 0;             // R entries and r
  int ts = 0;              // theta2 = sat(rnd(q * r, ts))
  std::uint64_t t_half = 0;
  std::int64_t t_max = 0;
  int t_w = 0;

  // Stage 3: w = s2 * theta2, cut at w_cut (Blinn: w = n L, cut at (y_frac + 2) 2^w_frac).
  int s2_w = 0;
  int ws = 0;
  std::uint64_t w_half = 0;
  std::int64_t w_cut = 0;  // rnd((pi/2)^2 2^w_frac)
  int wr_w = 0, w_w = 0;

  // Stage 4: the C table, interpolated, clamped to [0, 1]. Blinn: the 2^-f
  // table over w's fraction (cs = w_frac - c_addr_bits), e = w >> w_frac,
  // y_pre = rnd(c, ys + e) (ys below).
  int cs = 0;  // f_c bits: i_c = w >> cs
  std::int64_t c_mask = 0, c_half = 0;
  std::int64_t one = 0;  // 1.0 in c's format
  int ce_w = 0, c_w = 0;
  int wf = 0;                // Blinn: w_frac (e = w >> wf)
  std::int64_t f_mask = 0;   // Blinn: 2^wf - 1

  // Stage 5: the power chain, y = rnd(p_k_max, ys). lut: y = rnd(y_full, ys),
  // ys = r_frac - y_frac.
  int pf = 0;
  std::int64_t p_half = 0;
  int ys = 0;
  std::int64_t y_half = 0;
  int power_stages = 0;  // register stages of the chain: max(1, k_max - 1); Blinn 0
  int y_w = 0;

  // Stage 6: out = sat(rnd(coef * y, os)).
  int coef_w = 0;
  int os = 0;
  std::uint64_t o_half = 0;
  std::int64_t o_max = 0;
  int out_w = 0;

  // Cycles from an input handshake to its output, no stall: one register
  // stage each for q, theta2, w and c, the power chain, and the normalise
  // stage when there is one (hdl/lobefx_top.sv), and one for every register
  // cut of the pipeline (pipeline_config.hpp; the power stages' cut once in
  // each power stage).
  int latency = 0;
  int pipeline_cycles = 0;  // of those, the pipeline's cuts

  friend constexpr bool operator==(const DatapathShape&, const DatapathShape&) = default;
};

// The shape of c with the cutoff code w_cut given (w_cut_code(c) computes it,
// with MPFR); constexpr so that a known configuration's shape is a constant.
constexpr DatapathShape shape_of(const UnitConfig& c, std::int64_t w_cut) {
  // A shift of 64 or more has no half in 64 bits: 0 here, and shape() refuses
  // such a configuration (shifting by it would be undefined).
  auto half = [&](int s) -> std::int64_t {
    return (c.rounding == fx::Rounding::half_up && s > 0 && s < 64) ? std::int64_t{1} << (s - 1) : 0;
  };
  DatapathShape S;
  S.chord = c.mode == AngleMode::chord;
  S.half_up = c.rounding == fx::Rounding::half_up;
  S.normalise = c.normalise;
  S.per_pixel_n = c.per_pixel_n;
  S.exp_stage = c.exp_stage();
  S.table_lobe = c.table_lobe();
  S.k_max = c.k_max;

  S.input_bits = c.input_bits;
  S.in_frac = c.input_bits - 1;
  S.qfull_frac = c.qfull_frac();
  S.qfull_w = 2 * c.input_bits + 3;
  S.two = std::int64_t{1} << (S.qfull_frac + 1);
  S.qs = S.qfull_frac - c.q_frac;
  S.q_half = half(S.qs);
  S.q_max = c.q_fmt().max_raw();
  S.q_w = c.q_fmt().width;
  S.ps = c.n_frac_bits + c.n_int_bits;

  S.q_bits = c.q_frac + 1 - c.r_range_bits;
  S.q_lim = (std::int64_t{1} << S.q_bits) - 1;
  S.rs = S.q_bits - c.r_addr_bits;
  S.r_mask = (std::int64_t{1} << S.rs) - 1;
  S.r_half = half(S.rs);
  S.r_w = c.r_fmt().width;
  S.ts = c.q_frac + c.r_frac - c.theta2_frac;
  S.t_half = static_cast<std::uint64_t>(half(S.ts));
  S.t_max = c.theta2_fmt().max_raw();
  S.t_w = c.theta2_fmt().width;

  S.s2_w = c.s2_fmt().width;
  S.ws = c.s2_frac + c.theta2_frac - c.w_frac;
  S.w_half = static_cast<std::uint64_t>(half(S.ws));
  S.w_cut = w_cut;
  S.wr_w = c.s2_int + (c.exp_stage() ? c.l_int_bits() : 2) + c.w_frac;
  S.w_w = c.w_fmt().width;

  S.cs = c.w_frac + (c.exp_stage() ? 0 : 2) - c.c_addr_bits;
  S.wf = c.w_frac;
  S.f_mask = (std::int64_t{1} << c.w_frac) - 1;
  S.c_mask = (std::int64_t{1} << S.cs) - 1;
  S.c_half = half(S.cs);
  S.one = std::int64_t{1} << c.c_frac;
  S.ce_w = c.c_entry_fmt().width;
  S.c_w = c.c_fmt().width;

  S.pf = c.c_frac;
  S.p_half = half(S.pf);
  S.ys = c.table_lobe() ? c.r_frac - c.y_frac : c.c_frac - c.y_frac;
  S.y_half = half(S.ys);
  S.power_stages = c.exp_stage() || c.table_lobe() ? 0 : (c.k_max > 1 ? c.k_max - 1 : 1);
  S.y_w = c.y_fmt().width;

  S.coef_w = c.coef_fmt().width;
  S.os = c.coef_frac + c.y_frac - c.out_frac;
  S.o_half = static_cast<std::uint64_t>(half(S.os));
  S.o_max = c.out_fmt().max_raw();
  S.out_w = c.out_fmt().width;

  S.pipeline_cycles = c.pipeline.extra_cycles(S.power_stages);
  // lut: the q and lut stages' registers (no scale, cos or power stage).
  S.latency = (c.table_lobe() ? 2 : 4) + S.power_stages + (c.normalise ? 1 : 0) + S.pipeline_cycles;
  return S;
}

// The default configuration's shape (UnitConfig{} holds default_config()'s
// widths) as a compile-time constant, so that the batch paths can run an
// instance with every shift and constant folded; w_cut = rnd((pi/2)^2 2^32),
// checked against w_cut_code() in test_datapath_shape. A unit whose shape
// differs runs the generic instances.
inline constexpr DatapathShape kDefaultShape = shape_of(UnitConfig{}, 0x277a79938);

// The same datapath (every width, shift and constant), whatever the
// pipeline's depth: the model's paths pick their instances by it.
constexpr bool same_datapath(DatapathShape a, const DatapathShape& b) {
  a.latency = b.latency;
  a.pipeline_cycles = b.pipeline_cycles;
  return a == b;
}

// The shape of a valid configuration (validate() first): shape_of with the
// cutoff computed; DomainError when a rounding shift is 64 or more.
DatapathShape shape(const UnitConfig& c);

}  // namespace lobefx
