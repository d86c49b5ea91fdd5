// The planner's part of each kind: the stage list a plan reports (which
// stages the kind's unit keeps, and why), one function per kind.
#include "kind_plan.hpp"

#include <algorithm>
#include <cstdio>

namespace lobefx {
namespace {

std::string per_pixel_names(const std::vector<PlannedMaterial>& ms) {
  std::string s;
  for (const auto& m : ms)
    if (m.per_pixel) {
      char b[160];
      std::snprintf(b, sizeof b, "%s%s in [%g, %g], fit error %.3g %%", s.empty() ? "" : "; ",
                    m.name.c_str(), m.n_lo, m.n, 100 * m.fit_max_rel);
      s += b;
    }
  return s;
}

bool one(const StageContext& c) { return c.plan.materials.size() == 1; }

std::vector<StageDecision> fmod_stages(const StageContext& c) {
  return {
      {c.mode == AngleMode::chord ? "chord |N-H|^2" : "dot 2-2N.H", true, "always"},
      {"angle q*R(q)", true, "always"},
      {"scale s2*theta2", true, "always"},
      {"cos C(w)", true, "always"},
      {"power c^k", c.k_max > 1,
       c.k_max > 1 ? "k up to " + std::to_string(c.k_max) + ": " + std::to_string(c.k_max - 1) +
                       " multiplier(s)"
                 : "every material has k = 1: no multiplier"},
      {"normalise coef*y", c.any_normalise,
       !c.any_normalise ? "no material asks for energy conservation"
       : std::all_of(c.plan.materials.begin(), c.plan.materials.end(),
                     [](const PlannedMaterial& m) { return m.normalise; })
           ? "every material asks for energy conservation"
           : "some materials ask for energy conservation; the others pass through it "
             "with coef = 1 (exact)"},
      {"per-pixel s2, coef from n", c.n_pp_max > 0,
       c.n_pp_max > 0 ? "n arrives with each pixel (" + per_pixel_names(c.plan.materials) +
                          "): s2 = n * a/k and coef = c n + d (minimax line) in stage 1, " +
                          (c.any_normalise ? "2 multipliers" : "1 multiplier") + ", no extra cycle"
                    : "every n is fixed: s2 and coef come from the material table"},
      {"material table", !one(c),
       one(c) ? "one material: its k, s2, coef are constants" : std::to_string(c.plan.materials.size()) +
                                                                 " materials"},
  };
}

std::vector<StageDecision> blinn_stages(const StageContext& c) {
  return {
      {c.mode == AngleMode::chord ? "chord |N-H|^2" : "dot 2-2N.H", true, "always"},
      {"angle L = q*(L(q)/q)", true, "lobe = blinn: L(q) = -log2(1 - q/2), cos^n = 2^(-n L)"},
      {"scale w = n*L", true, "always; w >= output_bits + 2 means 0"},
      {"exp 2^-w", true, "a table of 2^-f over w's fraction and a right shift by its integer part"},
      {"power c^k", false, "lobe = blinn: cos^n needs no power stage"},
      {"normalise coef*y", c.any_normalise,
       !c.any_normalise ? "no material asks for energy conservation"
                      : "coef = (n+2)/(2 pi), the paper's 1/(2 pi Int) with cos^n in Int"},
      {"per-pixel s2, coef from n", c.n_pp_max > 0,
       c.n_pp_max > 0 ? "n arrives with each pixel: s2 = n (its slope exactly 1) and coef = n/(2 pi) + 1/pi "
                      "(exact line) in stage 1, " + std::string(c.any_normalise ? "2 multipliers" : "1 multiplier") +
                          ", no extra cycle"
                    : "every n is fixed: s2 = n and coef come from the material table"},
      {"material table", !one(c),
       one(c) ? "one material: its s2 = n and coef are constants" : std::to_string(c.plan.materials.size()) + " materials"},
  };
}

std::vector<StageDecision> lut_stages(const StageContext& c) {
  return {
      {c.mode == AngleMode::chord ? "chord |N-H|^2" : "dot 2-2N.H", true, "always"},
      {"lut cos^n from its table", true,
       "lobe = lut: one table of cos^n = (1 - q/2)^n per material over q, interpolated (" +
           std::to_string(c.plan.materials.size() * ((std::size_t{1} << c.plan.cfg.r_addr_bits) + 1)) + " entries)"},
      {"scale, cos, power", false, "lobe = lut: the table holds cos^n itself"},
      {"normalise coef*y", c.any_normalise,
       !c.any_normalise ? "no material asks for energy conservation"
                      : "coef = (n+2)/(2 pi), the paper's 1/(2 pi Int) with cos^n in Int"},
      {"material table", true, "each material's table base and coef"},
  };
}

}  // namespace

std::vector<StageDecision> kind_stages(Lobe l, const StageContext& c) {
  // One entry per Lobe, in its order (unit_kind.hpp).
  using Stages = std::vector<StageDecision> (*)(const StageContext&);
  static constexpr Stages stages[] = {&fmod_stages, &blinn_stages, &lut_stages};
  static_assert(sizeof stages / sizeof stages[0] == kKindCount, "a stage list for every kind");
  return stages[static_cast<int>(l)](c);
}

}  // namespace lobefx
