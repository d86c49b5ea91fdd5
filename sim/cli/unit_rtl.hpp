#pragma once
// The unit a command works on (a scene's plan, the built-in scene's, or a
// named configuration) and its RTL directory: shared by emit-rtl and synth.
#include <optional>
#include <string>

#include "rtl_emit.hpp"
#include "scene.hpp"
#include "unit_config.hpp"

namespace lobefx::cli {

struct ChosenUnit {
  std::string name;            // "scene" or the configuration's name
  UnitConfig cfg;
  std::size_t materials = 0;   // the unit's material count
  std::optional<Scene> scene;  // when the unit is a scene's plan
};

// scene and config as the commands take them (both empty: the built-in
// scene); std::invalid_argument when both are given.
ChosenUnit choose_unit(const std::string& scene, const std::string& config);

// The unit's whole RTL in dir (emit_rtl_dir: package, tables, the sources
// hdl/lobefx.f lists, dir/lobefx.f).
RtlFiles write_rtl_dir(const ChosenUnit& u, const std::string& dir);

}  // namespace lobefx::cli
