#include "unit_rtl.hpp"

#include <stdexcept>

#include "plan.hpp"

namespace lobefx::cli {

ChosenUnit choose_unit(const std::string& scene, const std::string& config) {
  if (!scene.empty() && !config.empty()) throw std::invalid_argument("give a scene or --config, not both");
  ChosenUnit u;
  if (config.empty()) {
    u.name = "scene";
    u.scene = scene.empty() ? default_scene() : load_scene(scene);
    const Plan p = derive_plan(*u.scene);
    u.cfg = p.cfg;
    u.materials = p.materials.size();
  } else {
    u.name = config;
    u.cfg = rtl_config(config);
    u.materials = u.cfg.materials.size();
  }
  return u;
}

RtlFiles write_rtl_dir(const ChosenUnit& u, const std::string& dir) {
  return emit_rtl_dir(UnitModel(u.cfg), u.name, dir, hdl_dir());
}

}  // namespace lobefx::cli
