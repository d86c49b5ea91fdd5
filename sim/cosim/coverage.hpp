#pragma once
// Coverage of the RTL under co-simulation: a unit verilated with Verilator's
// line, branch and toggle coverage (VerilateOptions::coverage) adds the
// counts of every run of its harnesses into CoverageCounts (each run's
// verilated model writes them as it is destroyed, cosim_plugin.cpp); the
// report merges them into Verilator's format (coverage.dat), lcov's
// (coverage.info, by verilator_coverage --write-info) and HTML (genhtml),
// with figures per stage and the holes: every point not covered that is
// neither proven constant (coverage_constants.hpp: Yosys) nor named for the
// unit by the waiver list (coverage_waivers.txt).
//
// Covered: a line or branch point counted at least once; a toggle point (one
// a bit, every signal of every instance) counted at least twice in one run,
// so that the bit rose and fell.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coverage_counts.hpp"

namespace lobefx::cosim {

struct CoveragePoint {
  std::string kind;     // line | branch | toggle
  std::string hier;     // the instance: the model, the top, the path (lobefx.lobefx_top.u_q.u_out)
  std::string module;   // its module (lobefx_pipe)
  std::string file;     // the source file's name (lobefx_pipe.sv)
  int line = 0;
  std::string comment;  // toggle: the signal and bit (d_q[3]); line: block; branch: if, else
  std::uint64_t count = 0;
  bool covered() const { return count >= (kind == "toggle" ? 2u : 1u); }
  // What a waiver names: "toggle lobefx.lobefx_top.u_q.q[2]",
  // "line lobefx.lobefx_top.u_q lobefx_stage_q.sv:40 block".
  std::string id() const;
  // The id and where it is: "... (lobefx_stage_q.sv:40)" for toggles.
  std::string hole() const;
};
// The points of the records: std::runtime_error naming a record that is not
// Verilator's (no type, file or line).
std::vector<CoveragePoint> parse_points(const std::map<std::string, std::uint64_t>& records);

// coverage_waivers.txt: a waiver a line, "UNIT POINT-ID -- REASON" (UNIT: a
// named configuration, scene:STEM of a scene file, rtl:TOP of cosim --rtl,
// or * for every unit; POINT-ID may hold '*', any text); '#' starts a comment. std::runtime_error naming the file, the line and
// what is wrong (no reason, an unknown kind, a waiver given twice).
struct Waiver {
  std::string unit, point, reason;
  int line = 0;
};
std::vector<Waiver> read_waivers(const std::string& path);
std::string default_waiver_file();  // the source tree's sim/cosim/coverage_waivers.txt

struct CoverageFigures {
  std::uint64_t points = 0, covered = 0, constant = 0, waived = 0;
  // covered over the points neither proven constant nor waived (100 when there are none)
  double pct() const;
};
struct StageCoverage {
  std::string name;    // the top's instance (u_q), or "top" for the top's own points
  std::string module;  // its module (lobefx_stage_q)
  CoverageFigures line, branch, toggle;
  std::uint64_t holes = 0;
};
struct CoverageSummary {
  std::string unit;  // what waivers name it by
  std::string dir, dat, info, html;  // the report's directory and files ("" html: not written)
  std::string waiver_file;
  std::uint64_t runs = 0;  // verilated model instances whose counts are in
  CoverageFigures line, branch, toggle;
  std::vector<StageCoverage> stages;  // in the order of the top's instances (order_stages)
  std::vector<std::string> holes;     // CoveragePoint::hole() of each
  std::vector<std::string> waived;    // "<id> -- <the waiver's reason> [<the waived point of its net>]"
  std::vector<std::string> constant;  // "<id> -- <how Yosys proves it>"
  // Waivers of this unit whose point is covered or does not exist: a waiver
  // must name a point that is there and constant.
  std::vector<std::string> stale_waivers;
  bool closed() const { return holes.empty() && stale_waivers.empty(); }
};
// What Yosys found about the uncovered toggle points (coverage_constants.hpp).
struct ToggleNets {
  std::map<std::string, std::string> constant;  // point id -> how it is proven constant
  // point id -> its net: the names of one net (a signal and the ports it
  // passes through, its registers' outputs) are one point of the design, and
  // a waiver of one of them waives them all.
  std::map<std::string, std::string> net;
};
// The figures of the points, with the bits proven constant and the unit's
// waivers applied (no files).
CoverageSummary summarize_coverage(const std::vector<CoveragePoint>& points, const std::string& unit,
                                   const std::vector<Waiver>& waivers, const ToggleNets& nets = {});
// The stages in the order the top instantiates them (the text of its
// module in rtl_dir's sources, lobefx.f), the top's own points and
// instances not found there last; summarize_coverage leaves them in the
// records' order.
void order_stages(std::vector<StageCoverage>& stages, const std::string& rtl_dir, const std::string& top);
// Writes dir/coverage.dat (the counts merged; source paths rtl_dir/<file>),
// dir/coverage.info (verilator_coverage --write-info), dir/html/ (genhtml,
// when html), dir/yosys/ (the constant bits' proofs) and dir/coverage.json
// (the summary, with every constant and waived point), and returns the
// summary. std::runtime_error naming the tool or file that failed.
CoverageSummary write_coverage_report(const CoverageCounts& counts, const std::string& dir, const std::string& rtl_dir,
                                      const std::string& top, const std::string& unit, const std::string& waiver_file,
                                      bool html = true);
// The figures, per stage, the holes and the stale waivers; with detail also
// the constant and waived points.
nlohmann::ordered_json coverage_json(const CoverageSummary& s, bool detail = false);

}  // namespace lobefx::cosim
