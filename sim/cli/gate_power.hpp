#pragma once
// The gate-level run and the power of a standard-cell mapping, as synth
// (--gate-level, --power) and run (a scene with an asic-* target) ask for
// them: the stimulus (the scene's frame, random vectors or a `lobefx vectors`
// folder), sim/synth/gate_sim.hpp on it, and sim/synth/power.hpp at the
// clock on the activity it measured.
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asic_flow.hpp"
#include "gate_sim.hpp"
#include "plan.hpp"
#include "power.hpp"
#include "scene.hpp"
#include "unit_model.hpp"

namespace CLI {
class App;
}

namespace lobefx::cli {

// How many of the frame's evaluations the gate-level run simulates by default.
inline constexpr std::uint64_t kFrameSampleDefault = 4096;
// --vectors N and --frame-sample N at most (a gate-level run is slow).
inline constexpr std::uint64_t kGateVectorsMax = 10'000'000;

struct GatePowerArgs {
  bool gate_level = false;  // the netlist against the model
  bool power = false;       // and its power from the run's activity
  std::uint64_t vectors = 0;  // > 0: that many random vectors (seed)
  std::uint64_t seed = 1;
  std::string vectors_dir;    // a `lobefx vectors` folder
  std::uint64_t frame_sample = kFrameSampleDefault;
  synth::GateSimOptions sim;  // simulator, programs; cache_dir "" = the build tree's vl_cache
  bool enabled() const { return gate_level || power; }
};
// --gate-level --power --vectors --seed --vectors-dir --frame-sample --gate-sim
// --iverilog --verilator (the checks of which apply are check_gate_power_flags').
void add_gate_power_flags(CLI::App* cmd, GatePowerArgs& a);
// std::invalid_argument for flags that contradict each other or need another:
// --vectors with --vectors-dir, either without --gate-level or --power, ...
void check_gate_power_flags(const CLI::App* cmd, const GatePowerArgs& a, bool has_scene);

struct Stimulus {
  std::string kind;  // frame | random | vectors
  std::vector<UnitInput> vectors;
};
// The scene's frame (its evaluations spread over it, frame_sample of them)
// unless --vectors or --vectors-dir says otherwise; without a scene, random
// vectors (frame_sample of them unless --vectors N).
Stimulus choose_stimulus(const UnitModel& model, const Scene* scene, const GatePowerArgs& a);
// The scene's frame as the unit sees it, `count` evaluations of it: the one
// place the frame's evaluation stream comes from (today the sphere frame,
// core/report/sphere_frame.hpp).
std::vector<UnitInput> scene_frame(const UnitModel& model, const Scene& scene, std::uint64_t count);

struct GatePower {
  std::string activity;
  synth::GateSimResult gate;
  std::optional<synth::PowerReport> power;
  nlohmann::ordered_json gate_json() const;
  nlohmann::ordered_json power_json() const;  // null without power
};
// The gate-level run on the stimulus (with activity when a.power) and, with
// a.power, the power at clock_mhz (> 0). A mismatch is not thrown:
// GatePower::gate says so.
// The text synth prints: the run's counts and speed, the power table.
void print_gate_power(const GatePower& g, std::ostream& o);
GatePower run_gate_power(const UnitModel& model, const Scene* scene, const Stimulus& stimulus, int cycles_per_result,
                         const synth::AsicReport& mapped, const GatePowerArgs& a, double clock_mhz,
                         const synth::AsicOptions& asic);
// run's synth step on a standard-cell target: the plan's unit on its scene's
// frame (kFrameSampleDefault evaluations, the default simulator), the power
// at the requested clock or fmax, whichever is lower.
GatePower scene_power(const Plan& plan, const synth::AsicReport& mapped);
// The programs the gate-level run and the power need (before a long synthesis).
void check_gate_power_tools(const GatePowerArgs& a, const synth::AsicOptions& asic, const std::string& liberty);

}  // namespace lobefx::cli
