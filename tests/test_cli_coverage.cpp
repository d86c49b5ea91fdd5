// lobefx cosim --coverage on every named configuration and example scene:
// 100 % line and branch, 100 % toggle but for the bits Yosys proves
// constant and those sim/cosim/coverage_waivers.txt excuses (each with its
// reason); a hole, or a waiver that does not hold, fails the unit's test
// by name. The vectors: the directed corners, random ones, input gaps and
// back-pressure (cosim --directed --stall 0.2 --gap 0.1).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "file_text.hpp"

namespace {

namespace fs = std::filesystem;
using lobefx::testing_cli::run;
using J = nlohmann::json;

struct Unit {
  std::string name;
  std::vector<std::string> flags;
  std::string vectors;  // random ones, after the corners
};

std::string scene(const std::string& stem) { return std::string(LOBEFX_SCENE_DIR) + "/" + stem + ".toml"; }

std::string lines_of(const J& a) {
  std::string s;
  for (const auto& x : a) s += "  " + x.get<std::string>() + "\n";
  return s;
}

void expect_closed(const Unit& u) {
  const fs::path dir = fs::temp_directory_path() / ("lobefx_test_cli_coverage_" + u.name);
  fs::remove_all(dir);
  std::vector<std::string> args = {"cosim"};
  args.insert(args.end(), u.flags.begin(), u.flags.end());
  for (const std::string& a : {std::string("--directed"), std::string("--stall"), std::string("0.2"),
                               std::string("--gap"), std::string("0.1"), std::string("--vectors"), u.vectors,
                               std::string("--coverage"), dir.string(), std::string("--json")})
    args.push_back(a);
  const auto r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const J j = J::parse(r.out);
  ASSERT_TRUE(j.contains("coverage")) << r.out;
  const J& c = j["coverage"];
  EXPECT_EQ(c["holes"].size(), 0u) << u.name << ": coverage holes:\n" << lines_of(c["holes"]);
  EXPECT_EQ(c["stale_waivers"].size(), 0u) << u.name << ": waivers that do not hold:\n" << lines_of(c["stale_waivers"]);
  EXPECT_EQ(c["line_pct"], 100.0) << u.name;
  EXPECT_EQ(c["branch_pct"], 100.0) << u.name;
  EXPECT_EQ(c["toggle_pct"], 100.0) << u.name;
  EXPECT_EQ(c["closed"], true) << u.name;
  EXPECT_GT(c["line_points"].get<int>(), 0) << u.name;
  EXPECT_GT(c["branch_points"].get<int>(), 0) << u.name;
  // Per stage, the stage 1 instance first; the report's files are there.
  ASSERT_FALSE(c["stages"].empty());
  EXPECT_EQ(c["stages"][0]["name"], "u_q") << c["stages"][0];
  EXPECT_EQ(c["stages"][0]["module"], "lobefx_stage_q");
  for (const char* f : {"coverage.dat", "coverage.info", "coverage.json", "html/index.html"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(J::parse(lobefx::testing_files::file_text(dir / "coverage.json"))["holes"], c["holes"]);
  fs::remove_all(dir);
}

// The unit's name in the test's name and in CTest's list.
void PrintTo(const Unit& u, std::ostream* os) { *os << u.name; }

class EveryUnit : public ::testing::TestWithParam<Unit> {};
TEST_P(EveryUnit, CoverageClosed) { expect_closed(GetParam()); }

std::string name_of(const ::testing::TestParamInfo<Unit>& i) {
  std::string n = i.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

// (All slow: each unit's coverage build and Yosys's proofs take minutes.)
INSTANTIATE_TEST_SUITE_P(Coverage, EveryUnit,
                         ::testing::Values(Unit{"narrow", {"--config", "narrow"}, "20000"},
                                           Unit{"minimal", {"--config", "minimal"}, "20000"},
                                           Unit{"default", {"--config", "default"}, "20000"},
                                           Unit{"blinn", {"--scene", scene("blinn")}, "20000"},
                                           Unit{"extreme", {"--scene", scene("extreme")}, "20000"},
                                           Unit{"glossmap", {"--scene", scene("glossmap")}, "20000"},
                                           Unit{"glossmap_mixed", {"--scene", scene("glossmap-mixed")}, "20000"},
                                           Unit{"glossy", {"--scene", scene("glossy")}, "20000"},
                                           Unit{"lut", {"--scene", scene("lut")}, "20000"},
                                           Unit{"mixed", {"--scene", scene("mixed")}, "20000"},
                                           Unit{"tuned", {"--scene", scene("tuned")}, "20000"}),
                         name_of);

// run --coverage: step 3 on the scene's coverage unit, the report in
// DIR/coverage/ (closed like cosim's), its summary in summary.json's
// "coverage" and on the screen, the files named where the run keeps them.
TEST(CoverageRunSlow, RunWritesTheReportIntoItsCoverageFolder) {
  const fs::path root = fs::temp_directory_path() / "lobefx_test_cli_coverage_run";
  fs::remove_all(root);
  const fs::path rep = root / "rep", cov = rep / "coverage";
  const auto r = run({"run", scene("glossy"), "--no-synth", "--coverage", "--out", rep.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("coverage: line 100 %, branch 100 %, toggle 100 % (0 holes"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("line 100 %, branch 100 %, toggle 100 % (0 holes; " + (cov / "html" / "index.html").string()),
            std::string::npos)
      << r.out;
  for (const char* f : {"coverage.info", "html/index.html"}) EXPECT_TRUE(fs::exists(cov / f)) << f;
  const J c = J::parse(lobefx::testing_files::file_text(cov / "coverage.json"));
  EXPECT_EQ(c["unit"], "scene:glossy");
  EXPECT_EQ(c["closed"], true) << lines_of(c["holes"]) << lines_of(c["stale_waivers"]);
  EXPECT_EQ(c["info"], (cov / "coverage.info").string());
  EXPECT_EQ(c["html"], (cov / "html" / "index.html").string());
  const J s = J::parse(lobefx::testing_files::file_text(rep / "summary.json"));
  EXPECT_EQ(s["cosim"]["mismatches"], 0);
  ASSERT_TRUE(s.contains("coverage")) << s.dump(2);
  for (const char* k : {"unit", "line_pct", "branch_pct", "toggle_pct", "closed", "stages", "holes", "info", "html"})
    EXPECT_EQ(s["coverage"][k], c[k]) << k;
  EXPECT_FALSE(s["coverage"].contains("waived"));  // the detail is in coverage.json
  EXPECT_EQ(s["coverage"]["stages"][0]["name"], "u_q");
  fs::remove_all(root);
}

// --coverage needs a directory; --coverage-waivers needs --coverage; a
// waiver list with a bad line is named before anything runs long.
TEST(CoverageCli, BadFlagsAndABadWaiverListAreNamed) {
  EXPECT_NE(run({"cosim", "--config", "narrow", "--coverage", ""}).code, 0);
  EXPECT_NE(run({"cosim", "--config", "narrow", "--coverage-waivers", "x.txt"}).code, 0);
  const fs::path dir = fs::temp_directory_path() / "lobefx_test_cli_coverage_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "w.txt") << "narrow toggle x\n";
  const auto r = run({"cosim", "--config", "narrow", "--vectors", "10", "--coverage", (dir / "cov").string(),
                      "--coverage-waivers", (dir / "w.txt").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir / "w.txt").string() + ":1: a waiver needs its reason"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
