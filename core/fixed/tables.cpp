#include "tables.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <vector>

#include "datapath_shape.hpp"
#include "domain.hpp"

namespace lobefx {
namespace {

constexpr mpfr_prec_t kPrec = 256;

struct Mp {
  mpfr_t v;
  Mp() { mpfr_init2(v, kPrec); }
  ~Mp() { mpfr_clear(v); }
  Mp(const Mp&) = delete;
  Mp& operator=(const Mp&) = delete;
};

// round_half_up(v * 2^frac) as an integer; v is consumed.
std::int64_t round_scaled(Mp& v, int frac) {
  mpfr_mul_2si(v.v, v.v, frac, MPFR_RNDN);  // exact
  Mp h;
  mpfr_set_d(h.v, 0.5, MPFR_RNDN);
  mpfr_add(v.v, v.v, h.v, MPFR_RNDN);  // exact at 256 bits for |v| < 2^200
  return mpfr_get_si(v.v, MPFR_RNDD);
}

// R(q) into r: q = num * 2^-sh exactly.
void r_value(Mp& r, long num, int sh) {
  if (num == 0) {
    mpfr_set_ui(r.v, 1, MPFR_RNDN);
    return;
  }
  Mp q;
  mpfr_set_si_2exp(q.v, num, -sh, MPFR_RNDN);
  mpfr_sqrt(r.v, q.v, MPFR_RNDN);
  mpfr_div_2ui(r.v, r.v, 1, MPFR_RNDN);
  mpfr_asin(r.v, r.v, MPFR_RNDN);
  mpfr_mul_2ui(r.v, r.v, 1, MPFR_RNDN);
  mpfr_sqr(r.v, r.v, MPFR_RNDN);
  mpfr_div(r.v, r.v, q.v, MPFR_RNDN);
}

// L(q)/q into r, L(q) = -log2(1 - q/2), L(0)/0 = 1/(2 ln 2); q = num * 2^-sh < 2.
void lq_value(Mp& r, long num, int sh) {
  if (num == 0) {
    mpfr_const_log2(r.v, MPFR_RNDN);
    mpfr_mul_2ui(r.v, r.v, 1, MPFR_RNDN);
    mpfr_ui_div(r.v, 1, r.v, MPFR_RNDN);
    return;
  }
  Mp q, l2;
  mpfr_set_si_2exp(q.v, num, -sh, MPFR_RNDN);
  mpfr_div_2ui(r.v, q.v, 1, MPFR_RNDN);
  mpfr_neg(r.v, r.v, MPFR_RNDN);
  mpfr_log1p(r.v, r.v, MPFR_RNDN);  // ln(1 - q/2) < 0
  mpfr_const_log2(l2.v, MPFR_RNDN);
  mpfr_div(r.v, r.v, l2.v, MPFR_RNDN);
  mpfr_neg(r.v, r.v, MPFR_RNDN);
  mpfr_div(r.v, r.v, q.v, MPFR_RNDN);
}

// (1 - q/2)^n into r, q = num * 2^-sh <= 2 (1 - q/2 is exact at 256 bits).
void lut_value(Mp& r, long num, int sh, double n) {
  Mp b, e;
  mpfr_set_si_2exp(b.v, num, -sh - 1, MPFR_RNDN);
  mpfr_ui_sub(b.v, 1, b.v, MPFR_RNDN);
  mpfr_set_d(e.v, n, MPFR_RNDN);
  mpfr_pow(r.v, b.v, e.v, MPFR_RNDN);
}

void c_value(Mp& c, long num, int sh) {
  mpfr_set_si_2exp(c.v, num, -sh, MPFR_RNDN);
  mpfr_sqrt(c.v, c.v, MPFR_RNDN);
  mpfr_cos(c.v, c.v, MPFR_RNDN);
}

std::string formula(const char* fmt, int v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::int64_t w_cut_code(const UnitConfig& cfg) { return cfg.kind().w_cut(cfg); }

std::int64_t quarter_pi_squared_code(int frac) {
  Mp v;
  mpfr_const_pi(v.v, MPFR_RNDN);
  mpfr_div_2ui(v.v, v.v, 1, MPFR_RNDN);
  mpfr_sqr(v.v, v.v, MPFR_RNDN);
  return round_scaled(v, frac);
}

namespace {

// round_half_up((1 - q/2)^n * 2^frac), q = num * 2^-sh, from double pow where
// that decides it: the base is exact, pow's result within 2^-50 of itself
// (glibc: 0.52 ulp), so the rounding is certain unless v * 2^frac + 1/2
// lies that close to a whole number; nullopt then (MPFR decides).
std::optional<std::int64_t> lut_entry_fast(long num, int sh, double n, int frac) {
  const double x = std::ldexp(static_cast<double>(num), -sh - 1), b = 1 - x;
  if (x > 1 || 1 - b != x) return std::nullopt;  // base not exact in double
  const double v = std::pow(b, n);
  if (v < 0x1p-900) return 0;  // v 2^frac < 2^-800 rounds to 0 (and v is no subnormal past it)
  const double y = std::ldexp(v, frac) + 0.5;  // exact: y < 2^41 has 12 bits to spare
  const double f = std::floor(y), margin = std::ldexp(v, frac) * 0x1p-49 + 0x1p-30;
  if (y - f < margin || f + 1 - y < margin) return std::nullopt;
  return static_cast<std::int64_t>(f);
}

}  // namespace

std::vector<std::int64_t> make_lut_entries(const UnitConfig& cfg, double n) {
  const int sh = cfg.r_addr_bits + cfg.r_range_bits - 1;
  const long count = (1L << cfg.r_addr_bits) + 1;
  std::vector<std::int64_t> e;
  e.reserve(count);
  for (long i = 0; i < count; ++i) {
    if (const auto fast = lut_entry_fast(i, sh, n, cfg.r_frac)) {
      e.push_back(*fast);
      continue;
    }
    Mp r;
    lut_value(r, i, sh, n);
    e.push_back(round_scaled(r, cfg.r_frac));
  }
  return e;
}

std::int64_t lut_entry_mpfr(long num, int sh, double n, int frac) {
  Mp r;
  lut_value(r, num, sh, n);
  return round_scaled(r, frac);
}

Table make_r_table(const UnitConfig& cfg) {
  cfg.validate();
  return cfg.kind().r_table(cfg);
}

namespace {

// The R slot's frame: name, formula, format and abscissae of the R table.
Table r_frame(const UnitConfig& cfg) {
  Table t;
  t.name = "R";
  const int sh = cfg.r_addr_bits + cfg.r_range_bits - 1;  // q_i = i * 2^-sh
  t.formula = formula("R(q) = (2 asin(sqrt(q)/2))^2 / q, q = i * 2^-%d", sh);
  t.fmt = cfg.r_fmt();
  t.addr_bits = cfg.r_addr_bits;
  t.step = std::ldexp(1.0, -sh);
  t.entries.reserve((1L << cfg.r_addr_bits) + 1);
  return t;
}

}  // namespace

Table lut_r_table(const UnitConfig& cfg) {
  Table t = r_frame(cfg);
  const int sh = cfg.r_addr_bits + cfg.r_range_bits - 1;
  t.name = "LUT";
  t.formula = formula("cos^n = (1 - q/2)^n per material, 2^r_addr_bits + 1 entries each, q = i * 2^-%d", sh);
  for (const MaterialSpec& m : cfg.materials) {
    const std::vector<std::int64_t> e = make_lut_entries(cfg, m.n);
    t.entries.insert(t.entries.end(), e.begin(), e.end());
  }
  return t;
}

Table lq_r_table(const UnitConfig& cfg) {
  Table t = r_frame(cfg);
  const int sh = cfg.r_addr_bits + cfg.r_range_bits - 1;
  const long count = (1L << cfg.r_addr_bits) + 1;
  t.name = "LQ";
  t.formula = formula("L(q)/q, L(q) = -log2(1 - q/2), saturated; q = i * 2^-%d", sh);
  // L(q)/q grows without bound towards q = 2: entries saturate (only the
  // one at q = 2 with r_addr_bits <= 15), and any sample there is cut.
  const std::int64_t top = t.fmt.max_raw();
  for (long i = 0; i < count; ++i) {
    if (std::ldexp(static_cast<double>(i), -sh) >= 2) {
      t.entries.push_back(top);
      continue;
    }
    Mp r;
    lq_value(r, i, sh);
    t.entries.push_back(std::min(round_scaled(r, cfg.r_frac), top));
  }
  return t;
}

Table angle_r_table(const UnitConfig& cfg) {
  Table t = r_frame(cfg);
  const int sh = cfg.r_addr_bits + cfg.r_range_bits - 1;
  const long count = (1L << cfg.r_addr_bits) + 1;
  for (long i = 0; i < count; ++i) {
    Mp r;
    r_value(r, i, sh);
    t.entries.push_back(round_scaled(r, cfg.r_frac));
  }
  return t;
}

Table make_c_table(const UnitConfig& cfg) {
  cfg.validate();
  return cfg.kind().c_table(cfg);
}

namespace {

Table c_frame(const UnitConfig& cfg) {
  Table t;
  t.name = "C";
  t.formula = formula("C(w) = cos(sqrt(w)), w = i * 2^-%d", cfg.c_addr_bits - 2);
  t.fmt = cfg.c_entry_fmt();
  t.addr_bits = cfg.c_addr_bits;
  return t;
}

}  // namespace

Table unused_c_table(const UnitConfig& cfg) {
  Table t = c_frame(cfg);
  t.formula = "unused (lobe = " + std::string(name(cfg.lobe)) + ")";
  t.step = 1;
  t.entries = {0, 0};
  return t;
}

Table exp_c_table(const UnitConfig& cfg) {
  Table t = c_frame(cfg);
  // E(f) = 2^-f at f_i = i 2^-CA, i = 0 .. 2^CA: w's fraction in [0, 1).
  t.name = "E";
  t.formula = formula("E(f) = 2^-f, f = i * 2^-%d", cfg.c_addr_bits);
  t.step = std::ldexp(1.0, -cfg.c_addr_bits);
  for (long i = 0; i <= (1L << cfg.c_addr_bits); ++i) {
    Mp e;
    mpfr_set_si_2exp(e.v, -i, -cfg.c_addr_bits, MPFR_RNDN);
    mpfr_exp2(e.v, e.v, MPFR_RNDN);
    t.entries.push_back(round_scaled(e, cfg.c_frac));
  }
  return t;
}

Table cos_c_table(const UnitConfig& cfg) {
  Table t = c_frame(cfg);
  t.step = std::ldexp(1.0, 2 - cfg.c_addr_bits);
  // The last interval is the one holding the largest w let through.
  const DatapathShape S = shape_of(cfg, w_cut_code(cfg));
  const long last = static_cast<long>((S.w_cut - 1) >> S.cs);
  for (long i = 0; i <= last + 1; ++i) {
    Mp c;
    c_value(c, i, cfg.c_addr_bits - 2);
    t.entries.push_back(round_scaled(c, cfg.c_frac));
  }
  return t;
}

void release_thread_mpfr_caches() { mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE); }

double r_exact(double q) {
  Mp r, x;
  if (q == 0) return 1;
  mpfr_set_d(x.v, q, MPFR_RNDN);
  mpfr_sqrt(r.v, x.v, MPFR_RNDN);
  mpfr_div_2ui(r.v, r.v, 1, MPFR_RNDN);
  mpfr_asin(r.v, r.v, MPFR_RNDN);
  mpfr_mul_2ui(r.v, r.v, 1, MPFR_RNDN);
  mpfr_sqr(r.v, r.v, MPFR_RNDN);
  mpfr_div(r.v, r.v, x.v, MPFR_RNDN);
  return mpfr_get_d(r.v, MPFR_RNDN);
}

double lq_exact(double q) {
  if (q == 0) return 1 / (2 * std::log(2.0));
  Mp r, x, l2;
  mpfr_set_d(x.v, -q / 2, MPFR_RNDN);  // exact
  mpfr_log1p(r.v, x.v, MPFR_RNDN);
  mpfr_const_log2(l2.v, MPFR_RNDN);
  mpfr_div(r.v, r.v, l2.v, MPFR_RNDN);
  mpfr_neg(r.v, r.v, MPFR_RNDN);
  mpfr_set_d(x.v, q, MPFR_RNDN);
  mpfr_div(r.v, r.v, x.v, MPFR_RNDN);
  return mpfr_get_d(r.v, MPFR_RNDN);
}

double lut_exact(double q, double n) {
  Mp b, e, r;
  mpfr_set_d(b.v, q, MPFR_RNDN);
  mpfr_div_2ui(b.v, b.v, 1, MPFR_RNDN);
  mpfr_ui_sub(b.v, 1, b.v, MPFR_RNDN);
  mpfr_set_d(e.v, n, MPFR_RNDN);
  mpfr_pow(r.v, b.v, e.v, MPFR_RNDN);
  return mpfr_get_d(r.v, MPFR_RNDN);
}

int lut_range_bits(double n_min, int y_frac) {
  // (1 - q/2)^n = 2^-(y_frac + 1) at q_z = 2 (1 - 2^(-(y_frac + 1)/n)) = -2 expm1(-(y_frac + 1) ln 2 / n).
  const double qz = -2 * std::expm1(-(y_frac + 1) * std::log(2.0) / n_min);
  int re = 0;
  while (std::ldexp(1.0, 1 - (re + 1)) >= qz) ++re;
  return re;
}

double c_exact(double w) {
  Mp c;
  mpfr_set_d(c.v, w, MPFR_RNDN);
  mpfr_sqrt(c.v, c.v, MPFR_RNDN);
  mpfr_cos(c.v, c.v, MPFR_RNDN);
  return mpfr_get_d(c.v, MPFR_RNDN);
}

std::string hex_word(fx::i128 v, int width) {
  using u128 = unsigned __int128;
  const u128 u = static_cast<u128>(v) & ((u128{1} << width) - 1);
  const int digits = (width + 3) / 4;
  std::string s(digits, '0');
  for (int d = 0; d < digits; ++d) s[digits - 1 - d] = "0123456789abcdef"[(u >> (4 * d)) & 0xf];
  return s;
}

void write_readmemh(std::ostream& os, const Table& t) {
  os << "// lobefx table " << t.name << ": " << t.formula << "\n"
     << "// " << t.entries.size() << " entries, format " << t.fmt.str()
     << " (two's complement), rounded half-up once from 256-bit MPFR\n";
  for (auto e : t.entries) os << hex_word(e, t.fmt.width) << "\n";
}

void write_material_readmemh(std::ostream& os, const UnitConfig& cfg,
                             const std::vector<MaterialConsts>& mats) {
  const int kb = cfg.k_bits(), sb = cfg.s2_fmt().width, cb = cfg.coef_fmt().width;
  const int pb = cfg.s2_slope_fmt().width, csb = cfg.coef_slope_fmt().width, cob = cfg.coef_offset_fmt().width;
  os << "// lobefx material table: {k u" << kb;
  if (cfg.per_pixel_n)
    os << ", pp u1, s2_slope " << cfg.s2_slope_fmt().str() << ", coef_slope " << cfg.coef_slope_fmt().str()
       << ", coef_offset " << cfg.coef_offset_fmt().str();
  os << ", s2 " << cfg.s2_fmt().str() << ", coef " << cfg.coef_fmt().str() << "}, MSB first, "
     << cfg.material_word_bits() << " bits\n";
  for (const auto& m : mats) {
    // The word can pass 128 bits (per-pixel fields): built as bits, MSB first.
    std::vector<bool> bits;
    auto put = [&bits](std::int64_t v, int width) {
      for (int i = width - 1; i >= 0; --i) bits.push_back((static_cast<std::uint64_t>(v) >> i) & 1);
    };
    put(m.k, kb);
    if (cfg.per_pixel_n) {
      os << "// n = " << (m.per_pixel ? "per pixel in [" + format_double(m.n_lo) + ", " : "")
         << m.n << (m.per_pixel ? "]" : "") << ", k = " << m.k << "\n";
      put(m.per_pixel ? 1 : 0, 1);
      put(m.s2_slope, pb);
      put(m.coef_slope, csb);
      put(m.coef_offset, cob);  // two's complement, its low cob bits
    } else {
      os << "// n = " << m.n << ", k = " << m.k << "\n";
    }
    put(m.s2, sb);
    put(m.coef, cb);
    while (bits.size() % 4) bits.insert(bits.begin(), false);
    static const char* hex = "0123456789abcdef";
    for (std::size_t i = 0; i < bits.size(); i += 4)
      os << hex[bits[i] * 8 + bits[i + 1] * 4 + bits[i + 2] * 2 + bits[i + 3]];
    os << "\n";
  }
}

}  // namespace lobefx
