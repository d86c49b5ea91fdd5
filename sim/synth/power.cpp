#include "power.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "output_file.hpp"
#include "text_files.hpp"
#include "tool.hpp"

namespace lobefx::synth {

extern const char* const kAsicPowerTcl;

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kDriveCell = "DFFPOSX1";  // as the timing run drives the inputs (asic_flow.cpp)

struct CellLine {
  PowerFigures at[2];  // at activity 0 and 1, mW
  bool seen[2] = {false, false};
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> v;
  std::istringstream s(line);
  for (std::string f; std::getline(s, f, '\t');) v.push_back(f);
  return v;
}

PowerFigures figures(const std::vector<std::string>& v, std::size_t at, const std::string& where) {
  if (v.size() < at + 3) throw std::runtime_error(where + ": short line");
  auto mw = [&](std::size_t i) { return 1e3 * parse_finite(v[i], where, "a power"); };
  return {mw(at), mw(at + 1), mw(at + 2)};
}

void add(PowerFigures& a, const PowerFigures& b) {
  a.internal_mw += b.internal_mw;
  a.switching_mw += b.switching_mw;
  a.leakage_mw += b.leakage_mw;
}

void write_report(const PowerReport& r, const std::string& path) {
  std::ofstream f(path);
  char b[256];
  std::snprintf(b, sizeof b, "activity %s (%llu vectors), clock %.3f MHz, %d cycle(s) per result\n\n",
                r.activity.c_str(), static_cast<unsigned long long>(r.vectors), r.clock_mhz, r.cycles_per_result);
  f << b;
  std::snprintf(b, sizeof b, "%-12s %8s %12s %12s %12s %12s\n", "stage", "cells", "internal mW", "switching mW",
                "leakage mW", "total mW");
  f << b;
  for (const auto& s : r.stages) {
    std::snprintf(b, sizeof b, "%-12s %8lld %12.6f %12.6f %12.6f %12.6f\n", s.name.c_str(), s.cells,
                  s.power.internal_mw, s.power.switching_mw, s.power.leakage_mw, s.power.total_mw());
    f << b;
  }
  std::snprintf(b, sizeof b, "%-12s %8s %12.6f %12.6f %12.6f %12.6f\n\nenergy per evaluation %.4f pJ\n", "unit", "",
                r.power.internal_mw, r.power.switching_mw, r.power.leakage_mw, r.power.total_mw(), r.energy_pj_per_eval);
  f << b;
  if (r.energy_mj_per_frame) {
    std::snprintf(b, sizeof b, "energy per frame (%lld evaluations) %.6f mJ\n", *r.frame_evaluations, *r.energy_mj_per_frame);
    f << b;
  }
}

}  // namespace

PowerReport analyse_power(const AsicReport& mapped, const PowerRequest& req, const AsicOptions& opt) {
  if (!(req.clock_mhz > 0 && std::isfinite(req.clock_mhz)))
    throw std::invalid_argument("power: clock " + std::to_string(req.clock_mhz) + " MHz: must be > 0");
  if (req.cycles_per_result < 1) throw std::invalid_argument("power: cycles per result must be >= 1");
  if (req.cells.empty()) throw std::invalid_argument("power: no cell activities (a gate-level run with activity)");
  if (find_program(opt.sta).empty())
    throw ToolError(opt.sta, opt.sta, "",
                    "program not found or not executable: " + opt.sta + " (OpenSTA; Debian package opensta)");
  const fs::path work = fs::absolute(fs::path(mapped.work_dir) / "power");
  fs::create_directories(work);
  PowerReport r;
  r.activity = req.activity;
  r.vectors = req.vectors;
  r.clock_mhz = req.clock_mhz;
  r.cycles_per_result = req.cycles_per_result;
  r.frame_evaluations = req.frame_evaluations;
  r.script = (work / "asic_power.tcl").string();
  r.log = (work / "asic_power.log").string();
  r.result = (work / "asic_power_cells.tsv").string();
  r.report = (work / "power.rpt").string();
  const double period = 1e3 / req.clock_mhz;
  char per[64];
  std::snprintf(per, sizeof per, "%.6f", period);
  write_file(r.script, fill_template(kAsicPowerTcl, {{"LIBERTY", mapped.liberty},
                                                     {"NETLIST", mapped.netlist},
                                                     {"TOP", "lobefx_top"},
                                                     {"CLOCK", "clk"},
                                                     {"PERIOD_NS", per},
                                                     {"DRIVE_CELL", kDriveCell},
                                                     {"RESULT", r.result}}));
  std::error_code ec;
  fs::remove(r.log, ec);
  fs::remove(r.result, ec);
  const auto t0 = std::chrono::steady_clock::now();
  const ToolRun run = run_tool({opt.sta, "-no_init", "-no_splash", "-exit", r.script}, r.log, opt.sta_timeout_s);
  r.sta_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (run.timed_out)
    throw ToolError(opt.sta, run.command, r.log, "timed out after " + std::to_string(opt.sta_timeout_s) + " s");
  if (run.exit_code != 0)
    throw ToolError(opt.sta, run.command, r.log, "failed (exit " + std::to_string(run.exit_code) + "):" + log_excerpt(r.log));

  std::ifstream f(r.result);
  if (!f) throw ToolError(opt.sta, run.command, r.log, "wrote no " + r.result + ":" + log_excerpt(r.log));
  std::map<std::string, CellLine> cells;
  std::vector<std::string> order;
  int line_no = 0;
  for (std::string line; std::getline(f, line);) {
    ++line_no;
    const auto v = split_tabs(line);
    const std::string where = r.result + ":" + std::to_string(line_no);
    if (v.size() < 2 || (v[1] != "0" && v[1] != "1")) throw std::runtime_error(where + ": unexpected line: " + line);
    const int a = v[1] == "1";
    if (v[0] == "cell") {
      if (v.size() < 7) throw std::runtime_error(where + ": short line: " + line);
      auto [it, fresh] = cells.try_emplace(v[2]);
      if (fresh) order.push_back(v[2]);
      it->second.at[a] = figures(v, 3, where);
      it->second.seen[a] = true;
    } else if (v[0] != "design") {
      throw std::runtime_error(where + ": unexpected line: " + line);
    }
  }

  for (const auto& s : mapped.stages) r.stages.push_back({s.name, s.instance, {}, 0});
  auto stage_of = [&](const std::string& cell) -> StagePower& {
    const auto slash = cell.find('/');
    const std::string inst = slash == std::string::npos ? "" : cell.substr(0, slash);
    for (auto& s : r.stages)
      if (s.instance == inst) return s;
    r.stages.push_back({inst.empty() ? "lobefx_top" : inst, inst, {}, 0});
    return r.stages.back();
  };
  double act_sum = 0;
  std::ofstream per_cell(r.cells_file = (work / "power_cells.tsv").string());
  per_cell << "cell\ttoggles_per_cycle\tduty\tinternal_mw\tswitching_mw\tleakage_mw\n";
  for (const auto& name : order) {
    const CellLine& c = cells[name];
    if (!c.seen[0] || !c.seen[1]) throw std::runtime_error(r.result + ": cell " + name + " lacks a line at activity 0 or 1");
    const auto it = req.cells.find(name);
    if (it == req.cells.end())
      throw std::runtime_error("power: OpenSTA's cell " + name + " has no measured activity (a netlist other than the simulated one?)");
    const double a = it->second.toggles_per_vector / req.cycles_per_result;  // per clock period
    act_sum += a;
    PowerFigures p;
    p.internal_mw = c.at[0].internal_mw + a * (c.at[1].internal_mw - c.at[0].internal_mw);
    p.switching_mw = c.at[0].switching_mw + a * (c.at[1].switching_mw - c.at[0].switching_mw);
    p.leakage_mw = c.at[0].leakage_mw + a * (c.at[1].leakage_mw - c.at[0].leakage_mw);
    add(r.power, p);
    per_cell << name << '\t' << a << '\t' << it->second.duty << '\t' << p.internal_mw << '\t' << p.switching_mw << '\t'
             << p.leakage_mw << '\n';
    StagePower& s = stage_of(name);
    add(s.power, p);
    ++s.cells;
  }
  for (const auto& [name, a] : req.cells)
    if (!cells.count(name))
      throw std::runtime_error("power: the measured cell " + name + " is not in OpenSTA's netlist " + mapped.netlist);
  std::erase_if(r.stages, [](const StagePower& s) { return s.cells == 0; });
  r.mean_activity = order.empty() ? 0 : act_sum / static_cast<double>(order.size());
  r.energy_pj_per_eval = r.power.total_mw() * period * req.cycles_per_result;
  if (req.frame_evaluations) r.energy_mj_per_frame = r.energy_pj_per_eval * static_cast<double>(*req.frame_evaluations) * 1e-9;
  write_report(r, r.report);
  return r;
}

ordered_json to_json(const PowerReport& r) {
  ordered_json j;
  j["activity"] = r.activity;
  j["vectors"] = r.vectors;
  j["clock_mhz"] = r.clock_mhz;
  j["internal_mw"] = r.power.internal_mw;
  j["switching_mw"] = r.power.switching_mw;
  j["leakage_mw"] = r.power.leakage_mw;
  j["total_mw"] = r.power.total_mw();
  j["energy_pj_per_eval"] = r.energy_pj_per_eval;
  j["energy_mj_per_frame"] = r.energy_mj_per_frame ? ordered_json(*r.energy_mj_per_frame) : ordered_json(nullptr);
  ordered_json st = ordered_json::array();
  for (const auto& s : r.stages)
    st.push_back({{"name", s.name},
                  {"total_mw", s.power.total_mw()},
                  {"internal_mw", s.power.internal_mw},
                  {"switching_mw", s.power.switching_mw},
                  {"leakage_mw", s.power.leakage_mw},
                  {"instance", s.instance},
                  {"cells", s.cells}});
  j["stages"] = st;
  j["cycles_per_result"] = r.cycles_per_result;
  j["frame_evaluations"] = r.frame_evaluations ? ordered_json(*r.frame_evaluations) : ordered_json(nullptr);
  j["mean_activity"] = r.mean_activity;
  j["model"] = "OpenSTA (liberty tables, pre-layout, no wire load), each cell at activity 0 and 1 weighted by the "
               "gate-level run's toggles (zero delay: no glitches)";
  j["files"] = {{"script", r.script}, {"log", r.log}, {"sta_cells", r.result}, {"cells", r.cells_file}, {"report", r.report}};
  j["sta_seconds"] = r.sta_seconds;
  return j;
}

}  // namespace lobefx::synth
