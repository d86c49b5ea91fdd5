// The RTL of every unit lobefx emits lints and synthesises clean: each named
// configuration, the built-in scene's plan and every example scene's plan
// (sim/scenes/*.toml, read when the tests are listed: a new scene is covered
// without a change here). Verilator --lint-only -Wall on the emitted folder's
// lobefx.f; Yosys `synth` with no warning and no latch for the named
// configurations (sim/synth/yosys_synth.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "example_scenes.hpp"
#include "cli/unit_rtl.hpp"
#include "hdl_files.hpp"
#include "runtime_build_config.hpp"  // LOBEFX_RT_VERILATOR: the Verilator this build uses
#include "tool.hpp"
#include "file_text.hpp"

namespace lobefx {
namespace {

using testing_files::file_text;

namespace fs = std::filesystem;

struct Unit {
  std::string name;    // test name part
  std::string scene;   // a scene file, or "" for the built-in scene
  std::string config;  // a named configuration, or ""
};

std::vector<Unit> units() {
  std::vector<Unit> v;
  for (const auto& n : rtl_config_names()) v.push_back({"config_" + n, "", n});
  v.push_back({"scene_builtin", "", ""});
  for (const auto& p : testing_files::example_scene_files())
    v.push_back({testing_files::scene_test_name(p), p.string(), ""});
  return v;
}

// The unit's RTL emitted into a fresh folder; its files, package first.
std::vector<std::string> emit(const Unit& u, const fs::path& dir) {
  fs::remove_all(dir);
  cli::write_rtl_dir(cli::choose_unit(u.scene, u.config), dir.string());
  return hdl_sources(dir.string());
}

std::vector<Unit> named_units() {
  std::vector<Unit> v;
  for (const auto& u : units())
    if (!u.config.empty()) v.push_back(u);
  return v;
}

class RtlOf : public ::testing::TestWithParam<Unit> {};
class RtlOfNamed : public ::testing::TestWithParam<Unit> {};

TEST_P(RtlOf, LintsCleanUnderVerilatorWall) {
  const fs::path dir = fs::temp_directory_path() / ("lobefx_lint_" + GetParam().name);
  const auto files = emit(GetParam(), dir);
  ASSERT_EQ(fs::path(files.front()).filename(), "lobefx_cfg_pkg.sv");
  std::vector<std::string> argv = {LOBEFX_RT_VERILATOR, "--lint-only", "-Wall", "--top-module", "lobefx_top"};
  argv.insert(argv.end(), files.begin(), files.end());
  const std::string log = (dir / "lint.log").string();
  const auto r = synth::run_tool(argv, log, 300);
  EXPECT_EQ(r.exit_code, 0) << r.command << "\n" << file_text(log);
  EXPECT_EQ(file_text(log), "") << "Verilator -Wall said something";
  fs::remove_all(dir);
}

// (The plans' synthesis: test_synth, against the cost model.)
TEST_P(RtlOfNamed, SynthesisesWithoutWarningOrLatch) {
  const fs::path dir = fs::temp_directory_path() / ("lobefx_yosys_" + GetParam().name);
  const auto files = emit(GetParam(), dir);
  std::vector<std::string> argv = {"bash", LOBEFX_YOSYS_SYNTH_SH};
  argv.insert(argv.end(), files.begin(), files.end());
  const std::string log = (dir / "yosys.log").string();
  const auto r = synth::run_tool(argv, log, 1800);
  EXPECT_EQ(r.exit_code, 0) << r.command << "\n" << file_text(log);
  EXPECT_NE(file_text(log).find("yosys_synth: clean"), std::string::npos) << file_text(log);
  fs::remove_all(dir);
}

std::string unit_name(const ::testing::TestParamInfo<Unit>& i) { return i.param.name; }
INSTANTIATE_TEST_SUITE_P(Every, RtlOf, ::testing::ValuesIn(units()), unit_name);
INSTANTIATE_TEST_SUITE_P(Every, RtlOfNamed, ::testing::ValuesIn(named_units()), unit_name);

}  // namespace
}  // namespace lobefx
