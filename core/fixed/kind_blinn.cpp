// The kind "blinn": exact Blinn cos^n = 2^(-n L(q)), L(q) = -log2(1 - q/2):
// the L(q)/q table in stage 2, the exp stage (2^-f table, a shift) in stage
// 4, no power stage.
#include <cmath>

#include "domain.hpp"
#include "fixed_point.hpp"
#include "models.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_kind.hpp"

namespace lobefx {
namespace {

void need(bool ok, const char* field, double value, const char* allowed) {
  if (!ok) throw DomainError(field, value, allowed);
}

class Blinn final : public UnitKind {
 public:
  void validate(const UnitConfig& c) const override {
    need(c.n_max < std::ldexp(1.0, c.s2_int), "n_max", c.n_max, "n_max < 2^s2_int (s2 = n must fit its format)");
    need(c.k_max == 1, "k_max", c.k_max, "1 for lobe = blinn (no power stage)");
    need(c.r_frac <= 58, "r_frac", c.r_frac, "8..58 for lobe = blinn (L/q entries u(r_frac+3))");
  }
  const char* lacks_cut(Cut) const override { return nullptr; }
  void validate_pipeline(const UnitConfig& c) const override {
    need(c.pipeline.at(PipeStage::power) == Reg::reg, "pipeline.out.power",
         static_cast<int>(c.pipeline.at(PipeStage::power)), "1: lobe = blinn has no power stage");
  }
  void check_material(const UnitConfig& cfg, double n, int k, double) const override {
    check_n(n);
    if (k != 1) throw DomainError("k", k, "1 for lobe = blinn (cos^n has no power k)");
    if (!(n >= kBlinnNMin)) throw DomainError("n", n, "n >= 2 for lobe = blinn");
    if (!(n <= cfg.n_max)) throw DomainError("n", n, "n <= n_max = " + format_double(cfg.n_max));
    if (!(n < std::ldexp(1.0, cfg.s2_int)))
      throw DomainError("n", n, "n < 2^s2_int = " + format_double(std::ldexp(1.0, cfg.s2_int)) +
                                    " (s2 = n must fit its format)");
  }
  std::int64_t s2_code(const UnitConfig& cfg, double n, int, double) const override {
    return detail::scaled_s2(n, 1, cfg.s2_frac, 1.0);
  }
  // s2 = n exactly; coef = n / (2 pi) + 1 / pi is a line: no fit error but its rounding.
  void per_pixel_consts(const UnitConfig& cfg, bool normalise, MaterialConsts& m) const override {
    m.s2_slope = std::int64_t{1} << cfg.s2_slope_fmt().frac;
    if (!cfg.normalise) return;
    const double slope = normalise ? blinn_coef(-1) : 0.0;
    const double offset = normalise ? blinn_coef(0) : 1.0;
    if (!(blinn_coef(m.n) < std::ldexp(1.0, cfg.coef_int)))
      throw DomainError("coef(n)", blinn_coef(m.n), "< 2^coef_int = " + format_double(std::ldexp(1.0, cfg.coef_int)));
    m.coef_slope = fx::from_double(slope, cfg.coef_slope_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
    m.coef_offset = fx::from_double(offset, cfg.coef_offset_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
  }
  Table r_table(const UnitConfig& cfg) const override { return lq_r_table(cfg); }
  Table c_table(const UnitConfig& cfg) const override { return exp_c_table(cfg); }
  // 2^-w rounds to 0 past (y_frac + 2) 2^w_frac.
  std::int64_t w_cut(const UnitConfig& cfg) const override {
    return static_cast<std::int64_t>(cfg.y_frac + 2) << cfg.w_frac;
  }
};

}  // namespace

const UnitKind& kind_blinn() {
  static const Blinn k;
  return k;
}

}  // namespace lobefx
