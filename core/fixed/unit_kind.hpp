#pragma once
// The unit kinds' registry, fixed layer: a kind's name, the datapath its unit
// has (which stage computes what) and its own rules and tables. The model's
// kernels, the RTL package, the cost, area and delay models and the planner
// read a kind only through these (doc/architecture.md, "Adding a kind");
// the layers above add their parts of a kind in core/rtl/kind_rtl.hpp and
// core/plan/kind_plan.hpp, keyed by the same Lobe.
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline_config.hpp"

namespace lobefx {

// The kinds, one enumerator each; kKinds below holds a row for each, in
// this order.
enum class Lobe : std::uint8_t { fmod, blinn, lut };

// What a kind's unit computes where; every branch of the model, the RTL
// and the models of cost, area and delay is on one of these, not on a kind.
struct KindDatapath {
  // Stage 4 is the exp stage (2^-f table over w's fraction, a shift by its
  // integer part), its angle table L(q)/q: theta2 = L(q), w = n L(q).
  bool exp_stage = false;
  // Stage 2 reads y from the material's own table over q (its base in s2);
  // no stages 3 to 5.
  bool table_lobe = false;
  // The lobe is Blinn's cos^n (references cos^n, coef (n + 2) / (2 pi),
  // k = 1, no angle scale a).
  bool cos_power = false;
};

// A kind's row: its name (scene key unit.lobe, CLI --lobe, plan.json "lobe"),
// the datapath, what it computes in a few words, how its unit has cos^n
// (cos_power kinds: the reason their materials give no k), and the
// describe() line (empty: none).
struct KindRow {
  const char* name;
  KindDatapath datapath;
  const char* summary;
  const char* cos_n_note;
  const char* describe;
};

inline constexpr KindRow kKinds[] = {
    {"fmod", {}, "the paper's F(a)", "", ""},
    {"blinn", {.exp_stage = true, .table_lobe = false, .cos_power = true}, "exact cos^n",
     "the unit computes cos^n exactly",
     "lobe = blinn  (cos^n = 2^(-n L(q)): L(q)/q table, 2^-f table and shift, no power stage)"},
    {"lut", {.exp_stage = false, .table_lobe = true, .cos_power = true}, "cos^n from a table per material",
     "the unit's tables hold cos^n",
     "lobe = lut  (cos^n from a table over q per material, interpolated; no stages 3 to 5)"},
};
inline constexpr int kKindCount = static_cast<int>(sizeof kKinds / sizeof kKinds[0]);

constexpr const KindRow& kind_row(Lobe l) { return kKinds[static_cast<int>(l)]; }
constexpr const KindDatapath& datapath_of(Lobe l) { return kind_row(l).datapath; }

const char* name(Lobe l);
// The kind named s; DomainError("lobe", s, kind_names()) else.
Lobe parse_lobe(const std::string& s);
std::vector<Lobe> all_kinds();
// "fmod, blinn or lut" (quote: each name in double quotes), but for except.
std::string kind_names(bool quote = false);
std::string kind_names(bool quote, Lobe except);

struct UnitConfig;
struct MaterialConsts;
struct Table;

// A kind's own rules and tables (kind_fmod.cpp, kind_blinn.cpp, kind_lut.cpp).
class UnitKind {
 public:
  virtual ~UnitKind() = default;
  // The kind's field rules (UnitConfig::validate calls it between the
  // common ranges).
  virtual void validate(const UnitConfig& cfg) const = 0;
  // Why a register cut c cannot be taken in the kind's unit (its stage is
  // not there), or nullptr.
  virtual const char* lacks_cut(Cut c) const = 0;
  // The kind's rules on the stages' output registers.
  virtual void validate_pipeline(const UnitConfig& cfg) const = 0;
  // n, k and a against the configuration (check_material in unit_config.hpp).
  virtual void check_material(const UnitConfig& cfg, double n, int k, double scale) const = 0;
  // A fixed material's s2 code and its coef's value before the rounding.
  virtual std::int64_t s2_code(const UnitConfig& cfg, double n, int k, double scale) const = 0;
  // A per-pixel material's slopes and offset (m holds n, n_lo, k, scale).
  virtual void per_pixel_consts(const UnitConfig& cfg, bool normalise, MaterialConsts& m) const = 0;
  // The stage 2 and stage 4 tables, and w's cut code.
  virtual Table r_table(const UnitConfig& cfg) const = 0;
  virtual Table c_table(const UnitConfig& cfg) const = 0;
  virtual std::int64_t w_cut(const UnitConfig& cfg) const = 0;
};

// Each kind's descriptor (kind_<name>.cpp), one per Lobe in its order.
const UnitKind& kind_fmod();
const UnitKind& kind_blinn();
const UnitKind& kind_lut();
inline const UnitKind& unit_kind(Lobe l) {
  using Get = const UnitKind& (*)();
  static constexpr Get kinds[] = {&kind_fmod, &kind_blinn, &kind_lut};
  static_assert(sizeof kinds / sizeof kinds[0] == kKindCount, "a descriptor for every kind");
  return kinds[static_cast<int>(l)]();
}

namespace detail {
// a n 2^frac / k rounded half-up once (MPFR; a = 0.95 as the exact 95/100).
std::int64_t scaled_s2(double n, int k, int frac, double a);
}  // namespace detail

}  // namespace lobefx
