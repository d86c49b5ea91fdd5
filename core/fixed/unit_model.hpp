#pragma once
// Bit-accurate model of the specular unit: the golden model of the RTL.
//
// ============================== THE DATAPATH ==============================
// Everything below is integer arithmetic on raw two's-complement values; the
// names of widths are fields of UnitConfig (unit_config.hpp). uW.F / sW.F is
// an unsigned / signed W-bit value with F fraction bits (value = raw * 2^-F).
// rnd(v, s) drops s low bits of v with the configured rounding:
//   half_up (default): (v + 2^(s-1)) >>> s    (>>> is an arithmetic shift: floor)
//   truncate:          v >>> s
// for s <= 0 it is the exact left shift v << -s. Every product below is exact
// (full width) before its one rounding. Symbols: B = input_bits, F = B - 1,
// QF = q_frac, RA = r_addr_bits, RF = r_frac, TF = theta2_frac,
// SI/SF = s2_int/s2_frac, WF = w_frac, CA = c_addr_bits, CF = c_frac,
// YF = y_frac, KI/KF = coef_int/coef_frac, OF = out_frac.
//
// Inputs (per sample): N = (nx, ny, nz), H = (hx, hy, hz), each sB.F in
//   [-1, 1 - 2^-F]; material index m selecting {k, s2, coef} from the
//   material table (k: 1..k_max, s2: u(SI+SF).SF, coef: u(KI+KF).KF).
//   Per-pixel n (per_pixel_n units, NI/NF = n_int_bits/n_frac_bits): an input
//   n u(NI+NF).NF per sample; a per-pixel material's entry holds instead
//   s2_slope u(SF+NI).(SF+NI) = rnd(0.95/k), coef_slope u(KF+NI).(KF+NI) and
//   coef_offset s(KI+KF+1).KF (the minimax line of coef over its n range):
//     s2   = min(rnd(n * s2_slope, NF + NI), 2^(SI+SF) - 1)
//     coef = clamp(rnd(n * coef_slope, NF + NI) + coef_offset, 0, 2^(KI+KF) - 1)
//
// Stage 1, chord mode:
//   d_i    = N_i - H_i                        s(B+1).F     exact
//   sq_i   = d_i * d_i                        u(2B).2F     exact (< 4)
//   q_full = sq_x + sq_y + sq_z               u(2B+2).2F   exact (< 12)
// Stage 1, dot mode:
//   p_i    = N_i * H_i                        s(2B).2F     exact
//   p      = p_x + p_y + p_z                  s(2B+2).2F   exact
//   q_full = max(0, 2^(2F+1) - 2 p)           u(2B+3).2F   (2 - 2 N.H; negative -> 0)
// Both modes:
//   t_le0  = q_full >= 2^(2F+1)               flag: q >= 2 (N.H <= 0): output 0
//   q      = sat(rnd(q_full, 2F - QF))        u(QF+1).QF   saturated to 2^(QF+1) - 1
// Stage 2, angle, theta2 = q * R(q), the R table over q < 2^(1-RE), RE = r_range_bits:
//   q_hi   = q > 2^(QF+1-RE) - 1              flag (RE > 0 only): output 0; q clamped to it
//   rs     = QF + 1 - RE - RA
//   i_r    = q >> rs  (RA bits),  f_r = q & (2^rs - 1)  (rs bits)
//   r0, r1 = R[i_r], R[i_r + 1]               u(RF+1).RF   (R table, tables.hpp)
//   r      = r0 + rnd((r1 - r0) * f_r, rs)    u(RF+1).RF   (between r0 and r1: no overflow)
//   theta2 = sat(rnd(q * r, QF + RF - TF))    u(TF+2).TF   (< 2.47: never saturates)
// Stage 3, scale, w = s2 * theta2:
//   w_r    = rnd(s2 * theta2, SF + TF - WF)   u(SI+2+WF).WF  (product u(SI+SF+TF+2) exact)
//   cut    = w_r >= W_CUT                     flag: output 0; W_CUT = rnd((pi/2)^2 2^WF)
//   w      = cut ? 0 : w_r                    u(WF+2).WF   (< (pi/2)^2)
// Stage 4, cos, c = C(w) = cos(sqrt(w)):
//   cs     = WF + 2 - CA
//   i_c    = w >> cs,  f_c = w & (2^cs - 1)   (cs bits)
//   c0, c1 = C[i_c], C[i_c + 1]               s(CF+2).CF   (C table, tables.hpp)
//   c_i    = c0 + rnd((c1 - c0) * f_c, cs)    s(CF+2).CF
//   c      = clamp(c_i, 0, 2^CF)              u(CF+1).CF   (clamp to [0, 1])
// Stage 5, power, y = c^k, K_MAX - 1 multiplier stages j = 2..K_MAX:
//   p_1    = c
//   p_j    = j <= k ? rnd(p_(j-1) * c, CF) : p_(j-1)    u(CF+1).CF  (stays <= 1)
//   y_pre  = rnd(p_K_MAX, CF - YF)            u(YF+1).YF   (<= 2^YF: 1.0 is exact)
//   y      = (t_le0 | q_hi | cut) ? 0 : y_pre u(YF+1).YF   THE OUTPUT LOBE
// Stage 6, normalise (normalise = on only):
//   out    = sat(rnd(coef * y, KF + YF - OF)) u(KI+OF).OF  saturated to 2^(KI+OF) - 1
//
//
// ------------------------ lobe = blinn: exact cos^n ------------------------
// In both modes cos(theta) = 1 - q/2, so cos^n = 2^(-n L(q)), L(q) =
// -log2(1 - q/2). Stage 1 and the flags t_le0, q_hi as above; k_max = 1 and
// every material's k = 1; the materials' s2 is n itself (u(SI+SF).SF, n in
// [2, n_max]); per pixel, s2_slope = 1.0 in u(SF+NI+1).(SF+NI), so s2 = n
// exactly, and coef_slope = rnd(1/(2 pi)), coef_offset = rnd(1/pi).
// LI = l_int_bits (2^LI > (YF + 2)/2), EB = e_bits (2^EB > YF + 1).
// Stage 2, L = q * (L(q)/q), the table of L(q)/q like R above:
//   r0, r1 = LQ[i_r], LQ[i_r + 1]             u(RF+3).RF  (LQ table, tables.hpp;
//                                              entries saturate at 2^(RF+3) - 1:
//                                              only the one at q = 2 does)
//   r      = r0 + rnd((r1 - r0) * f_r, rs)    u(RF+3).RF
//   l      = sat(rnd(q * r, QF + RF - TF))    u(TF+LI).TF   (theta2's slot)
// Stage 3, w = n L:
//   w_r    = rnd(s2 * l, SF + TF - WF)        u(SI+LI+WF).WF
//   cut    = w_r >= W_CUT                     flag: output 0; W_CUT = (YF + 2) 2^WF
//                                              (2^-w < 2^-(YF+2): rounds to 0)
//   w      = cut ? 0 : w_r                    u(EB+WF).WF
// Stage 4, exp, 2^-w (no power stage):
//   e      = w >> WF,  f = w & (2^WF - 1)     e in 0..YF+1
//   cs     = WF - CA
//   i_c    = f >> cs,  f_c = f & (2^cs - 1)
//   c0, c1 = E[i_c], E[i_c + 1]               s(CF+2).CF  (E table: 2^-f, 2^CA + 1 entries)
//   c      = c0 + rnd((c1 - c0) * f_c, cs)    u(CF+1).CF  in [1/2, 1]: no clamp
//   y_pre  = rnd(c, CF - YF + e)              u(YF+1).YF  (one rounding: the shift by e
//                                              and the drop to YF together)
//   y      = (t_le0 | q_hi | cut) ? 0 : y_pre             THE OUTPUT LOBE
// Stage 6, normalise, as above with coef = rnd((n + 2)/(2 pi)) (or per pixel
//   the multiply-add of its line; exact but for the rounding of its constants).
//
// ------------------ lobe = lut: the table peer, cos^n read ------------------
// The fixed-function design: one table of cos^n per material over q (in both
// modes cos = 1 - q/2, so a table over q is a table over N.H), linearly
// interpolated. Stage 1, t_le0, q_hi and the range cut RE as above; k_max = 1,
// every k = 1; no per-pixel n (a table per fixed n). TN = 2^RA + 1 entries a
// material; material m's word carries its table base s2 = m TN (s2's field,
// no multiplier for the address).
// Stage 2, lut (the angle stage's table read and interpolation):
//   T_m[i] = rnd((1 - i 2^(rs-QF-1))^n 2^RF), i = 0 .. 2^RA  u(RF+1).RF
//                                              (MPFR, half-up once: 1.0 is exact;
//                                              the LUT table, tables.hpp)
//   i_r, f_r as above; a = s2 + i_r           (the material's base plus i_r)
//   t0, t1 = LUT[a], LUT[a + 1]               u(RF+1).RF
//   y_full = t0 + rnd((t1 - t0) * f_r, rs)    u(RF+1).RF  (between t1 and t0)
//   y_pre  = rnd(y_full, RF - YF)             u(YF+1).YF  (r_frac >= y_frac)
//   y      = (t_le0 | q_hi) ? 0 : y_pre       THE OUTPUT LOBE
// No stages 3, 4 and 5. Stage 6 as above with coef = rnd((n + 2)/(2 pi)).
// The trace's r0, r1, r are t0, t1, y_full. The C table is unused (two
// zero entries, so that every file the RTL names exists).
// Blinn defaults (default_config() with lobe = blinn, k_max = 1): LQ 513 x
// u31.28; l u38.34; w_r u50.32, W_CUT = 18 << 32, w u37.32; E 1025 x s30.28,
// cs = 22; the shift CF - YF + e = 12..29.
// ==========================================================================
// Defaults (B = 24): N, H s24.23; d s25.23; sq u48.46; q_full u50.46; q u35.34;
// R 513 x u29.28, rs = 26; theta2 u36.34 (q*r product u64.62); s2 u36.22;
// w_r from a u72.56 product to u48.32, W_CUT = 0x277a79938 (u34.32);
// C 633 x s30.28 (1024 intervals over [0,4), i_c <= 631), cs = 24; c u29.28;
// p_j u29.28 (products u58.56); y u17.16; coef u32.20; out u28.16 from u49.36.
// ==========================================================================
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "datapath_shape.hpp"
#include "fixed_point.hpp"
#include "tables.hpp"
#include "unit_avx2.hpp"
#include "unit_config.hpp"
#include "unit_io.hpp"
#include "vec3.hpp"

namespace lobefx {

// Every stage's integer, as the datapath description above names it.
struct StageTrace {
  InputCodes in{};
  std::uint32_t material = 0;
  bool per_pixel = false;
  std::int64_t n_code = 0;  // per-pixel n (n_fmt()), 0 for a fixed material
  int k = 0;
  int k_max = 0;
  std::array<std::int64_t, 3> d{};  // chord: d_i; dot: p_i
  std::int64_t q_full = 0;
  bool t_le0 = false;
  bool q_hi = false;  // q past the R table's range (clamped to it): output 0
  std::int64_t q = 0;
  std::int64_t i_r = 0, f_r = 0, r0 = 0, r1 = 0, r = 0, theta2 = 0;
  std::int64_t s2 = 0, w_r = 0;
  bool cut = false;
  std::int64_t w = 0;
  std::int64_t i_c = 0, f_c = 0, c0 = 0, c1 = 0, c_i = 0, c = 0;
  std::array<std::int64_t, 16> p{};  // p[j-1] = p_j, j = 1..k_max
  std::int64_t y_pre = 0, y = 0;
  std::int64_t coef = 0, out = 0;
  bool blinn = false;  // lobe = blinn: i_c.. c are the exp stage's, e its shift
  std::int64_t e = 0;
  bool lut = false;  // lobe = lut: r0, r1, r are t0, t1, y_full; stages 3-5 are 0
};
// "name = value" per line, decimal and hex.
std::string to_string(const StageTrace& t);

class UnitModel {
 public:
  // Validates cfg, builds the tables and quantizes cfg.materials.
  explicit UnitModel(UnitConfig cfg);

  const UnitConfig& config() const { return cfg_; }
  // Every shift, width and limit of the datapath (datapath_shape.hpp).
  const DatapathShape& shape() const { return shape_; }
  const Table& r_table() const { return r_; }
  const Table& c_table() const { return c_; }
  std::int64_t w_cut() const { return shape_.w_cut; }
  const std::vector<MaterialConsts>& materials() const { return mats_; }
  // Appends a material (checked and quantized); returns its index.
  std::uint32_t add_material(double n, int k, bool normalise = true);
  std::uint32_t add_material(const MaterialSpec& m);
  // n as the per-pixel n input carries it (half-up, saturating to n_fmt()).
  std::int64_t quantize_n(double n) const;
  double n_value(std::int64_t n_code) const { return fx::to_double(n_code, cfg_.n_frac_bits); }
  // A per-pixel material's s2 and coef for n_code, as stage 1 computes them
  // (unit_model.hpp); a fixed material's constants as they are.
  MaterialConsts pixel_consts(const MaterialConsts& m, std::int64_t n_code) const;

  // Upstream quantization: round half-up to input_fmt(), saturate to its range.
  // Finite values only (DomainError otherwise).
  std::int64_t quantize_component(double v) const;
  InputCodes quantize(const Vec3& N, const Vec3& H) const;
  Vec3 component_values(const InputCodes& c, bool h) const;  // h: the H half

  // n_code: the sample's n (n_fmt()) for a per-pixel material; else ignored.
  UnitOutput eval(const InputCodes& in, std::uint32_t material, std::int64_t n_code = 0) const;
  StageTrace trace(const InputCodes& in, std::uint32_t material, std::int64_t n_code = 0) const;
  // y[i] (and out[i] if out != nullptr) for every sample of the batch.
  // Codes must lie in input_fmt() and material indices be valid (checked).
  // On a bad code or material it throws DomainError; y and out are then
  // partly written.
  void eval_batch(const InputBatch& in, std::int64_t* y, std::int64_t* out = nullptr) const;
  // Whether eval_batch runs its AVX2 path (same integers, 4 samples a step).
  bool batch_uses_avx2() const { return avx2_.has_value(); }

  // The unit from stage 2 on: after stage 1 it is a function of q (a q_fmt()
  // code, t_le0 clear: q_full < 2), the material and, per pixel, the n code.
  // The same stages as eval and eval_batch run after their stage 1 (one
  // definition each), for exhaustive sweeps over q (error_bound.hpp).
  // DomainError for a q outside q_fmt(), a bad material or n code.
  UnitOutput eval_q(std::int64_t q, std::uint32_t material, std::int64_t n_code = 0) const;
  // y[i] (and out[i] if out != nullptr) of q[i], count codes of one
  // material and n code: eval_batch's scalar stages after its stage 1.
  void eval_q_batch(const std::int64_t* q, std::size_t count, std::uint32_t material, std::int64_t n_code,
                    std::int64_t* y, std::int64_t* out = nullptr) const;

  // Stages 2 and 4 alone (table lookup with interpolation), for exhaustive
  // tests: r from q (q_fmt() code) and c (clamped to [0, 1]) from w (< w_cut()).
  // lut: r_interp is y_full of material 0's table; c_interp refuses.
  std::int64_t r_interp(std::int64_t q) const;
  std::int64_t c_interp(std::int64_t w) const;

  double y_value(std::int64_t y) const { return fx::to_double(y, cfg_.y_frac); }
  double out_value(std::int64_t out) const { return fx::to_double(out, cfg_.out_frac); }
  // The exact q of the quantized inputs, as a double (exact: < 2^53 raw), and
  // the angle it implies, 2 asin(sqrt(q)/2) (q clamped to [0, 4]).
  double q_exact(const InputCodes& in) const;
  double implied_angle(const InputCodes& in) const;

 private:
  template <bool kTrace>
  UnitOutput run(const std::int64_t* in, const MaterialConsts& m, StageTrace* t) const;
  template <bool kTrace>
  UnitOutput run_from_q(std::int64_t q, bool t_le0, const MaterialConsts& m, StageTrace* t) const;
  void check_codes(const InputCodes& in) const;
  void check_q(std::int64_t q) const;
  const MaterialConsts& material_at(std::uint32_t material) const;
  void push_material(MaterialConsts m);

  UnitConfig cfg_;
  Table r_, c_;
  DatapathShape shape_;
  std::vector<MaterialConsts> mats_;
  // The batch's AVX2 path (unit_avx2.hpp), where it serves this unit.
  std::optional<detail::Avx2Batch> avx2_;
};

}  // namespace lobefx
