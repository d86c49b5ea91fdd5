#pragma once
// Gate-level co-simulation of a standard-cell mapping (synthesise_asic): the
// netlist Yosys mapped onto the library, the cells' behaviour from that
// library, driven by sim/synth/gate_tb.v with one vector a clock, its results
// compared bit for bit with the C++ model (UnitModel::eval) in order. The
// first differing vector is reported as in RTL co-simulation.
//
// Two simulators:
//   icarus     Icarus Verilog on the cells' Verilog models as the library
//              package ships them (osu0*_stdcells.v beside the .lib: UDPs,
//              specify blocks ignored: zero delay); nothing to build.
//   verilator  Verilator on the liberty's functions turned into Verilog by
//              Yosys (read_liberty without -lib): built once per netlist
//              into the cache directory (minutes for a large unit), then
//              fast. -fno-const-bit-op-tree: Verilator 5.006 miscomputes
//              some Yosys netlists with that optimisation (Verilator issue
//              4059, fixed in 5.010); the check against the model stays.
//
// Activity (with_activity): the waveform of lobefx_top from reset release to
// the end goes through a pipe (no file) into VcdActivity; every cell's output
// net gets its toggles per vector and its time at 1. Zero delay: glitches are
// not counted, so the activity is a lower bound of the switching a timed
// netlist would see.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asic_flow.hpp"
#include "unit_io.hpp"
#include "unit_model.hpp"

namespace lobefx::synth {

struct GateSimOptions {
  std::string simulator = "icarus";  // icarus | verilator
  std::string iverilog = "iverilog", vvp = "vvp", verilator = "verilator", yosys = "yosys";
  std::string cache_dir;  // Verilator builds ("": work_dir/gate/verilator)
  bool with_activity = false;
  int build_timeout_s = 7200, sim_timeout_s = 7200;
};
const std::vector<std::string>& gate_simulators();  // icarus, verilator

// A cell output's switching over the run: toggles per vector and the fraction
// of the time it was 1.
struct CellActivity {
  double toggles_per_vector = 0;
  double duty = 0;
};

struct GateMismatch {
  std::uint64_t index = 0;  // the vector (and result) number
  UnitInput v;
  std::string gate_y, gate_out;  // as the simulator printed them (hex; x for unknown bits)
  UnitOutput model;
  std::string model_stages;  // UnitModel::trace of the vector
  std::string report() const;
};

struct GateSimResult {
  std::string simulator, netlist, work_dir, log;
  std::uint64_t vectors = 0;     // sent
  std::uint64_t results = 0;     // received
  std::uint64_t mismatches = 0;  // results that differ from the model
  std::uint64_t missing = 0;     // vectors without a result
  std::uint64_t cycles = 0;      // from reset release to the end
  std::optional<GateMismatch> first;
  double build_seconds = 0;  // Verilator's build (0 when cached; Icarus: its compile)
  double seconds = 0;        // the simulation (and the waveform's reading), wall
  bool cached_build = false;
  // By cell (NetlistCell::full_name), when with_activity.
  std::map<std::string, CellActivity> activity;
  std::uint64_t vcd_changes = 0;
  bool ok() const { return mismatches == 0 && missing == 0; }
};

// ToolError naming the program and its package when one the simulator needs
// is missing, std::runtime_error when Icarus has no Verilog model of the
// liberty's cells.
void check_gate_tools(const GateSimOptions& opt, const std::string& liberty);

// Simulates mapped.netlist on `vectors` (work files in mapped.work_dir/gate).
// Missing programs, a library without a Verilog model (Icarus), an empty
// vector list or a simulator that fails are errors (ToolError or
// std::runtime_error naming the program, its package and its log).
GateSimResult simulate_gate_level(const AsicReport& mapped, const UnitModel& model, const std::vector<UnitInput>& vectors,
                                  const GateSimOptions& opt = {});

// simulator, vectors, mismatches, seconds, and the rest: results, missing,
// cycles, build_seconds, cached_build, first_mismatch (null or its fields).
nlohmann::ordered_json to_json(const GateSimResult& r);

// The cells' Verilog model Icarus reads: the .lib's stem with .v (qflow's
// osu018_stdcells.lib -> osu018_stdcells.v); "" when there is none.
std::string cell_models_for(const std::string& liberty);

}  // namespace lobefx::synth
