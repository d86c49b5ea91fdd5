#pragma once
// The unit's two function tables, generated from a UnitConfig. Each entry is
// computed with MPFR at 256 bits and rounded once (half-up) into its format,
// so every entry is the correctly rounded value (ties up). The RTL loads the
// very same bits from the $readmemh files write_readmemh() produces.
//
//   R table: R(q) = (2 asin(sqrt(q)/2))^2 / q, R(0) = 1, at
//            q_i = i * 2^(1 - r_addr_bits - r_range_bits), i = 0 .. 2^r_addr_bits
//            (the last entry is q = 2^(1 - r_range_bits)), format r_fmt().
//   C table: C(w) = cos(sqrt(w)) at w_i = i * 2^(2 - c_addr_bits),
//            i = 0 .. i_last + 1 where i_last is the interval holding the
//            largest w the unit lets through (w_cut - 1); the last entry lies
//            past (pi/2)^2 and is slightly negative, so interpolation in the
//            last interval stays exact. Format c_entry_fmt() (signed).
//   lobe = blinn: the LQ table L(q)/q, L(q) = -log2(1 - q/2), at the R
//            table's abscissae (format r_fmt(); entries saturate, the one at
//            q = 2 does), in the R slot; the E table 2^-f at f_i = i *
//            2^-c_addr_bits, i = 0 .. 2^c_addr_bits, in the C slot (format
//            c_entry_fmt(); the RTL reads it from the C file).
//   lobe = lut: the LUT table in the R slot, each material's cos^n table
//            T_m[i] = (1 - q_i/2)^n at the R table's abscissae q_i, format
//            r_fmt(), one after the other (material m from m (2^r_addr_bits + 1));
//            the C table is two zero entries (no stage reads it).
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "fixed_point.hpp"
#include "unit_config.hpp"

namespace lobefx {

struct Table {
  const char* name = "";  // "R" or "C"
  std::string formula;  // what an entry holds, for file headers
  fx::Format fmt;       // format of one entry
  int addr_bits = 0;    // interval index bits
  double step = 0;      // spacing of the abscissae
  std::vector<std::int64_t> entries;
};

// The tables of cfg's kind (UnitKind::r_table, c_table); cfg is validated first.
Table make_r_table(const UnitConfig& cfg);
// One material's lut table (2^r_addr_bits + 1 entries, r_fmt()) for cos^n.
// Entries come from double pow where its error bound decides the rounding,
// from MPFR where it does not (lut_entry_mpfr: MPFR alone, for the tests).
std::vector<std::int64_t> make_lut_entries(const UnitConfig& cfg, double n);
std::int64_t lut_entry_mpfr(long num, int sh, double n, int frac);  // q = num * 2^-sh
Table make_c_table(const UnitConfig& cfg);
// The tables the kinds choose from (above: R, LQ, LUT in the R slot; C, E
// or none in the C slot); cfg is valid.
Table angle_r_table(const UnitConfig& cfg);
Table lq_r_table(const UnitConfig& cfg);
Table lut_r_table(const UnitConfig& cfg);
Table cos_c_table(const UnitConfig& cfg);
Table exp_c_table(const UnitConfig& cfg);
Table unused_c_table(const UnitConfig& cfg);

// w_cut = round_half_up((pi/2)^2 * 2^w_frac): w >= w_cut means the lobe is 0
// (Blinn: (y_frac + 2) 2^w_frac, where 2^-w rounds to 0).
std::int64_t w_cut_code(const UnitConfig& cfg);
std::int64_t quarter_pi_squared_code(int frac);  // rnd((pi/2)^2 2^frac)

// High-precision (MPFR) values of the tabulated functions, for tests and error
// analysis: R(q) and C(w) rounded to double.
// MPFR keeps its constants (pi, log 2) per thread: a worker thread that
// built tables or materials calls this before it ends, or they leak.
void release_thread_mpfr_caches();

double r_exact(double q);
double c_exact(double w);
double lq_exact(double q);  // L(q)/q, q in [0, 2)
double lut_exact(double q, double n);  // (1 - q/2)^n, q in [0, 2]
// The largest range cut r_range_bits whose table range q < 2^(1 - RE) still
// holds every q where cos^n (n >= n_min) is at least half an ulp of y
// (2^-(y_frac + 1)): past it the lut unit's output 0 is within half an ulp.
int lut_range_bits(double n_min, int y_frac);

// $readmemh text: "//" comment lines naming the table and format, then one
// entry per line, fmt.width bits in two's complement, ceil(width/4) hex digits.
void write_readmemh(std::ostream& os, const Table& t);
// The material table for $readmemh: one line per material, the fields packed
// MSB first as {k (k_bits), s2 (s2_fmt().width), coef (coef_fmt().width)}.
void write_material_readmemh(std::ostream& os, const UnitConfig& cfg,
                             const std::vector<MaterialConsts>& mats);
// Hex text of the low `width` bits of v, zero-padded to ceil(width/4) digits.
std::string hex_word(fx::i128 v, int width);

}  // namespace lobefx
