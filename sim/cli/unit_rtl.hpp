#pragma once
// The unit a command works on (a scene's plan, the built-in scene's, or a
// named configuration) and its RTL directory: shared by emit-rtl and synth.
#include <optional>
#include <string>

#include "rtl_emit.hpp"
#include "scene.hpp"
#include "timing_model.hpp"
#include "unit_config.hpp"

namespace CLI {
class App;
}

namespace lobefx::cli {

struct ChosenUnit {
  std::string name;            // "scene" or the configuration's name
  UnitConfig cfg;
  std::size_t materials = 0;   // the unit's material count
  std::optional<Scene> scene;  // when the unit is a scene's plan
  std::string target;          // the target of the delay model (pipelining and estimates)
  std::optional<PipelinePlan> pipeline;  // cut to a clock (none: the natural depth)
  TimingEstimate timing;       // the delay and area model's estimate of the unit
};

// --clock-mhz F (pipeline the unit to F MHz) and --target T (whose delay model).
struct PipelineRequest {
  double clock_mhz = 0;  // 0: the scene's clock_mhz, if any
  std::string target;    // "": the scene's target (asic-osu018 by default)
};
void add_pipeline_flags(CLI::App* cmd, PipelineRequest& r, bool with_target = true);
// The flags over the scene's [unit] clock_mhz and target.
void apply_pipeline_flags(Scene& s, const PipelineRequest& r);

// scene and config as the commands take them (both empty: the built-in
// scene); std::invalid_argument when both are given.
ChosenUnit choose_unit(const std::string& scene, const std::string& config, const PipelineRequest& req = {});

// The unit's whole RTL in dir (emit_rtl_dir: package, tables, the sources
// hdl/lobefx.f lists, dir/lobefx.f).
RtlFiles write_rtl_dir(const ChosenUnit& u, const std::string& dir);

}  // namespace lobefx::cli
