// lobefx equiv (sim/synth/equiv.hpp): a pipelined unit proven equivalent to
// its natural depth by Yosys, for three plans; one operator changed in the
// pipelined copy is not; a unit at its natural depth is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "equiv.hpp"

namespace {

namespace fs = std::filesystem;
using lobefx::testing_cli::run;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_equiv_" + name);
  fs::remove_all(d);
  return d;
}

void expect_proven(const std::string& config, const std::string& mhz) {
  const fs::path d = fresh_dir(config + mhz);
  const auto r = run({"equiv", "--config", config, "--clock-mhz", mhz, "--out", d.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["equivalent"].get<bool>());
  EXPECT_TRUE(j["base_holds"].get<bool>());
  EXPECT_GT(j["pipelined_latency"].get<int>(), j["natural_latency"].get<int>());
  EXPECT_GT(j["equiv_cells"].get<int>(), 0);
  EXPECT_EQ(j["proven"], j["equiv_cells"]);
  EXPECT_TRUE(j["unproven"].empty());
  ::testing::Test::RecordProperty("seconds", std::to_string(j["seconds"].get<double>()));
  fs::remove_all(d);
}

TEST(Equiv, NarrowPipelinedTo200MHz) { expect_proven("narrow", "200"); }
TEST(Equiv, NarrowPipelinedTo400MHz) { expect_proven("narrow", "400"); }  // skid buffers, sliced multipliers
TEST(Equiv, NarrowPipelinedTo300MHz) { expect_proven("narrow", "300"); }

// The pipelined copy's stage 1 with one operator changed (d2 = nz + hz, not
// nz - hz): the proof fails, naming output bits it cannot prove.
TEST(Equiv, FailsOnAOneOperatorChange) {
  const fs::path d = fresh_dir("mutant");
  auto r = run({"emit-rtl", "--config", "narrow", "--out", (d / "natural").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  r = run({"emit-rtl", "--config", "narrow", "--clock-mhz", "200", "--out", (d / "pipelined").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path q = d / "pipelined" / "lobefx_stage_q.sv";
  std::stringstream s;
  s << std::ifstream(q).rdbuf();
  std::string text = s.str();
  const std::string from = "{nz[B-1], nz} - {hz[B-1], hz}", to = "{nz[B-1], nz} + {hz[B-1], hz}";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(q) << text;
  const auto e = lobefx::synth::prove_equivalent((d / "natural").string(), (d / "pipelined").string(), d.string());
  EXPECT_FALSE(e.equivalent);
  EXPECT_FALSE(e.base_holds);  // a counterexample from reset
  EXPECT_FALSE(e.unproven.empty());
  EXPECT_LT(e.proven, e.equiv_cells);
  fs::remove_all(d);
}

TEST(Equiv, RefusesAUnitAtItsNaturalDepth) {
  const fs::path d = fresh_dir("natural");
  const auto r = run({"equiv", "--config", "narrow", "--out", d.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("natural depth"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "natural"));
  fs::remove_all(d);
}

}  // namespace
