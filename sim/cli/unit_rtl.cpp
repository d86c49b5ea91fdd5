#include "unit_rtl.hpp"

#include <stdexcept>

#include "flag_checks.hpp"
#include "plan.hpp"

namespace lobefx::cli {

void add_pipeline_flags(CLI::App* cmd, PipelineRequest& r, bool with_target) {
  add_real(cmd, "--clock-mhz", r.clock_mhz,
           "pipeline the unit to this clock (MHz) with the target's delay model", SceneLimits::kClockMhzMin,
           SceneLimits::kClockMhzMax);
  if (with_target)
    add_choice(cmd, "--target", r.target, "the target whose delay and area model the plan uses (default asic-osu018)",
               std::vector<std::string>(std::begin(SceneLimits::kTargets), std::end(SceneLimits::kTargets)));
}

void apply_pipeline_flags(Scene& s, const PipelineRequest& r) {
  if (r.clock_mhz > 0) s.clock_mhz = r.clock_mhz;
  if (!r.target.empty()) s.target = r.target, s.target_given = true;
}

ChosenUnit choose_unit(const std::string& scene, const std::string& config, const PipelineRequest& req) {
  if (!scene.empty() && !config.empty()) throw std::invalid_argument("give a scene or --config, not both");
  ChosenUnit u;
  if (config.empty()) {
    u.name = "scene";
    u.scene = scene.empty() ? default_scene() : load_scene(scene);
    apply_pipeline_flags(*u.scene, req);
    const Plan p = derive_plan(*u.scene);
    u.cfg = p.cfg;
    u.materials = p.materials.size();
    u.target = u.scene->target;
    u.pipeline = p.pipeline;
    u.timing = p.timing;
  } else {
    u.name = config;
    u.cfg = rtl_config(config);
    u.materials = u.cfg.materials.size();
    u.target = req.target.empty() ? "asic-osu018" : req.target;
    const TargetModel& tm = target_model(u.target);
    if (req.clock_mhz > 0) {
      u.pipeline = plan_pipeline(u.cfg, u.materials, tm, req.clock_mhz);
      u.cfg.pipeline = u.pipeline->pipeline;
    }
    u.timing = estimate_timing(u.cfg, u.materials, tm);
  }
  return u;
}

RtlFiles write_rtl_dir(const ChosenUnit& u, const std::string& dir) {
  return emit_rtl_dir(UnitModel(u.cfg), u.name, dir, hdl_dir());
}

}  // namespace lobefx::cli
