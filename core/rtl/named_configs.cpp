#include "named_configs.hpp"

#include <cmath>

#include "domain.hpp"
#include "normalisation.hpp"

namespace lobefx {

namespace {

// n with coef(n, 1) = 2^coef_int - 2^-(coef_frac + 1): its coef code is the
// largest one, so coef * y rounds past the out range at y = 1 when
// out_frac < coef_frac (the normalise stage saturates).
double saturating_n(const UnitConfig& c) {
  const double target = std::ldexp(1.0, c.coef_int) - std::ldexp(1.0, -(c.coef_frac + 1));
  double lo = 2, hi = c.n_max;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (coef(mid, 1) < target ? lo : hi) = mid;
  }
  return lo;
}

UnitConfig narrow_config() {
  UnitConfig c;
  c.input_bits = 4;
  c.mode = AngleMode::chord;
  c.q_frac = 8;  // q_full has 2F = 6 fraction bits: q = q_full << 2 (exact)
  c.r_addr_bits = 4;
  c.r_frac = 10;
  c.theta2_frac = 10;
  c.s2_int = 7;
  c.s2_frac = 6;
  c.w_frac = 10;
  c.c_addr_bits = 5;
  c.c_frac = 10;
  c.y_frac = 8;
  c.k_max = 3;
  c.normalise = true;
  c.coef_int = 4;
  c.coef_frac = 10;
  c.out_frac = 8;
  c.n_max = 120;
  c.materials = {{3, 1}, {40, 2}, {70, 3}};
  c.materials.push_back({saturating_n(c), 1});
  return c;
}

UnitConfig minimal_config() {
  UnitConfig c;
  c.input_bits = 16;
  c.mode = AngleMode::dot;
  c.q_frac = 24;
  c.r_addr_bits = 7;
  c.r_frac = 20;
  c.theta2_frac = 24;
  c.s2_int = 12;
  c.s2_frac = 16;
  c.w_frac = 24;
  c.c_addr_bits = 8;
  c.c_frac = 20;
  c.y_frac = 12;
  c.k_max = 2;
  c.normalise = false;
  c.n_max = 4000;
  c.materials = {{50, 1}, {3000, 2}};
  return c;
}

UnitConfig default_rtl_config() {
  UnitConfig c = default_config();
  c.materials.push_back({300, 4});  // so that every k in 1..k_max has a material
  return c;
}

}  // namespace

const std::vector<NamedConfig>& named_configs() {
  static const std::vector<NamedConfig> table = {
      {"default", "B = 24, chord, k_max 5, normalise on, materials with every k", &default_rtl_config},
      {"narrow", "B = 4, chord, k_max 3, normalise on: every input code can be swept", &narrow_config},
      {"minimal", "B = 16, dot mode, k_max 2, no normalise stage", &minimal_config},
  };
  return table;
}

const std::vector<std::string>& rtl_config_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& c : named_configs()) v.push_back(c.name);
    return v;
  }();
  return names;
}

UnitConfig rtl_config(const std::string& name) {
  for (const auto& c : named_configs())
    if (c.name == name) return c.make();
  std::string names;
  for (const auto& n : rtl_config_names()) names += (names.empty() ? "" : ", ") + n;
  throw DomainError("config", std::string_view(name), "one of " + names);
}

}  // namespace lobefx
