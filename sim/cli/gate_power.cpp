#include "gate_power.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "cosim.hpp"
#include "flag_checks.hpp"
#include "random_vectors.hpp"
#include "runtime_verilate.hpp"
#include "sphere_frame.hpp"
#include "vectors_dir.hpp"

namespace lobefx::cli {

using nlohmann::ordered_json;

void add_gate_power_flags(CLI::App* cmd, GatePowerArgs& a) {
  cmd->add_flag("--gate-level", a.gate_level,
                "asic targets: simulate the mapped netlist on the library's cells and compare it with the model, "
                "bit for bit (driven by the scene's frame, --vectors N or --vectors-dir DIR)");
  cmd->add_flag("--power", a.power,
                "asic targets: the gate-level run's switching activity through OpenSTA's power model at the clock: "
                "internal, switching, leakage, per stage; energy per evaluation and per frame");
  add_whole(cmd, "--vectors", a.vectors, "gate-level: this many random vectors instead of the scene's frame",
            std::uint64_t{1}, kGateVectorsMax);
  add_seed(cmd, "--vectors-seed", a.seed, "gate-level: the seed of --vectors (vector i from seed and i, as in cosim)")
      ->capture_default_str();
  add_path(cmd, "--vectors-dir", a.vectors_dir, "gate-level: the vectors of a `lobefx vectors` folder instead",
           "a folder");
  add_whole(cmd, "--frame-sample", a.frame_sample,
            "gate-level: how many of the frame's evaluations to simulate (runs of neighbouring pixels spread over it)",
            std::uint64_t{1}, kGateVectorsMax)
      ->capture_default_str();
  add_choice(cmd, "--gate-sim", a.sim.simulator,
             "gate-level: icarus (the library's Verilog cells, no build) | verilator (the liberty's functions, built "
             "once per netlist, fast)",
             synth::gate_simulators())
      ->capture_default_str();
  add_path(cmd, "--iverilog", a.sim.iverilog, "gate-level: the Icarus Verilog compiler (vvp beside it)", "a program");
  add_path(cmd, "--verilator", a.sim.verilator, "gate-level: the Verilator program", "a program");
}

void check_gate_power_flags(const CLI::App* cmd, const GatePowerArgs& a, bool has_scene) {
  if (!a.enabled())
    for (const char* f : {"--vectors", "--vectors-seed", "--vectors-dir", "--frame-sample", "--gate-sim", "--iverilog",
                          "--verilator"})
      if (cmd->count(f) > 0) throw std::invalid_argument(std::string(f) + " needs --gate-level or --power");
  if (cmd->count("--vectors") > 0 && !a.vectors_dir.empty())
    throw std::invalid_argument("--vectors and --vectors-dir: give one (random vectors, or a folder's)");
  if (cmd->count("--frame-sample") > 0 && (cmd->count("--vectors") > 0 || !a.vectors_dir.empty()))
    throw std::invalid_argument("--frame-sample is for the scene's frame; it does not apply with --vectors or --vectors-dir");
  if (cmd->count("--frame-sample") > 0 && !has_scene)
    throw std::invalid_argument("--frame-sample: a --config unit has no scene and so no frame (use --vectors N)");
  if (cmd->count("--vectors-seed") > 0 && cmd->count("--vectors") == 0)
    throw std::invalid_argument("--vectors-seed is the seed of --vectors N");
}

std::vector<UnitInput> scene_frame(const UnitModel& model, const Scene& scene, std::uint64_t count) {
  return frame_sample(SphereFrame(model, scene.width, scene.height, scene.lights), count);
}

Stimulus choose_stimulus(const UnitModel& model, const Scene* scene, const GatePowerArgs& a) {
  Stimulus s;
  if (!a.vectors_dir.empty()) {
    s.kind = "vectors";
    s.vectors = read_vectors_dir(a.vectors_dir, model);
    return s;
  }
  if (a.vectors == 0 && scene) {
    s.kind = "frame";
    s.vectors = scene_frame(model, *scene, a.frame_sample);
    return s;
  }
  s.kind = "random";
  const std::uint64_t n = a.vectors > 0 ? a.vectors : a.frame_sample;
  const cosim::RandomVectors gen(model, a.seed);
  s.vectors.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const cosim::Vector v = gen.at(i);
    s.vectors.push_back({v.in, v.material, v.n});
  }
  return s;
}

ordered_json GatePower::gate_json() const {
  ordered_json j = synth::to_json(gate);
  j["activity"] = activity;
  return j;
}

ordered_json GatePower::power_json() const { return power ? synth::to_json(*power) : ordered_json(nullptr); }

void print_gate_power(const GatePower& g, std::ostream& o) {
  char b[512];
  const auto& r = g.gate;
  std::snprintf(b, sizeof b,
                "\ngate-level (%s, %s vectors): %llu vectors, %llu results, %llu mismatches, %llu missing; "
                "%.1f s (%.0f vectors/s)%s\n",
                r.simulator.c_str(), g.activity.c_str(), static_cast<unsigned long long>(r.vectors),
                static_cast<unsigned long long>(r.results), static_cast<unsigned long long>(r.mismatches),
                static_cast<unsigned long long>(r.missing), r.seconds, r.seconds > 0 ? r.vectors / r.seconds : 0.0,
                r.cached_build ? ", build cached" : "");
  o << b;
  if (!g.power) return;
  const auto& p = *g.power;
  std::snprintf(b, sizeof b, "power at %.2f MHz (OpenSTA, activity of the %s run, zero delay):\n", p.clock_mhz,
                p.activity.c_str());
  o << b;
  std::snprintf(b, sizeof b, "  %-10s %12s %12s %12s %12s\n", "stage", "internal mW", "switching mW", "leakage mW",
                "total mW");
  o << b;
  for (const auto& s : p.stages) {
    std::snprintf(b, sizeof b, "  %-10s %12.4f %12.4f %12.6f %12.4f\n", s.name.c_str(), s.power.internal_mw,
                  s.power.switching_mw, s.power.leakage_mw, s.power.total_mw());
    o << b;
  }
  std::snprintf(b, sizeof b, "  %-10s %12.4f %12.4f %12.6f %12.4f\nenergy per evaluation %.3f pJ", "unit",
                p.power.internal_mw, p.power.switching_mw, p.power.leakage_mw, p.power.total_mw(), p.energy_pj_per_eval);
  o << b;
  if (p.energy_mj_per_frame) {
    std::snprintf(b, sizeof b, "; per frame (%lld evaluations) %.4f mJ", *p.frame_evaluations, *p.energy_mj_per_frame);
    o << b;
  }
  o << "\n";
}

void check_gate_power_tools(const GatePowerArgs& a, const synth::AsicOptions& asic, const std::string& liberty) {
  synth::GateSimOptions so = a.sim;
  so.yosys = asic.yosys;
  synth::check_gate_tools(so, liberty);
}

GatePower run_gate_power(const UnitModel& model, const Scene* scene, const Stimulus& st, int cycles_per_result,
                         const synth::AsicReport& mapped, const GatePowerArgs& a, double clock_mhz,
                         const synth::AsicOptions& asic) {
  synth::GateSimOptions so = a.sim;
  so.with_activity = a.power;
  so.yosys = asic.yosys;
  if (so.cache_dir.empty()) so.cache_dir = cosim::default_cache_dir();
  GatePower g;
  g.activity = st.kind;
  g.gate = synth::simulate_gate_level(mapped, model, st.vectors, so);
  if (a.power && g.gate.ok()) {
    synth::PowerRequest req;
    req.activity = st.kind;
    req.vectors = st.vectors.size();
    req.clock_mhz = clock_mhz;
    req.cycles_per_result = cycles_per_result;
    if (scene) req.frame_evaluations = static_cast<long long>(scene->width) * scene->height * scene->lights;
    req.cells = g.gate.activity;
    g.power = synth::analyse_power(mapped, req, asic);
  }
  return g;
}

}  // namespace lobefx::cli

namespace lobefx::cli {

GatePower scene_power(const Plan& plan, const synth::AsicReport& mapped) {
  GatePowerArgs a;
  a.power = true;
  const UnitModel model(plan.cfg);
  const Stimulus st = choose_stimulus(model, &plan.scene, a);
  const double clock = mapped.clock_mhz ? std::min(*mapped.clock_mhz, mapped.fmax_mhz) : mapped.fmax_mhz;
  return run_gate_power(model, &plan.scene, st, plan.cost.initiation_interval, mapped, a, clock, {});
}

}  // namespace lobefx::cli
