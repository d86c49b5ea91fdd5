// The kind "lut": the table peer as a unit, cos^n read from one table over q
// per material and interpolated (stage 2 only, no stages 3 to 5).
#include <string>

#include "domain.hpp"
#include "models.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_kind.hpp"

namespace lobefx {
namespace {

void need(bool ok, const char* field, double value, const std::string& allowed) {
  if (!ok) throw DomainError(field, value, allowed);
}

class Lut final : public UnitKind {
 public:
  void validate(const UnitConfig& c) const override {
    need(c.k_max == 1, "k_max", c.k_max, "1 for lobe = lut (no power stage)");
    need(c.r_frac >= c.y_frac && c.r_frac <= 40, "r_frac", c.r_frac,
         "y_frac..40 for lobe = lut (table entries u(r_frac+1).r_frac, rounded to y)");
    need(!c.per_pixel_n, "per_pixel_n", 1, "off for lobe = lut (one table per fixed n)");
  }
  // Stage 2 is the angle stage's table read and interpolation.
  const char* lacks_cut(Cut c) const override {
    const PipeStage s = cut_info(c).stage;
    if (c == Cut::angle_partial || c == Cut::angle_sum || c == Cut::angle_product || s == PipeStage::scale ||
        s == PipeStage::cos || s == PipeStage::power)
      return "0: lobe = lut has no q * r product, scale, cos or power stage";
    return nullptr;
  }
  void validate_pipeline(const UnitConfig& c) const override {
    const PipelineConfig& p = c.pipeline;
    for (PipeStage s : {PipeStage::scale, PipeStage::cos, PipeStage::power})
      need(p.at(s) == Reg::reg, (std::string("pipeline.out.") + stage_info(s).name).c_str(),
           static_cast<int>(p.at(s)), "1: lobe = lut has no scale, cos or power stage");
  }
  void check_material(const UnitConfig& cfg, double n, int k, double) const override {
    check_n(n);
    if (k != 1) throw DomainError("k", k, "1 for lobe = lut (its table holds cos^n, no power k)");
    if (!(n >= kBlinnNMin)) throw DomainError("n", n, "n >= 2 for lobe = lut");
    if (!(n <= cfg.n_max)) throw DomainError("n", n, "n <= n_max = " + format_double(cfg.n_max));
  }
  // s2 carries the material's table base, set as UnitModel adds it.
  std::int64_t s2_code(const UnitConfig&, double, int, double) const override { return 0; }
  void per_pixel_consts(const UnitConfig&, bool, MaterialConsts&) const override {
    throw DomainError("per_pixel", 1, "off for lobe = lut (one table per fixed n)");
  }
  Table r_table(const UnitConfig& cfg) const override { return lut_r_table(cfg); }
  Table c_table(const UnitConfig& cfg) const override { return unused_c_table(cfg); }
  std::int64_t w_cut(const UnitConfig& cfg) const override { return quarter_pi_squared_code(cfg.w_frac); }
};

}  // namespace

const UnitKind& kind_lut() {
  static const Lut k;
  return k;
}

}  // namespace lobefx
