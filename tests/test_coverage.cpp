// Coverage of the RTL (sim/cosim/coverage.hpp): Verilator's records read,
// runs added up, the waiver list read with its errors named, and the
// summary: holes by name, bits proven constant and waived excluded, a
// waiver that names a covered point or excuses nothing reported; on the
// narrow unit verilated with coverage, a bit that the vectors hold constant
// is a hole by name (Yosys does not excuse it: it is an input).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "coverage.hpp"
#include "coverage_constants.hpp"
#include "random_vectors.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_coverage_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A record as Verilator writes it: \001key\002value fields.
std::string record(const std::string& page, const std::string& file, int line, const std::string& comment,
                   const std::string& hier) {
  auto f = [](const std::string& k, const std::string& v) { return "\001" + k + "\002" + v; };
  return f("f", file) + f("l", std::to_string(line)) + f("page", page) + f("o", comment) + f("h", hier);
}

CoveragePoint toggle(const std::string& hier, const std::string& sig, std::uint64_t count) {
  CoveragePoint p;
  p.kind = "toggle";
  p.hier = hier;
  p.module = "lobefx_stage_q";
  p.file = "lobefx_stage_q.sv";
  p.line = 10;
  p.comment = sig;
  p.count = count;
  return p;
}

TEST(CoveragePoints, VerilatorsRecordsAreRead) {
  const std::map<std::string, std::uint64_t> recs = {
      {record("v_toggle/lobefx_pipe", "/x/rtl/lobefx_pipe.sv", 24, "d_q[3]", "lobefx.lobefx_top.u_q.u_out"), 7},
      {record("v_line/lobefx_stage_q", "/x/rtl/lobefx_stage_q.sv", 40, "block", "lobefx.lobefx_top.u_q"), 0},
      {record("v_branch/lobefx_stage_q", "/x/rtl/lobefx_stage_q.sv", 41, "else", "lobefx.lobefx_top.u_q"), 1},
      {record("v_user/lobefx_top", "/x/rtl/lobefx_top.sv", 3, "cover", "lobefx.lobefx_top"), 1},  // not a kind counted
  };
  auto pts = parse_points(recs);
  ASSERT_EQ(pts.size(), 3u);
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.kind < b.kind; });
  EXPECT_EQ(pts[0].id(), "branch lobefx.lobefx_top.u_q lobefx_stage_q.sv:41 else");
  EXPECT_TRUE(pts[0].covered());
  EXPECT_EQ(pts[1].id(), "line lobefx.lobefx_top.u_q lobefx_stage_q.sv:40 block");
  EXPECT_FALSE(pts[1].covered());
  EXPECT_EQ(pts[2].hole(), "toggle lobefx.lobefx_top.u_q.u_out.d_q[3] (lobefx_pipe.sv:24)");
  EXPECT_EQ(pts[2].module, "lobefx_pipe");
  EXPECT_TRUE(pts[2].covered());
  EXPECT_FALSE(toggle("lobefx.lobefx_top", "x", 1).covered());  // rose, never fell
  EXPECT_THROW(parse_points({{"\001f\002a.sv", 1}}), std::runtime_error);
}

// Lines add up over runs; a toggle is the most of one run: a bit that rose
// once in each of two runs never fell.
TEST(CoverageCounts, RunsAddUpAndABadFileIsKept) {
  const fs::path d = temp_dir("counts");
  CoverageCounts c((d / "runs").string());
  const std::string line = record("v_line/m", "m.sv", 1, "block", "lobefx.t");
  const std::string bit = record("v_toggle/m", "m.sv", 2, "x[0]", "lobefx.t");
  for (int run = 0; run < 2; ++run) {
    const std::string f = c.scratch_file();
    std::ofstream(f) << "# SystemC::Coverage-3\nC '" << line << "' " << run + 2 << "\nC '" << bit << "' 1\n";
    c.add_file(f);
    EXPECT_FALSE(fs::exists(f));
  }
  EXPECT_EQ(c.runs(), 2u);
  const auto pts = c.points();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts.at(line), 5u);
  EXPECT_EQ(pts.at(bit), 1u);
  EXPECT_FALSE(parse_points({{bit, pts.at(bit)}})[0].covered());
  EXPECT_EQ(c.error(), "");
  c.add_file((d / "missing.dat").string());
  EXPECT_NE(c.error().find("missing.dat"), std::string::npos) << c.error();
  fs::remove_all(d);
}

TEST(CoverageWaivers, BadLinesAreNamedWithFileAndLine) {
  const fs::path d = temp_dir("waivers");
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"narrow toggle lobefx.lobefx_top.in_n[0]\n", ":1: a waiver needs its reason"},
      {"# a comment\n\nnarrow toggle x -- \n", ":3: a waiver needs its reason"},
      {"narrow wiggle x -- why\n", ":1: the point's kind is \"wiggle\"; allowed: toggle, line, branch"},
      {"narrow toggle x -- a\nnarrow toggle x -- b\n", ":2: the waiver narrow toggle x is given twice"},
      {"narrow -- why\n", ":1: expected UNIT POINT -- REASON"},
  };
  for (const Case& c : cases) {
    const fs::path f = d / "w.txt";
    std::ofstream(f) << c.text;
    try {
      read_waivers(f.string());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(f.string() + c.expect), std::string::npos) << e.what();
    }
  }
  std::ofstream(d / "ok.txt") << "# c\n* toggle *.r_rom[*] -- the table  # trailing\nnarrow toggle a.b[1] -- why\n";
  const auto w = read_waivers((d / "ok.txt").string());
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].unit, "*");
  EXPECT_EQ(w[0].point, "toggle *.r_rom[*]");
  EXPECT_EQ(w[0].reason, "the table");
  EXPECT_EQ(w[1].line, 3);
  EXPECT_THROW(read_waivers((d / "none.txt").string()), std::runtime_error);
  // The project's list reads.
  EXPECT_FALSE(read_waivers(default_waiver_file()).empty());
  fs::remove_all(d);
}

TEST(CoverageSummary, HolesByNameConstantsAndWaiversApart) {
  const std::string q = "lobefx.lobefx_top.u_q";
  const std::vector<CoveragePoint> pts = {
      toggle(q, "a[0]", 5),                          // covered
      toggle(q, "b[0]", 0),                          // proven constant
      toggle(q, "c[0]", 1),                          // waived
      toggle(q + ".u_out", "in_data[4]", 0),         // the net of c[0]: waived with it
      toggle(q, "d[2]", 0),                          // a hole
      toggle("lobefx.lobefx_top.g_angle.u_angle", "r_rom[3][1]", 1),  // waived by a glob
      toggle("lobefx.lobefx_top", "in_nx[0]", 9),    // covered, the top's own
  };
  ToggleNets nets;
  nets.constant["toggle " + q + ".b[0]"] = "tied to 0 (Yosys)";
  nets.net["toggle " + q + ".c[0]"] = "17";
  nets.net["toggle " + q + ".u_out.in_data[4]"] = "17";
  nets.net["toggle " + q + ".d[2]"] = "18";
  const std::vector<Waiver> w = {{"narrow", "toggle " + q + ".c[0]", "c is constant", 1},
                                 {"*", "toggle *.r_rom[*]", "the table", 2},
                                 {"minimal", "toggle " + q + ".d[2]", "another unit's", 3}};
  const CoverageSummary s = summarize_coverage(pts, "narrow", w, nets);
  ASSERT_EQ(s.holes.size(), 1u);
  EXPECT_EQ(s.holes[0], "toggle " + q + ".d[2] (lobefx_stage_q.sv:10)");
  EXPECT_EQ(s.toggle.points, 7u);
  EXPECT_EQ(s.toggle.covered, 2u);
  EXPECT_EQ(s.toggle.constant, 1u);
  EXPECT_EQ(s.toggle.waived, 3u);
  EXPECT_DOUBLE_EQ(s.toggle.pct(), 100.0 * 2 / 3);
  EXPECT_TRUE(s.stale_waivers.empty());
  EXPECT_FALSE(s.closed());
  ASSERT_EQ(s.waived.size(), 3u);
  EXPECT_NE(std::find(s.waived.begin(), s.waived.end(),
                      "toggle " + q + ".u_out.in_data[4] -- c is constant [the net of toggle " + q + ".c[0]]"),
            s.waived.end());
  ASSERT_EQ(s.stages.size(), 3u);  // u_q, g_angle.u_angle (as u_angle), top
  EXPECT_EQ(s.stages[0].name, "u_q");
  EXPECT_EQ(s.stages[0].holes, 1u);
  EXPECT_EQ(s.stages[1].name, "u_angle");
  EXPECT_EQ(s.stages[2].name, "top");
  const auto j = coverage_json(s);
  for (const char* k : {"line_pct", "toggle_pct", "branch_pct", "stages", "holes"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["stages"][0]["name"], "u_q");

  // A waiver that names a covered point is wrong; one of this unit's that
  // excuses nothing is stale.
  const std::vector<Waiver> bad = {{"narrow", "toggle " + q + ".a[0]", "wrong", 4},
                                   {"narrow", "toggle " + q + ".b[0]", "proven anyway", 5}};
  const CoverageSummary t = summarize_coverage(pts, "narrow", bad, nets);
  ASSERT_EQ(t.stale_waivers.size(), 2u);
  EXPECT_NE(t.stale_waivers[0].find("a[0] is covered (count 5)"), std::string::npos) << t.stale_waivers[0];
  EXPECT_NE(t.stale_waivers[1].find("(line 5): excuses no point"), std::string::npos) << t.stale_waivers[1];
  EXPECT_FALSE(t.closed());
}

// The stages in the order the top instantiates them (a module before the
// top, with an instance of its own, does not count), the top's own points
// and an instance the top does not have last, as they came.
TEST(CoverageStages, InTheOrderOfTheTopsInstances) {
  const fs::path d = temp_dir("order");
  std::ofstream(d / "lobefx.f") << "sub.sv\ntop.sv\n";
  std::ofstream(d / "sub.sv") << "module sub;\n  leaf u_a ();\nendmodule\n";
  std::ofstream(d / "top.sv") << "module t;\n  sub u_b ();\n  if (1) begin : g_x\n    sub u_a(\n    );\n  end\nendmodule\n";
  std::vector<StageCoverage> st(4);
  for (std::size_t i = 0; i < st.size(); ++i) st[i].name = std::vector<std::string>{"top", "u_a", "u_gone", "u_b"}[i];
  order_stages(st, d.string(), "t");
  std::vector<std::string> names;
  for (const auto& x : st) names.push_back(x.name);
  EXPECT_EQ(names, (std::vector<std::string>{"u_b", "u_a", "top", "u_gone"}));
  fs::remove_all(d);
}

// narrow's unit with coverage, its vectors with hz's sign bit held 0 and no
// garbage between them: that input bit never toggles, and neither Yosys
// (it is an input) nor a waiver excuses it: a hole by name, and the report
// is not closed. And a waiver taken out of the list: the points it excused
// are holes by name.
TEST(CoverageNarrow, AHeldInputBitAndARemovedWaiverAreHolesByName) {
  VerilateOptions o;
  o.coverage = true;
  const auto u = named_unit("narrow", o);
  ASSERT_TRUE(u->coverage());
  const fs::path d = temp_dir("held");
  CoverageCounts counts((d / "runs").string());
  u->collect_coverage(&counts);
  auto h = u->make_harness();
  const UnitModel& m = h->model();
  const int top = m.config().input_bits - 1;
  std::vector<Vector> vs = directed_vectors(m);
  for (std::uint64_t i = 0; i < 20000; ++i) vs.push_back(random_vector(m, 3, i));
  for (auto& v : vs) v.in[5] &= (std::int64_t{1} << top) - 1;  // hz >= 0: its sign bit 0
  RunOptions ro;
  ro.garbage = false;
  ro.stall = 0.2;
  ro.gap = 0.1;
  const RunResult r = h->run(list_source(vs), ro);
  u->collect_coverage(nullptr);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(counts.runs(), 1u);

  const std::vector<CoveragePoint> pts = parse_points(counts.points());
  std::vector<CoveragePoint> toggles;
  std::copy_if(pts.begin(), pts.end(), std::back_inserter(toggles), [](const auto& p) { return p.kind == "toggle"; });
  const ToggleNets nets = analyse_toggles(u->dir() + "/rtl", u->top(), toggles, (d / "yosys").string());
  EXPECT_FALSE(nets.constant.empty());
  const std::vector<Waiver> all = read_waivers(default_waiver_file());
  const CoverageSummary s = summarize_coverage(pts, "narrow", all, nets);
  auto has = [](const std::vector<std::string>& v, const std::string& prefix) {
    return std::any_of(v.begin(), v.end(), [&](const std::string& x) { return x.rfind(prefix, 0) == 0; });
  };
  const std::string held = "toggle lobefx.lobefx_top.in_hz[" + std::to_string(top) + "] (";
  EXPECT_TRUE(has(s.holes, held)) << held;
  EXPECT_TRUE(has(s.holes, "toggle lobefx.lobefx_top.u_q.hz[" + std::to_string(top) + "] ("));  // its net
  EXPECT_FALSE(s.closed());
  EXPECT_LT(s.toggle.pct(), 100.0);

  std::vector<Waiver> fewer;
  std::copy_if(all.begin(), all.end(), std::back_inserter(fewer),
               [](const Waiver& w) { return w.point != "toggle *.mat_rom[*]"; });
  ASSERT_EQ(fewer.size() + 1, all.size());
  const CoverageSummary t = summarize_coverage(pts, "narrow", fewer, nets);
  const std::string word = "toggle lobefx.lobefx_top.u_q.mat_rom[";
  EXPECT_FALSE(has(s.holes, word));
  EXPECT_TRUE(has(t.holes, word)) << "the material table's words are not holes without their waiver";
  EXPECT_EQ(t.holes.size(), s.holes.size() + (s.toggle.waived - t.toggle.waived));
  fs::remove_all(d);
}

}  // namespace
}  // namespace lobefx::cosim
