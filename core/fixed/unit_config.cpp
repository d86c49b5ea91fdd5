#include "unit_config.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx {

static_assert(MaterialSpec{}.scale == kModA && MaterialConsts{}.scale == kModA,
              "a material's default scale is the paper's");

const char* name(AngleMode m) { return m == AngleMode::chord ? "chord" : "dot"; }

AngleMode parse_angle_mode(const std::string& s) {
  if (s == "chord") return AngleMode::chord;
  if (s == "dot") return AngleMode::dot;
  throw DomainError("mode", std::string_view(s), "chord or dot");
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
  kind().validate(*this);
  need(w_frac >= 8 && w_frac <= 60, "w_frac", w_frac, "8..60");
  const int wr_int = exp_stage() ? s2_int + l_int_bits() : s2_int + 2;
  need(wr_int + w_frac <= 62, "w_frac", w_frac,
       std::string(exp_stage() ? "s2_int + l_int_bits" : "s2_int + 2") + " + w_frac <= 62 (w_r width)");
  if (exp_stage())
    need(c_addr_bits >= 3 && c_addr_bits <= 16 && c_addr_bits <= w_frac, "c_addr_bits", c_addr_bits,
         "3..16 and <= w_frac (lobe = " + std::string(name(lobe)) + ": the 2^-f table over w's fraction)");
  else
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
  if (per_pixel_n)
    need(n_int_bits >= 1 && n_frac_bits >= 0 && n_int_bits + n_frac_bits <= 24, "n_int_bits", n_int_bits,
         "n_int_bits >= 1, n_frac_bits >= 0, n_int_bits + n_frac_bits <= 24");
  validate_pipeline();
  for (const auto& m : materials) {
    if (table_lobe())
      need(!m.per_pixel, "per_pixel", 1, "off for lobe = " + std::string(name(lobe)) + " (one table per fixed n)");
    check_material(*this, m.n, m.k, m.scale);
    if (m.per_pixel) {
      need(per_pixel_n, "per_pixel", 1, "per_pixel_n on for a per-pixel material");
      check_material(*this, m.n_lo, m.k, m.scale);
    }
  }
}

int UnitConfig::sliced_width(Mul m) const {
  switch (m) {
    case Mul::q_square: return mode == AngleMode::chord ? input_bits + 1 : input_bits;
    case Mul::q_per_pixel: return per_pixel_n ? n_fmt().width : 0;
    case Mul::angle_interp: return q_frac + 1 - r_range_bits - r_addr_bits;
    // lut: stage 2 is the table read and its interpolation alone.
    case Mul::angle_product: return table_lobe() ? 0 : r_fmt().width;
    case Mul::scale: return table_lobe() ? 0 : theta2_fmt().width;
    // Blinn: the exp stage's 2^-f interpolation, f_c of w's fraction.
    case Mul::cos_interp: return table_lobe() ? 0 : w_frac + (exp_stage() ? 0 : 2) - c_addr_bits;
    case Mul::power: return k_max >= 2 && !exp_stage() && !table_lobe() ? c_fmt().width : 0;
    case Mul::norm: return normalise ? y_fmt().width : 0;
  }
  return 0;
}

void UnitConfig::validate_pipeline() const {
  const PipelineConfig& p = pipeline;
  for (int i = 0; i < kCuts; ++i) {
    const Cut c = static_cast<Cut>(i);
    const std::string field = std::string("pipeline.cut.") + cut_info(c).name;
    const int v = static_cast<int>(p.cut[i]);
    need(v >= 0 && v <= 2, field.c_str(), v, "0 (none), 1 (a register) or 2 (a skid buffer)");
    if ((c == Cut::power_partial || c == Cut::power_sum) && k_max < 2)
      need(v == 0, field.c_str(), v, "0: with k_max = 1 the power stage has no multiplier");
    if ((c == Cut::norm_y || c == Cut::norm_partial || c == Cut::norm_sum) && !normalise)
      need(v == 0, field.c_str(), v, "0: the unit has no normalise stage");
    if (const char* why = kind().lacks_cut(c)) need(v == 0, field.c_str(), v, why);
  }
  kind().validate_pipeline(*this);
  for (int i = 0; i < kPipeStages; ++i) {
    const std::string field = std::string("pipeline.out.") + stage_info(static_cast<PipeStage>(i)).name;
    const int v = static_cast<int>(p.out[i]);
    need(v == 1 || v == 2, field.c_str(), v, "1 (a register) or 2 (a skid buffer)");
  }
  for (int i = 0; i < kMuls; ++i) {
    const Mul m = static_cast<Mul>(i);
    const std::string field = std::string("pipeline.slices.") + mul_info(m).name;
    const int w = sliced_width(m);
    const int v = p.slices[i];
    if (w == 0)
      need(v == 1, field.c_str(), v, "1: the unit has no such multiplier");
    else
      need(valid_slices(w, v), field.c_str(), v,
           "1.." + std::to_string(w) + " (the bits of " + mul_info(m).sliced + "), leaving the top slice of " +
               "ceil(" + std::to_string(w) + " / slices) bits each at least one bit");
    const std::string gfield = std::string("pipeline.groups.") + mul_info(m).name;
    const int g = p.groups[i];
    need(valid_groups(std::max(v, 1), g), gfield.c_str(), g,
         "1.." + std::to_string(std::max(v, 1)) + " (the multiplier's slices), leaving the top group of " +
             "ceil(slices / groups) slices each at least one slice");
  }
}

std::string UnitConfig::describe() const {
  std::ostringstream o;
  if (*kind_row(lobe).describe) o << kind_row(lobe).describe << "\n";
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
  if (!pipeline.natural()) {
    o << "pipeline =";
    const char* sep = " ";
    for (int i = 0; i < kCuts; ++i)
      if (pipeline.cut[i] != Reg::none) {
        o << sep << cut_info(static_cast<Cut>(i)).name << (pipeline.cut[i] == Reg::skid ? " (skid)" : "");
        sep = ", ";
      }
    for (int i = 0; i < kPipeStages; ++i)
      if (pipeline.out[i] == Reg::skid) o << sep << stage_info(static_cast<PipeStage>(i)).name << ".out (skid)", sep = ", ";
    for (int i = 0; i < kMuls; ++i)
      if (pipeline.slices[i] > 1) {
        o << sep << mul_info(static_cast<Mul>(i)).name << " in " << pipeline.slices[i] << " slices", sep = ", ";
        if (pipeline.groups[i] > 1) o << " summed in " << pipeline.groups[i] << " groups";
      }
    o << "\n";
  }
  if (per_pixel_n)
    o << "per_pixel_n = on  (n input " << n_fmt().str() << "; s2_slope " << s2_slope_fmt().str()
      << ", coef_slope " << coef_slope_fmt().str() << ", coef_offset " << coef_offset_fmt().str() << ")\n";
  for (const auto& m : materials) {
    if (m.per_pixel)
      o << "  n = per pixel in [" << format_double(m.n_lo) << ", " << format_double(m.n) << "], k = " << m.k;
    else
      o << "  n = " << format_double(m.n) << ", k = " << m.k;
    if (m.scale != kModA) o << ", a = " << format_double(m.scale);
    o << "\n";
  }
  return o.str();
}

UnitConfig default_config() {
  UnitConfig c;
  c.materials = {{20, 1}, {100, 2}, {1000, 3}, {10000, 5}};
  return c;
}

void check_material(const UnitConfig& cfg, double n, int k, double scale) {
  cfg.kind().check_material(cfg, n, k, scale);
}

namespace detail {

// MPFR: exact up to the rounding; the paper's a = 0.95 as the exact 95/100,
// not as the double nearest it.
std::int64_t scaled_s2(double n, int k, int frac, double a) {
  mpfr_t v;
  mpfr_init2(v, 160);
  mpfr_set_d(v, n, MPFR_RNDN);  // exact
  if (a == kModA) {
    mpfr_mul_ui(v, v, 95, MPFR_RNDN);
    mpfr_div_ui(v, v, 100UL * static_cast<unsigned long>(k), MPFR_RNDN);
  } else {
    mpfr_mul_d(v, v, a, MPFR_RNDN);  // exact: 53 x 53 bits in 160
    mpfr_div_ui(v, v, static_cast<unsigned long>(k), MPFR_RNDN);
  }
  mpfr_mul_2si(v, v, frac, MPFR_RNDN);
  mpfr_add_d(v, v, 0.5, MPFR_RNDN);
  const std::int64_t r = mpfr_get_si(v, MPFR_RNDD);
  mpfr_clear(v);
  return r;
}

}  // namespace

double blinn_coef(double n) {
  mpfr_t v, pi;
  mpfr_inits2(160, v, pi, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_d(v, n, MPFR_RNDN);
  mpfr_add_ui(v, v, 2, MPFR_RNDN);
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_mul_2ui(pi, pi, 1, MPFR_RNDN);
  mpfr_div(v, v, pi, MPFR_RNDN);
  const double r = mpfr_get_d(v, MPFR_RNDN);
  mpfr_clears(v, pi, static_cast<mpfr_ptr>(nullptr));
  return r;
}

int UnitConfig::material_word_bits() const {
  int w = k_bits() + s2_fmt().width + coef_fmt().width;
  if (per_pixel_n)
    w += 1 + s2_slope_fmt().width + coef_slope_fmt().width + coef_offset_fmt().width;
  return w;
}

MaterialConsts quantize_material(const UnitConfig& cfg, const MaterialSpec& spec) {
  if (!spec.per_pixel) return quantize_material(cfg, spec.n, spec.k, spec.normalise, spec.scale);
  if (cfg.table_lobe())
    throw DomainError("per_pixel", 1, "off for lobe = " + std::string(name(cfg.lobe)) + " (one table per fixed n)");
  if (!cfg.per_pixel_n)
    throw DomainError("per_pixel", 1, "a unit with per_pixel_n (an n input) for a per-pixel material");
  check_material(cfg, spec.n_lo, spec.k, spec.scale);
  check_material(cfg, spec.n, spec.k, spec.scale);
  if (!(spec.n_lo < spec.n)) throw DomainError("n_lo", spec.n_lo, "< n = " + format_double(spec.n));
  const double n_top = std::ldexp(static_cast<double>(cfg.n_fmt().max_raw()), -cfg.n_frac_bits);
  if (!(spec.n <= n_top))
    throw DomainError("n", spec.n, "<= " + format_double(n_top) + " (the n input, " + cfg.n_fmt().str() + ")");
  MaterialConsts m;
  m.n = spec.n;
  m.n_lo = spec.n_lo;
  m.k = spec.k;
  m.per_pixel = true;
  m.scale = spec.scale;
  cfg.kind().per_pixel_consts(cfg, spec.normalise, m);
  return m;
}

MaterialConsts quantize_material(const UnitConfig& cfg, double n, int k, bool normalise, double scale) {
  check_material(cfg, n, k, scale);
  MaterialConsts m;
  m.n = n;
  m.k = k;
  m.scale = scale;
  m.s2 = cfg.kind().s2_code(cfg, n, k, scale);
  if (cfg.normalise) {
    const double c = normalise ? (cfg.cos_power() ? blinn_coef(n) : coef(n, k, scale)) : 1.0;
    const fx::Format f = cfg.coef_fmt();
    if (!(c < std::ldexp(1.0, cfg.coef_int)))
      throw DomainError("coef(n, k)", c, "< 2^coef_int = " + format_double(std::ldexp(1.0, cfg.coef_int)));
    m.coef = fx::from_double(c, f, fx::Rounding::half_up, fx::Overflow::saturate);
  }
  return m;
}

}  // namespace lobefx
