// The kind "fmod": the paper's angle-based F(a) = cos(sqrt(a n / k) x)^k,
// its R table (the angle), C table (cos) and power chain.
#include <cmath>

#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_kind.hpp"

namespace lobefx {
namespace {

class Fmod final : public UnitKind {
 public:
  void validate(const UnitConfig& c) const override {
    if (!(kModA * c.n_max < std::ldexp(1.0, c.s2_int)))
      throw DomainError("n_max", c.n_max, "0.95 n_max < 2^s2_int (s2 must fit its format)");
  }
  const char* lacks_cut(Cut) const override { return nullptr; }
  void validate_pipeline(const UnitConfig&) const override {}
  void check_material(const UnitConfig& cfg, double n, int k, double scale) const override {
    check_n(n);
    check_k(k, n);
    check_a(scale);
    if (k > cfg.k_max) throw DomainError("k", k, "k <= k_max = " + std::to_string(cfg.k_max));
    const std::string a = format_double(scale);
    if (!(n * scale >= k))
      throw DomainError("n", n, "n >= k / a = " + format_double(k / scale) + " (s2 = a n / k >= 1, a = " + a + ")");
    if (!(n <= cfg.n_max)) throw DomainError("n", n, "n <= n_max = " + format_double(cfg.n_max));
    if (!(scale * n / k < std::ldexp(1.0, cfg.s2_int)))
      throw DomainError("scale", scale, "a n / k < 2^s2_int = " + format_double(std::ldexp(1.0, cfg.s2_int)) +
                                            " (s2 must fit its format; n = " + format_double(n) + ")");
  }
  std::int64_t s2_code(const UnitConfig& cfg, double n, int k, double scale) const override {
    return detail::scaled_s2(n, k, cfg.s2_frac, scale);
  }
  void per_pixel_consts(const UnitConfig& cfg, bool normalise, MaterialConsts& m) const override {
    m.s2_slope = detail::scaled_s2(1, m.k, cfg.s2_slope_fmt().frac, m.scale);
    if (!cfg.normalise) return;
    LinearCoefFit f{0.0, 1.0, 0.0, m.n_lo};  // normalise = false: coef = 0 n + 1
    if (normalise) f = fit_coef_linear(m.k, m.n_lo, m.n, m.scale);
    const double top = f.slope * m.n + f.offset;
    if (!(f.slope >= 0 && f.slope < 1)) throw DomainError("coef slope", f.slope, "0 <= slope < 1");
    if (!(top < std::ldexp(1.0, cfg.coef_int) && std::abs(f.offset) < std::ldexp(1.0, cfg.coef_int)))
      throw DomainError("coef(n, k)", top, "< 2^coef_int = " + format_double(std::ldexp(1.0, cfg.coef_int)));
    m.coef_slope = fx::from_double(f.slope, cfg.coef_slope_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
    m.coef_offset = fx::from_double(f.offset, cfg.coef_offset_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
    m.fit_max_rel = f.max_rel;
  }
  Table r_table(const UnitConfig& cfg) const override { return angle_r_table(cfg); }
  Table c_table(const UnitConfig& cfg) const override { return cos_c_table(cfg); }
  std::int64_t w_cut(const UnitConfig& cfg) const override { return quarter_pi_squared_code(cfg.w_frac); }
};

}  // namespace

const UnitKind& kind_fmod() {
  static const Fmod k;
  return k;
}

}  // namespace lobefx
