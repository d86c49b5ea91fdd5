#include "unit_config.hpp"

#include <mpfr.h>

#include <cmath>
#include <sstream>

#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx {

const char* name(AngleMode m) { return m == AngleMode::chord ? "chord" : "dot"; }

AngleMode parse_angle_mode(const std::string& s) {
  if (s == "chord") return AngleMode::chord;
  if (s == "dot") return AngleMode::dot;
  throw DomainError("mode \"" + s + "\"", std::nan(""), "chord or dot");
}

int UnitConfig::k_bits() const {
  int b = 1;
  while ((1 << b) < k_max + 1) ++b;
  return b;
}

namespace {

void need(bool ok, const char* field, double value, const std::string& allowed) {
  if (!ok) throw DomainError(field, value, allowed);
}

}  // namespace

void UnitConfig::validate() const {
  need(input_bits >= 4 && input_bits <= 30, "input_bits", input_bits, "4..30");
  need(q_frac >= 8 && q_frac <= 58, "q_frac", q_frac, "8..58");
  need(r_addr_bits >= 2 && r_addr_bits <= 16 && r_addr_bits <= q_frac, "r_addr_bits", r_addr_bits,
       "2..16 and <= q_frac");
  need(r_range_bits >= 0 && r_addr_bits + r_range_bits <= q_frac, "r_range_bits", r_range_bits,
       ">= 0 and r_addr_bits + r_range_bits <= q_frac");
  need(r_frac >= 8 && r_frac <= 60, "r_frac", r_frac, "8..60");
  need(theta2_frac >= 8 && theta2_frac <= 60, "theta2_frac", theta2_frac, "8..60");
  need(s2_frac >= 4 && s2_int >= 1 && s2_int + s2_frac <= 62, "s2_frac", s2_frac,
       "s2_int >= 1, s2_frac >= 4, s2_int + s2_frac <= 62");
  need(std::isfinite(n_max) && n_max >= 2, "n_max", n_max, "finite n_max >= 2");
  need(kModA * n_max < std::ldexp(1.0, s2_int), "n_max", n_max,
       "0.95 n_max < 2^s2_int (s2 must fit its format)");
  need(w_frac >= 8 && w_frac <= 60, "w_frac", w_frac, "8..60");
  need(s2_int + 2 + w_frac <= 62, "w_frac", w_frac, "s2_int + 2 + w_frac <= 62 (w_r width)");
  need(c_addr_bits >= 3 && c_addr_bits <= 16 && c_addr_bits <= w_frac + 1, "c_addr_bits",
       c_addr_bits, "3..16 and <= w_frac + 1");
  need(c_frac >= 8 && c_frac <= 30, "c_frac", c_frac, "8..30 (the power chain multiplies in 64 bits)");
  need(theta2_frac <= q_frac + r_frac, "theta2_frac", theta2_frac, "<= q_frac + r_frac");
  need(w_frac <= s2_frac + theta2_frac, "w_frac", w_frac, "<= s2_frac + theta2_frac");
  need(y_frac >= 1 && y_frac <= c_frac, "y_frac", y_frac, "1..c_frac");
  need(k_max >= 1 && k_max <= 15, "k_max", k_max, "1..15");
  need(coef_int >= 1 && coef_frac >= 1 && coef_int + coef_frac <= 62, "coef_frac", coef_frac,
       "coef_int, coef_frac >= 1 and coef_int + coef_frac <= 62");
  need(out_frac >= 1 && out_frac <= y_frac + coef_frac && coef_int + out_frac <= 62, "out_frac",
       out_frac, "1..y_frac + coef_frac and coef_int + out_frac <= 62");
  for (const auto& m : materials) check_material(*this, m.n, m.k);
}

std::string UnitConfig::describe() const {
  std::ostringstream o;
  o << "input_bits = " << input_bits << "  (N, H " << input_fmt().str() << ")\n"
    << "mode = " << name(mode) << "\n"
    << "q_frac = " << q_frac << "  (q " << q_fmt().str() << ")\n"
    << "r_addr_bits = " << r_addr_bits << "  (R table " << ((1 << r_addr_bits) + 1)
    << " entries " << r_fmt().str() << ")\n"
    << "r_range_bits = " << r_range_bits << "  (R table over q < 2^" << 1 - r_range_bits << ")\n"
    << "r_frac = " << r_frac << "\n"
    << "theta2_frac = " << theta2_frac << "  (theta2 " << theta2_fmt().str() << ")\n"
    << "s2 = " << s2_fmt().str() << "\n"
    << "w_frac = " << w_frac << "  (w " << w_fmt().str() << ")\n"
    << "c_addr_bits = " << c_addr_bits << "  (C entries " << c_entry_fmt().str() << ")\n"
    << "c_frac = " << c_frac << "  (c, power chain " << c_fmt().str() << ")\n"
    << "y_frac = " << y_frac << "  (y " << y_fmt().str() << ")\n"
    << "k_max = " << k_max << "\n"
    << "normalise = " << (normalise ? "on" : "off") << "  (coef " << coef_fmt().str()
    << ", out " << out_fmt().str() << ")\n"
    << "rounding = " << fx::name(rounding) << "\n"
    << "n_max = " << format_double(n_max) << "\n"
    << "materials = " << materials.size() << "\n";
  for (const auto& m : materials) o << "  n = " << format_double(m.n) << ", k = " << m.k << "\n";
  return o.str();
}

UnitConfig default_config() {
  UnitConfig c;
  c.materials = {{20, 1}, {100, 2}, {1000, 3}, {10000, 5}};
  return c;
}

void check_material(const UnitConfig& cfg, double n, int k) {
  check_n(n);
  check_k(k, n);
  if (k > cfg.k_max) throw DomainError("k", k, "k <= k_max = " + std::to_string(cfg.k_max));
  if (!(n * kModA >= k))
    throw DomainError("n", n, "n >= k / 0.95 = " + format_double(k / kModA) +
                                  " (s2 = 0.95 n / k >= 1)");
  if (!(n <= cfg.n_max))
    throw DomainError("n", n, "n <= n_max = " + format_double(cfg.n_max));
}

MaterialConsts quantize_material(const UnitConfig& cfg, double n, int k, bool normalise) {
  check_material(cfg, n, k);
  MaterialConsts m;
  m.n = n;
  m.k = k;
  {
    // s2 * 2^s2_frac = 95 n 2^s2_frac / (100 k), rounded half-up once.
    mpfr_t v;
    mpfr_init2(v, 160);
    mpfr_set_d(v, n, MPFR_RNDN);  // exact
    mpfr_mul_ui(v, v, 95, MPFR_RNDN);
    mpfr_div_ui(v, v, 100UL * static_cast<unsigned long>(k), MPFR_RNDN);
    mpfr_mul_2si(v, v, cfg.s2_frac, MPFR_RNDN);
    mpfr_add_d(v, v, 0.5, MPFR_RNDN);
    m.s2 = mpfr_get_si(v, MPFR_RNDD);
    mpfr_clear(v);
  }
  if (cfg.normalise) {
    const double c = normalise ? coef(n, k) : 1.0;
    const fx::Format f = cfg.coef_fmt();
    if (!(c < std::ldexp(1.0, cfg.coef_int)))
      throw DomainError("coef(n, k)", c, "< 2^coef_int = " + format_double(std::ldexp(1.0, cfg.coef_int)));
    m.coef = fx::from_double(c, f, fx::Rounding::half_up, fx::Overflow::saturate);
  }
  return m;
}

}  // namespace lobefx
