#pragma once
// UnitConfig: the single source of truth for the specular unit's widths,
// switches, tables and material constants. The C++ model (unit_model.hpp)
// and the RTL are both built from one of these. Field names below are the
// names the datapath description in unit_model.hpp uses.
//
// Notation: uW.F is an unsigned W-bit value with F fraction bits, sW.F a
// signed (two's-complement) one; the value is raw * 2^-F.
//
// The default configuration (default_config()):
//   input_bits  B = 24     N, H components s24.23, range [-1, 1 - 2^-23]
//   mode          chord    q = |N-H|^2
//   q_frac        34       q     u35.34 in [0, 2)
//   r_addr_bits   9        R(q): 512 intervals over [0, 2), 513 entries u29.28
//   r_frac        28
//   theta2_frac   34       theta2 u36.34 in [0, 2.47)
//   s2_int, s2_frac 14, 22 s2 = 0.95 n / k, u36.22 (s2 < 16384)
//   w_frac        32       w u34.32 in [0, (pi/2)^2)
//   c_addr_bits   10       C(w): 1024 intervals over [0, 4); entries s30.28,
//                          only those up to the first one past (pi/2)^2 are stored
//   c_frac        28       c and the power chain u29.28 in [0, 1]
//   y_frac        16       y = c^k u17.16 in [0, 1]: the output lobe; its ulp is 2^-16
//   k_max         5
//   normalise     on       out = coef * y, coef u32.20 (coef < 4096), out u28.16
//   coef_int, coef_frac 12, 20
//   out_frac      16
//   rounding      half_up  at every rounding point
//   n range       [k / 0.95, 1e4]: s2 >= 1 so that t <= 0 (q >= 2) is always 0,
//                 as it is in double F_mod
//   materials     (20,1) (100,2) (1000,3) (10000,5): an example table
//
// Measured (lobefx quant --grid, 20000 samples per (n,k), seed 1; errors in
// ulps of y, 2^-16): chord mode, B = 24, n in [2, 1e4], k in 1..5:
//   arith (vs F_mod of the quantized vectors' angle)  max 0.555, rms <= 0.255
//   datapath (vs F_mod of the angle the exact q implies) max 0.555
//   e2e (vs F_mod of the exact vectors)  max 0.51 (n = 2) .. 1.32 (n = 1e4, k = 1)
// Of the 0.055 ulp above the final rounding's 0.5, most is the C table's
// linear interpolation (<= 1.6e-7, times k).
// Dot mode, B = 24: datapath still <= 0.555, but e2e = arith reaches 147 ulp
// at n = 1e4 (1.6 at n = 100): the length error of the quantized vectors
// lands on q additively.
//
// Input width B for an end-to-end error (max over k = 1..5) of at most 1 ulp
// (2 ulp), chord mode; roughly B = 19 + log2(sqrt(n)):
//   n <= 3: 19 (18)   n <= 5: 20 (18)   n <= 50: 21 (19..20)   n <= 100: 22 (20)
//   n <= 500: 23 (21..22)   n <= 2000: 24 (22..23)   n <= 1e4: 25 (23..24)
// Each bit less doubles the e2e error (B = 16: 4 ulp at n = 2, 238 at n = 1e4).
#include <cstdint>
#include <string>
#include <vector>

#include "fixed_point.hpp"
#include "pipeline_config.hpp"
#include "unit_kind.hpp"

namespace lobefx {

enum class AngleMode : std::uint8_t { chord, dot };
const char* name(AngleMode m);
AngleMode parse_angle_mode(const std::string& s);  // "chord" | "dot", else DomainError

// The lobe the unit computes: the kind (unit_kind.hpp lists them). fmod:
// the paper's angle-based F(a) (stages 4 and 5: C table and power chain);
// blinn: exact Blinn cos^n = 2^(-n L(q)) (stage 4: the 2^-f table and a
// shift; no power stage); lut: the table peer cos^n read from one table over
// q per material (stage 2 only, no stages 3 to 5). unit_model.hpp specifies
// all three.
// A Blinn unit serves n >= kBlinnNMin: its L format holds L up to where
// kBlinnNMin L passes the output's range (the zero cut).
inline constexpr double kBlinnNMin = 2;

// A material as a scene gives it.
struct MaterialSpec {
  double n = 100;  // shininess
  int k = 1;       // power of the angle-based lobe, 1 <= k <= k_max, k < n
  // false: the material's coef is exactly 1, so a unit with the normalise
  // stage passes its y through unscaled (a per-material bypass, no mux).
  bool normalise = true;
  // Per-pixel n (a gloss map): n arrives with each sample, anywhere in
  // [n_lo, n]; the unit computes s2 and coef from it (per_pixel_n units).
  bool per_pixel = false;
  double n_lo = 0;
  // The angle scale a of F(a) = cos(sqrt(a n/k) x)^k: the paper's 0.95 (F_mod)
  // or one fitted to the material (core/reference/scale_fit.hpp). It only
  // changes the material's constants, s2 = a n / k and coef, not the unit.
  double scale = 0.95;
};

struct UnitConfig {
  Lobe lobe = Lobe::fmod;
  int input_bits = 24;
  AngleMode mode = AngleMode::chord;
  int q_frac = 34;
  int r_addr_bits = 9;
  // R table range cut: the table covers q < 2^(1 - r_range_bits); a larger q
  // (no material's lobe reaches it) is clamped and its output forced to 0.
  int r_range_bits = 0;
  int r_frac = 28;
  int theta2_frac = 34;
  int s2_int = 14;
  int s2_frac = 22;
  int w_frac = 32;
  int c_addr_bits = 10;
  int c_frac = 28;
  int y_frac = 16;
  int k_max = 5;
  bool normalise = true;
  int coef_int = 12;
  int coef_frac = 20;
  int out_frac = 16;
  fx::Rounding rounding = fx::Rounding::half_up;
  double n_max = 1e4;
  // Per-pixel n: an input n per sample, u(n_int_bits + n_frac_bits).n_frac_bits;
  // a per-pixel material's s2 = rnd(n * s2_slope) and coef = rnd(n * coef_slope)
  // + coef_offset are computed in stage 1 (unit_model.hpp). Its material word
  // grows by {pp flag, s2_slope, coef_slope, coef_offset}.
  bool per_pixel_n = false;
  int n_int_bits = 10;
  int n_frac_bits = 0;
  std::vector<MaterialSpec> materials;
  // Register cuts, skid buffers and multiplier slices (pipeline_config.hpp):
  // the depth of the RTL, not its arithmetic; the default is the natural depth.
  PipelineConfig pipeline;

  // Formats derived from the fields above (see unit_model.hpp for the stages).
  constexpr fx::Format input_fmt() const { return fx::sfmt(input_bits, input_bits - 1); }
  constexpr int qfull_frac() const { return 2 * (input_bits - 1); }
  constexpr fx::Format q_fmt() const { return fx::ufmt(q_frac + 1, q_frac); }
  // What the kind's unit computes where (unit_kind.hpp), and its rules.
  constexpr const KindDatapath& datapath() const { return datapath_of(lobe); }
  const UnitKind& kind() const { return unit_kind(lobe); }
  // The unit evaluates Blinn's cos^n (exactly or from its tables): its
  // references are cos^n and its coef (n + 2) / (2 pi).
  constexpr bool cos_power() const { return datapath().cos_power; }
  // Stage 4 is the exp stage (its L(q)/q, theta2 = L and w = n L formats).
  constexpr bool exp_stage() const { return datapath().exp_stage; }
  // Stage 2 reads y from the material's table; no stages 3 to 5.
  constexpr bool table_lobe() const { return datapath().table_lobe; }
  // Blinn: L(q)/q < 8 up to q = 2 - 2^-14 (its entries saturate there); L <
  // 2^l_int_bits() > (y_frac + 2) / kBlinnNMin; w < W_CUT = (y_frac + 2) 2^w_frac.
  constexpr int l_int_bits() const {
    int b = 1;
    while ((1 << b) <= (y_frac + 2) / 2) ++b;
    return b;
  }
  constexpr int e_bits() const {  // w's integer part e <= y_frac + 1
    int b = 1;
    while ((1 << b) <= y_frac + 1) ++b;
    return b;
  }
  constexpr fx::Format r_fmt() const { return fx::ufmt(r_frac + (exp_stage() ? 3 : 1), r_frac); }
  constexpr fx::Format theta2_fmt() const {
    return fx::ufmt(theta2_frac + (exp_stage() ? l_int_bits() : 2), theta2_frac);
  }
  constexpr fx::Format s2_fmt() const { return fx::ufmt(s2_int + s2_frac, s2_frac); }
  constexpr fx::Format w_fmt() const { return fx::ufmt(w_frac + (exp_stage() ? e_bits() : 2), w_frac); }
  constexpr fx::Format c_entry_fmt() const { return fx::sfmt(c_frac + 2, c_frac); }
  constexpr fx::Format c_fmt() const { return fx::ufmt(c_frac + 1, c_frac); }
  constexpr fx::Format y_fmt() const { return fx::ufmt(y_frac + 1, y_frac); }
  constexpr fx::Format coef_fmt() const { return fx::ufmt(coef_int + coef_frac, coef_frac); }
  constexpr fx::Format out_fmt() const { return fx::ufmt(coef_int + out_frac, out_frac); }
  // bits of the per-material k field: ceil(log2(k_max + 1))
  constexpr int k_bits() const {
    int b = 1;
    while ((1 << b) < k_max + 1) ++b;
    return b;
  }
  constexpr fx::Format n_fmt() const { return fx::ufmt(n_int_bits + n_frac_bits, n_frac_bits); }
  // 0.95 / k < 1 and the coef slope < 1, with n_int_bits more fraction bits
  // than s2 and coef so that n times them keeps their precision.
  // Blinn: s2 = n, its slope exactly 1.0 (one integer bit).
  constexpr fx::Format s2_slope_fmt() const {
    return fx::ufmt(s2_frac + n_int_bits + (exp_stage() ? 1 : 0), s2_frac + n_int_bits);
  }
  constexpr fx::Format coef_slope_fmt() const { return fx::ufmt(coef_frac + n_int_bits, coef_frac + n_int_bits); }
  constexpr fx::Format coef_offset_fmt() const { return fx::sfmt(coef_int + coef_frac + 1, coef_frac); }
  // Bits of one material word: {k, [pp, s2_slope, coef_slope, coef_offset], s2, coef}.
  int material_word_bits() const;

  // Throws DomainError naming the first inconsistent field.
  void validate() const;
  // The pipeline alone (validate() checks it too): slices within the sliced
  // operand's width, no cut in a stage the unit does not have.
  void validate_pipeline() const;
  // The width of the operand multiplier m cuts into slices (0: no such
  // multiplier in this unit).
  int sliced_width(Mul m) const;
  // The configuration as "name = value" lines, for reports and RTL headers.
  std::string describe() const;
};

UnitConfig default_config();

// A material's constants, each rounded once (half-up) from a high-precision value.
struct MaterialConsts {
  double n = 0;
  int k = 1;
  std::int64_t s2 = 0;    // s2_fmt(): a n / k (a = scale)
  std::int64_t coef = 0;  // coef_fmt(): coef(n, k), 1 for a material without
                          // normalisation, 0 when the unit has no normalise stage
  double scale = 0.95;  // the a of s2 = a n / k and of coef
  // Per-pixel n (s2 and coef above are 0): the constants of s2 = n s2_slope
  // and coef = n coef_slope + coef_offset (the minimax line of coef over
  // [n_lo, n], its relative error fit_max_rel).
  bool per_pixel = false;
  double n_lo = 0;
  std::int64_t s2_slope = 0, coef_slope = 0, coef_offset = 0;
  double fit_max_rel = 0;
};

// Checks n, k and a against the configuration (n in [k/a, n_max], k in
// 1..k_max, k < n, a n / k < 2^s2_int; Blinn: n in [2, n_max], n < 2^s2_int, k = 1;
// lut: n in [2, n_max], k = 1, s2 = 0: UnitModel sets it to the table's base) and quantizes the constants; s2 =
// a n / k is computed with MPFR (a = 0.95 as the exact 95/100), coef from
// normalisation.hpp (relative error ~1e-13) before its one rounding.
MaterialConsts quantize_material(const UnitConfig& cfg, double n, int k, bool normalise = true,
                                 double scale = 0.95);
MaterialConsts quantize_material(const UnitConfig& cfg, const MaterialSpec& m);
// The Blinn lobe's coef (n + 2) / (2 pi) (MPFR, to the nearest double): the
// paper's 1 / (2 pi Int) with cos^n in Int, Int = 1 / (n + 2).
double blinn_coef(double n);
// The same check without the (slow) quantization.
void check_material(const UnitConfig& cfg, double n, int k, double scale = 0.95);

}  // namespace lobefx
