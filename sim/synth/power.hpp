#pragma once
// The power of a mapped netlist at a clock, from the switching activity of
// its cells (gate_sim.hpp: toggles per vector of each cell's output, measured
// by the gate-level run), through OpenSTA's power model of the library
// (sim/synth/asic_power.tcl: why OpenSTA gives each cell's power at activity
// 0 and 1 and lobefx weighs it with the measured activity). Per cell:
//   P = P(0) + a (P(1) - P(0))    a = toggles per clock period
// summed into internal, switching and leakage power, per stage instance
// (lobefx_top's children) and in all. At one result per II cycles,
//   energy per evaluation (pJ) = total (mW) x period (ns) x II
//   energy per frame (mJ)      = evaluations x energy per evaluation.
// A cell's activity is its output's toggles per vector (one vector a clock
// at II = 1); a flip-flop's D pin switches as its Q does (zero delay: D
// settles once a cycle, and Q takes it at the next edge).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asic_flow.hpp"
#include "gate_sim.hpp"

namespace lobefx::synth {

struct PowerRequest {
  std::string activity = "random";  // where the activity comes from: frame | random | vectors
  std::uint64_t vectors = 0;        // how many vectors it was measured on
  double clock_mhz = 0;             // > 0
  int cycles_per_result = 1;        // the unit's initiation interval
  std::optional<long long> frame_evaluations;  // the scene's frame (none: no energy per frame)
  std::map<std::string, CellActivity> cells;   // by full cell name (GateSimResult::activity)
};

struct PowerFigures {
  double internal_mw = 0, switching_mw = 0, leakage_mw = 0;
  double total_mw() const { return internal_mw + switching_mw + leakage_mw; }
};

struct StagePower {
  std::string name;      // as AsicStage::name (u_q, u_angle ...; lobefx_top for its own cells)
  std::string instance;  // lobefx_top's child ("" for its own cells)
  PowerFigures power;
  long long cells = 0;
};

struct PowerReport {
  std::string activity;
  std::uint64_t vectors = 0;
  double clock_mhz = 0;
  int cycles_per_result = 1;
  PowerFigures power;
  double energy_pj_per_eval = 0;
  std::optional<double> energy_mj_per_frame;
  std::optional<long long> frame_evaluations;
  std::vector<StagePower> stages;  // in mapped.stages' order
  double mean_activity = 0;        // toggles per cycle, over the cells' outputs
  // Files in the work directory: OpenSTA's script, log and per-cell power at
  // activity 0 and 1; each cell's activity and power; the table.
  std::string script, log, result, cells_file, report;
  double sta_seconds = 0;
};

// Runs OpenSTA on mapped.netlist at req.clock_mhz (files in
// mapped.work_dir/power). Every cell of the netlist must have an activity in
// req.cells and every activity a cell (else std::runtime_error naming the
// first); a missing sta or a failed run is a ToolError.
PowerReport analyse_power(const AsicReport& mapped, const PowerRequest& req, const AsicOptions& opt = {});

// activity, vectors, clock_mhz, internal_mw, switching_mw, leakage_mw,
// total_mw, energy_pj_per_eval, energy_mj_per_frame (null without a frame),
// stages [{name, total_mw, internal_mw, switching_mw, leakage_mw, cells}], ...
nlohmann::ordered_json to_json(const PowerReport& r);

}  // namespace lobefx::synth
