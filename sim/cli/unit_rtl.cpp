#include "unit_rtl.hpp"

#include <filesystem>
#include <stdexcept>

#include "plan.hpp"

#ifndef LOBEFX_HDL_DIR
#error "LOBEFX_HDL_DIR must name the hdl/ sources"
#endif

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
  const UnitModel model(u.cfg);
  const RtlFiles f = emit_rtl(model, u.name, dir);
  namespace fs = std::filesystem;
  for (const auto& e : fs::directory_iterator(LOBEFX_HDL_DIR))
    if (e.path().extension() == ".sv")
      fs::copy_file(e.path(), fs::path(dir) / e.path().filename(), fs::copy_options::overwrite_existing);
  return f;
}

}  // namespace lobefx::cli
