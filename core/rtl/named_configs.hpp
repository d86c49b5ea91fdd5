#pragma once
// The named configurations: units with fixed widths and materials that the
// tests, benchmarks and `lobefx cosim/synth/emit-rtl --config NAME` use.
// This table is the one list of them; everything else (the harnesses, the
// CTest cases, the CLI's help and errors) reads it.
//
//   default  default_config() (B = 24, chord, k_max 5, normalise on) plus the
//            material (300, 4), so that every k in 1..k_max is present.
//   narrow   B = 4, chord, k_max 3, normalise on, small widths: every input
//            code (2^24 vectors per material) can be swept; one material sits
//            just below 2^coef_int so that the normalise stage saturates.
//   minimal  B = 16, dot mode, k_max 2, no normalise stage.
#include <string>
#include <vector>

#include "unit_config.hpp"

namespace lobefx {

struct NamedConfig {
  std::string name;
  std::string purpose;  // one line, for help texts
  UnitConfig (*make)();
};

// In a fixed order: default, narrow, minimal.
const std::vector<NamedConfig>& named_configs();
// Their names, in the same order.
const std::vector<std::string>& rtl_config_names();
// The UnitConfig of a named configuration (DomainError for an unknown name).
UnitConfig rtl_config(const std::string& name);

}  // namespace lobefx
