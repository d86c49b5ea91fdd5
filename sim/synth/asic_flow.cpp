#include "asic_flow.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "synth_report.hpp"
#include "output_file.hpp"
#include "text_files.hpp"
#include "tool.hpp"

namespace lobefx::synth {

// The script templates, embedded at build time (sim/synth/CMakeLists.txt).
extern const char* const kAsicMapYs;
extern const char* const kAsicStaTcl;

namespace fs = std::filesystem;
using nlohmann::ordered_json;

const std::vector<AsicLibrary>& asic_libraries() {
  static const std::vector<AsicLibrary> libs = {
      {"asic-osu018", "OSU 0.18 um standard cells (TSMC 0.18 rules)",
       "/usr/share/qflow/tech/osu018/osu018_stdcells.lib", "qflow-tech-osu018"},
      {"asic-osu035", "OSU 0.35 um standard cells (AMI 0.35 rules)",
       "/usr/share/qflow/tech/osu035/osu035_stdcells.lib", "qflow-tech-osu035"},
      {"asic-osu050", "OSU 0.5 um standard cells (AMI 0.5 rules)",
       "/usr/share/qflow/tech/osu050/osu05_stdcells.lib", "qflow-tech-osu050"},
  };
  return libs;
}

bool is_asic_target(const std::string& target) {
  for (const auto& l : asic_libraries())
    if (l.target == target) return true;
  return false;
}

const AsicLibrary& asic_library(const std::string& target) {
  std::string names;
  for (const auto& l : asic_libraries()) {
    if (l.target == target) return l;
    names += (names.empty() ? "" : " | ") + l.target;
  }
  throw std::invalid_argument("unknown standard-cell target '" + target + "' (allowed: " + names + ")");
}

namespace {

constexpr const char* kDriveCell = "DFFPOSX1";  // in all three OSU libraries
constexpr const char* kConstrDrive = "INVX1";   // ABC's view of a net's driver and load
constexpr double kConstrLoadPf = 0.01;
constexpr double kNominalPeriodNs = 10;  // STA's clock when none is asked for (the delays do not depend on it)

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Every program and file the flow needs, before the first (long) tool run.
void check_tools(const AsicOptions& opt, const std::string& liberty, const AsicLibrary& lib) {
  const std::string yosys = find_program(opt.yosys);
  if (yosys.empty())
    throw ToolError(opt.yosys, opt.yosys, "",
                    "program not found or not executable: " + opt.yosys +
                        " (Debian package yosys; bootstrap.sh installs it)");
  // Yosys runs ABC as yosys-abc beside its own executable, links resolved
  // (Debian: a link to berkeley-abc).
  std::error_code ec;
  const fs::path abc = fs::canonical(yosys, ec).parent_path() / "yosys-abc";
  if (ec || find_program(abc.string()).empty())
    throw ToolError(abc.string(), abc.string(), "",
                    "program not found or not executable: " + abc.string() +
                        " (ABC, which Yosys maps with; Debian packages yosys and berkeley-abc)");
  if (find_program(opt.sta).empty())
    throw ToolError(opt.sta, opt.sta, "",
                    "program not found or not executable: " + opt.sta +
                        " (OpenSTA; Debian package opensta; bootstrap.sh installs it)");
  if (!fs::is_regular_file(liberty, ec))
    throw std::runtime_error(lib.target + ": liberty file " + liberty + " not found" +
                             (liberty == lib.liberty ? " (Debian package " + lib.package + "; bootstrap.sh installs it)"
                                                     : std::string()));
}

int package_latency(const std::string& package) {
  static const std::regex re(R"(localparam\s+int\s+LATENCY\s*=\s*(\d+)\s*;)");
  const std::string t = read_text(package);
  std::smatch m;
  if (!std::regex_search(t, m, re)) throw std::runtime_error(package + ": no 'localparam int LATENCY = N;'");
  return std::stoi(m[1].str());
}

// Where each instance name appears in lobefx_top's source, to list the stages
// in pipeline order (the netlist lists them by name).
std::map<std::string, std::size_t> instance_positions(const std::vector<std::string>& srcs,
                                                      const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> pos;
  for (const auto& s : srcs) {
    const std::string t = read_text(s);
    const auto top = t.find("module lobefx_top");
    if (top == std::string::npos) continue;
    for (const auto& n : names) {
      const std::regex re("\\b" + n + "\\s*\\(");
      std::smatch m;
      const std::string tail = t.substr(top);
      if (std::regex_search(tail, m, re)) pos[n] = static_cast<std::size_t>(m.position(0));
    }
  }
  return pos;
}

struct YosysStat {
  std::map<std::string, double> module_area;  // by module name
  double total_area = -1;
  long long cells = 0;
};

YosysStat parse_stat(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  static const std::regex area_re(R"(Chip area for (top )?module '\\?([^']+)': ([0-9.eE+-]+))");
  static const std::regex cells_re(R"(^\s+Number of cells:\s+(\d+))");
  static const std::regex section_re(R"(^=== (.+) ===)");
  YosysStat s;
  std::string section;
  long long top_cells = -1, hier_cells = -1;
  for (std::string line; std::getline(f, line);) {
    std::smatch m;
    if (std::regex_search(line, m, section_re)) {
      section = m[1].str();
    } else if (std::regex_search(line, m, area_re)) {
      const double a = std::stod(m[3].str());
      if (m[1].matched)
        s.total_area = a;
      else
        s.module_area[m[2].str()] = a;
    } else if (std::regex_search(line, m, cells_re)) {
      if (section == "design hierarchy") hier_cells = std::stoll(m[1].str());
      if (section == "lobefx_top") top_cells = std::stoll(m[1].str());
    }
  }
  s.cells = hier_cells >= 0 ? hier_cells : std::max(top_cells, 0LL);
  if (s.total_area < 0) {  // no submodules: the top module's own line is the whole
    const auto it = s.module_area.find("lobefx_top");
    if (it == s.module_area.end()) throw std::runtime_error(p.string() + ": no chip area for lobefx_top");
    s.total_area = it->second;
  }
  return s;
}

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> v;
  std::size_t a = 0;
  for (std::size_t b; (b = line.find('\t', a)) != std::string::npos; a = b + 1) v.push_back(line.substr(a, b - a));
  v.push_back(line.substr(a));
  return v;
}

std::string leaf_name(const std::string& instance) {
  const auto dot = instance.rfind('.');
  return dot == std::string::npos ? instance : instance.substr(dot + 1);
}

// STA of r.netlist at clock_mhz (none: the nominal period), filling the
// timing fields of r; areas must be in module_area.
void run_sta(AsicReport& r, std::optional<double> clock_mhz, const AsicOptions& opt,
             const std::map<std::string, double>& module_area, const std::vector<std::string>& srcs) {
  const fs::path wd(r.work_dir);
  const fs::path script = wd / "asic_sta.tcl", log = wd / "asic_sta.log", result = wd / "asic_sta_result.tsv";
  if (clock_mhz && !(*clock_mhz > 0 && std::isfinite(*clock_mhz)))
    throw std::invalid_argument("clock " + std::to_string(*clock_mhz) + " MHz: must be > 0");
  const double period = clock_mhz ? 1e3 / *clock_mhz : kNominalPeriodNs;
  char per[64];
  std::snprintf(per, sizeof per, "%.6f", period);
  write_file(script, fill_template(kAsicStaTcl, {{"LIBERTY", r.liberty},
                                        {"NETLIST", r.netlist},
                                        {"PERIOD_NS", per},
                                        {"DRIVE_CELL", kDriveCell},
                                        {"RESULT", result.string()}}));
  fs::remove(log);
  fs::remove(result);
  const auto t0 = std::chrono::steady_clock::now();
  const ToolRun run =
      run_tool({opt.sta, "-no_init", "-no_splash", "-exit", script.string()}, log.string(), opt.sta_timeout_s);
  r.sta_seconds = seconds_since(t0);
  r.sta_script = script.string();
  r.sta_log = log.string();
  if (run.timed_out)
    throw ToolError(opt.sta, run.command, log.string(), "timed out after " + std::to_string(opt.sta_timeout_s) + " s");
  if (run.exit_code != 0)
    throw ToolError(opt.sta, run.command, log.string(),
                    "failed (exit " + std::to_string(run.exit_code) + "):" + log_excerpt(log.string()));
  std::ifstream f(result);
  if (!f)
    throw ToolError(opt.sta, run.command, log.string(), "wrote no " + result.string() + ":" + log_excerpt(log.string()));

  r.stages.clear();
  r.to_outputs.reset();
  r.critical = {};
  r.slack_ns.reset();
  r.clock_mhz = clock_mhz;
  bool have_worst = false;
  std::optional<double> slack;
  int line_no = 0;
  for (std::string line; std::getline(f, line);) {
    ++line_no;
    const auto v = split_tabs(line);
    const std::string where = result.string() + ":" + std::to_string(line_no);
    auto path_at = [&](std::size_t i) {
      if (v.size() < i + 3) throw ToolError(opt.sta, run.command, log.string(), where + ": short line: " + line);
      AsicPath p;
      p.delay_ns = v[i].empty() ? 0 : parse_finite(v[i], where, "a time");
      p.from = v[i + 1];
      p.to = v[i + 2];
      return p;
    };
    if (v[0] == "worst") {
      r.critical = path_at(1);
      have_worst = !r.critical.to.empty();
    } else if (v[0] == "slack" && v.size() >= 2) {
      slack = parse_finite(v[1], where, "a time");
    } else if (v[0] == "stage") {
      if (v.size() < 7) throw ToolError(opt.sta, run.command, log.string(), where + ": short line: " + line);
      AsicStage s;
      s.instance = v[1];
      s.module = v[2];
      s.name = s.instance.empty() ? s.module : leaf_name(s.instance);
      s.registers = std::stoll(v[3]);
      s.worst = path_at(4);
      r.stages.push_back(s);
    } else if (v[0] == "outputs") {
      r.to_outputs = path_at(1);
    }
  }
  if (!have_worst || !(r.critical.delay_ns > 0))
    throw ToolError(opt.sta, run.command, log.string(), "found no timing path in " + r.netlist);
  if (!slack) throw ToolError(opt.sta, run.command, log.string(), "no worst slack in " + result.string());
  r.fmax_mhz = 1e3 / r.critical.delay_ns;
  if (clock_mhz) r.slack_ns = *slack;

  // Areas: a stage is its module; lobefx_top's own cells are the rest.
  double stages_area = 0;
  r.registers = 0;
  for (auto& s : r.stages) {
    if (!s.instance.empty()) {
      const auto it = module_area.find(s.module);
      s.area_um2 = it == module_area.end() ? 0 : it->second;
      stages_area += s.area_um2;
    }
    r.registers += s.registers;
  }
  const double own = r.area_um2 - stages_area;
  auto top = std::find_if(r.stages.begin(), r.stages.end(), [](const AsicStage& s) { return s.instance.empty(); });
  if (own > 0.5 && top == r.stages.end()) {
    r.stages.push_back({"lobefx_top", "", "lobefx_top", 0, {}, 0});
    top = r.stages.end() - 1;
  }
  if (top != r.stages.end()) top->area_um2 = std::max(own, 0.0);

  std::vector<std::string> names;
  for (const auto& s : r.stages) names.push_back(s.name);
  const auto pos = instance_positions(srcs, names);
  auto rank = [&](const AsicStage& s) {
    const auto it = pos.find(s.name);
    return std::make_pair(s.instance.empty() ? 2 : it == pos.end() ? 1 : 0,
                          it == pos.end() ? std::size_t{0} : it->second);
  };
  std::stable_sort(r.stages.begin(), r.stages.end(),
                   [&](const AsicStage& a, const AsicStage& b) { return rank(a) < rank(b); });
}

}  // namespace

void check_asic_tools(const std::string& target, const AsicOptions& opt) {
  const AsicLibrary& lib = asic_library(target);
  check_tools(opt, opt.liberty.empty() ? lib.liberty : opt.liberty, lib);
}

AsicReport synthesise_asic(const std::string& rtl_dir, const std::string& work_dir, const std::string& target,
                           std::optional<double> clock_mhz, const AsicOptions& opt) {
  const AsicLibrary& lib = asic_library(target);
  const std::string liberty = opt.liberty.empty() ? lib.liberty : opt.liberty;
  if (clock_mhz && !(*clock_mhz > 0 && std::isfinite(*clock_mhz)))
    throw std::invalid_argument("clock " + std::to_string(*clock_mhz) + " MHz: must be > 0");
  if (opt.delay_target_ps < 1) throw std::invalid_argument("ABC delay target must be >= 1 ps");
  check_tools(opt, liberty, lib);
  const auto srcs = rtl_sources(rtl_dir);
  const fs::path wd = fs::absolute(work_dir);
  for (const std::string& p : {srcs.front(), wd.string(), fs::absolute(liberty).string()})
    if (p.find_first_of(" \t\n\"'") != std::string::npos)
      throw std::runtime_error("path " + p + ": no blanks or quotes allowed (Yosys script file names)");
  fs::create_directories(wd);

  AsicReport r;
  r.target = target;
  r.liberty = fs::absolute(liberty).string();
  r.rtl_dir = rtl_dir;
  r.work_dir = wd.string();
  r.delay_target_ps = opt.delay_target_ps;
  r.latency_cycles = package_latency(srcs.front());
  r.netlist = (wd / "asic_net.v").string();
  r.yosys_script = (wd / "asic_map.ys").string();
  r.yosys_log = (wd / "asic_map.log").string();
  const fs::path constr = wd / "asic_abc.constr", stat = wd / "asic_stat.txt";

  char load[32];
  std::snprintf(load, sizeof load, "%g", kConstrLoadPf);
  write_file(constr, std::string("set_driving_cell ") + kConstrDrive + "\nset_load " + load + "\n");
  std::string sources;
  for (const auto& s : srcs) sources += (sources.empty() ? "" : " ") + s;
  write_file(r.yosys_script, fill_template(kAsicMapYs, {{"LIBERTY", r.liberty},
                                               {"SOURCES", sources},
                                               {"CONSTR", constr.string()},
                                               {"DELAY_PS", std::to_string(opt.delay_target_ps)},
                                               {"STAT", stat.string()},
                                               {"NETLIST", r.netlist}}));
  fs::remove(r.yosys_log);
  fs::remove(r.netlist);
  // In the RTL directory: Yosys resolves a relative $readmemh name against its working directory.
  const auto t0 = std::chrono::steady_clock::now();
  const ToolRun run = run_tool({opt.yosys, "-q", "-l", r.yosys_log, "-s", r.yosys_script}, r.yosys_log + ".out",
                               opt.yosys_timeout_s, fs::absolute(rtl_dir).string());
  r.yosys_seconds = seconds_since(t0);
  if (run.timed_out)
    throw ToolError(opt.yosys, run.command, r.yosys_log,
                    "timed out after " + std::to_string(opt.yosys_timeout_s) + " s");
  if (run.exit_code != 0)
    throw ToolError(opt.yosys, run.command, r.yosys_log,
                    "failed (exit " + std::to_string(run.exit_code) + "):" + log_excerpt(r.yosys_log) +
                        log_excerpt(r.yosys_log + ".out", 3));
  if (!fs::is_regular_file(r.netlist)) throw ToolError(opt.yosys, run.command, r.yosys_log, "wrote no " + r.netlist);
  const YosysStat st = parse_stat(stat);
  r.area_um2 = st.total_area;
  r.cells = st.cells;
  run_sta(r, clock_mhz, opt, st.module_area, srcs);
  return r;
}

AsicReport load_asic(const std::string& rtl_dir, const std::string& work_dir, const std::string& target,
                     std::optional<double> clock_mhz, const AsicOptions& opt) {
  const AsicLibrary& lib = asic_library(target);
  const fs::path wd = fs::absolute(work_dir);
  AsicReport r;
  r.target = target;
  r.liberty = fs::absolute(opt.liberty.empty() ? lib.liberty : opt.liberty).string();
  r.rtl_dir = rtl_dir;
  r.work_dir = wd.string();
  r.delay_target_ps = opt.delay_target_ps;
  const auto srcs = rtl_sources(rtl_dir);
  r.latency_cycles = package_latency(srcs.front());
  r.netlist = (wd / "asic_net.v").string();
  r.yosys_script = (wd / "asic_map.ys").string();
  r.yosys_log = (wd / "asic_map.log").string();
  if (!fs::is_regular_file(r.netlist)) throw std::runtime_error(work_dir + ": no mapping (asic_net.v) in it");
  const YosysStat st = parse_stat(wd / "asic_stat.txt");
  r.area_um2 = st.total_area;
  r.cells = st.cells;
  run_sta(r, clock_mhz, opt, st.module_area, srcs);
  return r;
}

AsicReport retime_asic(const AsicReport& mapped, std::optional<double> clock_mhz, const AsicOptions& opt) {
  AsicReport r = mapped;
  const YosysStat st = parse_stat(fs::path(r.work_dir) / "asic_stat.txt");
  run_sta(r, clock_mhz, opt, st.module_area, rtl_sources(r.rtl_dir));
  return r;
}

ordered_json to_json(const AsicReport& r) {
  auto path = [](const AsicPath& p) {
    return ordered_json{{"from", p.from}, {"to", p.to}, {"delay_ns", p.delay_ns}};
  };
  ordered_json j;
  j["target"] = r.target;
  j["liberty"] = r.liberty;
  j["area_um2"] = r.area_um2;
  j["fmax_mhz"] = r.fmax_mhz;
  j["critical_path_ns"] = r.critical.delay_ns;
  j["critical_path"] = path(r.critical);
  j["clock_mhz"] = r.clock_mhz ? ordered_json(*r.clock_mhz) : ordered_json(nullptr);
  j["slack_ns"] = r.slack_ns ? ordered_json(*r.slack_ns) : ordered_json(nullptr);
  j["latency_cycles"] = r.latency_cycles;
  // II = 1: one evaluation per clock; at the requested clock, else at fmax.
  const double clock = r.clock_mhz ? *r.clock_mhz : r.fmax_mhz;
  j["latency_ns"] = r.latency_cycles * 1e3 / clock;
  j["ns_per_evaluation"] = 1e3 / clock;
  j["cells"] = r.cells;
  j["registers"] = r.registers;
  ordered_json stages = ordered_json::array();
  for (const auto& s : r.stages) {
    ordered_json e{{"name", s.name},
                   {"delay_ns", s.registers > 0 ? ordered_json(s.worst.delay_ns) : ordered_json(nullptr)},
                   {"area_um2", s.area_um2},
                   {"instance", s.instance},
                   {"module", s.module},
                   {"registers", s.registers}};
    if (s.registers > 0) {
      e["fmax_mhz"] = s.worst.delay_ns > 0 ? ordered_json(1e3 / s.worst.delay_ns) : ordered_json(nullptr);
      e["from"] = s.worst.from;
      e["to"] = s.worst.to;
    }
    stages.push_back(e);
  }
  j["stages"] = stages;
  j["outputs"] = r.to_outputs ? path(*r.to_outputs) : ordered_json(nullptr);
  j["flow"] = {{"mapping", "per stage module (keep_hierarchy), ABC &nf with buffering and sizing"},
               {"abc_delay_target_ps", r.delay_target_ps},
               {"timing", "OpenSTA, pre-layout (no wire load), ideal clock, inputs driven by a flip-flop"},
               {"yosys_seconds", r.yosys_seconds},
               {"sta_seconds", r.sta_seconds}};
  j["files"] = {{"work_dir", r.work_dir},      {"yosys_script", r.yosys_script}, {"yosys_log", r.yosys_log},
                {"netlist", r.netlist},        {"sta_script", r.sta_script},     {"sta_log", r.sta_log}};
  return j;
}

}  // namespace lobefx::synth
