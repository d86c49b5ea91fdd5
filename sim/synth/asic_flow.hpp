#pragma once
// Standard-cell synthesis and static timing of an emitted RTL directory
// (lobefx emit-rtl): Yosys maps lobefx_top onto a liberty library (the OSU
// 0.18/0.35/0.5 um cells qflow ships), OpenSTA times the netlist.
//
// Mapping is per stage: every module lobefx_top instantiates is kept as a
// module (keep_hierarchy), so each stage has its own area and its registers
// sit under its instance name, which the per-stage delays are grouped by. ABC
// maps with &nf and then buffers and sizes (-D, the delay target: 1000 ps by
// default, tighter than any stage, so sizing is for speed; the mapping does
// not depend on the clock asked for). The per-stage netlist keeps registers
// that a flattened one would drop (outputs of a stage nobody reads,
// constants across a boundary), so its area is a few percent above a flat
// mapping's; its delays are within a percent of it.
//
// Delays are pre-layout (no wire load in these libraries, ideal clock), the
// inputs driven as by a flip-flop, outputs with zero external delay. A path's
// delay is the period at which it has zero slack: clock-to-Q + logic + setup.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lobefx::synth {

struct AsicLibrary {
  std::string target;       // the --target name, e.g. "asic-osu018"
  std::string description;  // e.g. "OSU 0.18 um standard cells"
  std::string liberty;      // the .lib file
  std::string package;      // the Debian package that ships it
};

// The known standard-cell targets, in order of feature size.
const std::vector<AsicLibrary>& asic_libraries();
bool is_asic_target(const std::string& target);
// std::invalid_argument naming the target and the allowed ones when unknown.
const AsicLibrary& asic_library(const std::string& target);

struct AsicOptions {
  std::string yosys = "yosys";
  std::string sta = "sta";
  std::string liberty;       // "" = the target's library file
  int delay_target_ps = 1000;  // ABC -D
  int yosys_timeout_s = 3600;
  int sta_timeout_s = 1800;
};

struct AsicPath {
  std::string from, to;  // pins: a register's Q or an input; a register's D or an output
  double delay_ns = 0;   // the period at which the path has zero slack
};

struct AsicStage {
  std::string name;      // the instance's own name (generate scopes dropped): u_q, u_angle, ...
  std::string instance;  // as lobefx_top holds it, e.g. g_norm.u_norm; "" for lobefx_top's own cells
  std::string module;
  long long registers = 0;
  AsicPath worst;        // the worst path ending in its registers (from anywhere)
  double area_um2 = 0;
};

struct AsicReport {
  std::string target, liberty, rtl_dir, work_dir;
  std::string netlist, yosys_script, yosys_log, sta_script, sta_log;  // files in work_dir
  int delay_target_ps = 0;
  double area_um2 = 0;  // the whole unit: every stage and lobefx_top's own cells
  long long cells = 0, registers = 0;
  AsicPath critical;    // the worst path of the design (outputs included)
  double fmax_mhz = 0;  // 1000 / critical.delay_ns
  std::optional<double> clock_mhz, slack_ns;  // the requested clock and the worst slack at it
  int latency_cycles = 0;                     // lobefx_cfg_pkg::LATENCY
  std::vector<AsicStage> stages;              // in the order lobefx_top instantiates them
  std::optional<AsicPath> to_outputs;         // the worst path ending at an output port
  double yosys_seconds = 0, sta_seconds = 0;  // wall time
};

// Throws (a ToolError or std::runtime_error naming the program or file and
// its Debian package) when yosys, yosys-abc, sta or the liberty file is missing.
void check_asic_tools(const std::string& target, const AsicOptions& opt = {});

// Maps rtl_dir's sources (its lobefx.f) for `target` (asic-osu018 | asic-osu035
// | asic-osu050) and times the netlist; files go into work_dir. clock_mhz:
// the clock the slack is reported at (none: fmax only). A missing program or
// library is a ToolError or std::runtime_error naming it and its package,
// raised before any tool runs.
AsicReport synthesise_asic(const std::string& rtl_dir, const std::string& work_dir, const std::string& target,
                           std::optional<double> clock_mhz = std::nullopt, const AsicOptions& opt = {});

// The mapping synthesise_asic left in work_dir (for rtl_dir's sources, a
// copy of it), read back and timed at clock_mhz (OpenSTA only).
AsicReport load_asic(const std::string& rtl_dir, const std::string& work_dir, const std::string& target,
                     std::optional<double> clock_mhz = std::nullopt, const AsicOptions& opt = {});

// Times the netlist of `mapped` again at another clock (STA only).
AsicReport retime_asic(const AsicReport& mapped, std::optional<double> clock_mhz, const AsicOptions& opt = {});

// target, area_um2, fmax_mhz, critical_path_ns, clock_mhz, slack_ns (null
// without a clock), latency_cycles, stages [{name, delay_ns, area_um2, ...}], ...
nlohmann::ordered_json to_json(const AsicReport& r);

}  // namespace lobefx::synth
