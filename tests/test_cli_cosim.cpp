// `lobefx cosim` and `lobefx emit-rtl`, in-process: their public keys, flags
// and files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli_runner.hpp"
#include "file_text.hpp"

namespace {

using lobefx::testing_cli::Result;
using lobefx::testing_cli::run;

const char* kKeys[] = {"vectors", "mismatches", "lost", "extra", "latency_cycles",
                       "cycles", "throughput", "vectors_per_second"};

TEST(CliCosim, JsonKeys) {
  const Result r = run({"cosim", "--config", "narrow", "--vectors", "3000", "--seed", "9",
                        "--stall", "0.2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : kKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["vectors"], 3000);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["lost"], 0);
  EXPECT_EQ(j["extra"], 0);
  EXPECT_EQ(j["latency_cycles"], 7);  // narrow: 4 + (k_max - 1) + normalise
  EXPECT_EQ(j["seed"], 9);
  EXPECT_GT(j["throughput"].get<double>(), 0.5);
  EXPECT_LT(j["throughput"].get<double>(), 1.0);
}

TEST(CliCosim, TextKeysAndJobs) {
  const Result r = run({"cosim", "--config", "minimal", "--vectors", "4000", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* k : kKeys) EXPECT_NE(r.out.find(std::string(k) + " = "), std::string::npos) << k;
  EXPECT_NE(r.out.find("vectors = 4000\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("latency_cycles = 5\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed = 1"), std::string::npos) << r.out;
}

// The default lengths are sized in time and say so (cosim and run's co-simulation).
TEST(CliCosim, DefaultLengthsAreStatedInTheHelp) {
  for (const char* cmd : {"cosim", "run"}) {
    const Result h = run({cmd, "--help"});
    EXPECT_EQ(h.code, 0) << h.err;
    const std::string all = h.out + h.err;
    EXPECT_NE(all.find("=4194304"), std::string::npos) << all;
    EXPECT_NE(all.find("the default takes about a second"), std::string::npos) << all;
  }
}

// The text output names the stage scoreboard's counts too.
TEST(CliCosim, TextNamesTheStageScoreboard) {
  const Result r = run({"cosim", "--config", "narrow", "--vectors", "2000", "--directed"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("stage_mismatches = 0\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("output_mismatches = 0\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stages_checked = true\n"), std::string::npos) << r.out;
  const Result j = run({"cosim", "--config", "narrow", "--vectors", "2000", "--directed", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const auto js = nlohmann::json::parse(j.out);
  std::uint64_t kinds = 0;
  for (const auto& [k, v] : js["directed_kinds"].items()) kinds += v.get<std::uint64_t>();
  EXPECT_EQ(kinds, js["directed_vectors"].get<std::uint64_t>());
  for (const char* k : {"corner", "rounding_half", "rounding_below_half", "interval_start", "interval_end",
                        "clamp_inside", "clamp_outside"})
    EXPECT_GT(js["directed_kinds"][k].get<std::uint64_t>(), 0u) << k;
}

TEST(CliCosim, TraceFile) {
  const auto f = (std::filesystem::temp_directory_path() / "lobefx_cli_cosim.fst").string();
  std::filesystem::remove(f);
  const Result r = run({"cosim", "--config", "narrow", "--vectors", "200", "--trace", f});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(f));
  EXPECT_GT(std::filesystem::file_size(f), 100u);
  std::filesystem::remove(f);
}

TEST(CliCosim, BadInput) {
  EXPECT_NE(run({"cosim", "--config", "nosuch", "--vectors", "10"}).code, 0);
  EXPECT_NE(run({"cosim", "--stall", "1.5"}).code, 0);
  EXPECT_NE(run({"cosim", "--jobs", "0"}).code, 0);
  EXPECT_NE(run({"cosim", "--vectors", "0"}).code, 0);
  // A scene that is not there, or one with a bad key: named, exit code 1.
  const Result missing = run({"cosim", "--scene", "/nonexistent.toml"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("/nonexistent.toml"), std::string::npos) << missing.err;
  const auto bad = std::filesystem::temp_directory_path() / "lobefx_test_cosim_bad.toml";
  std::ofstream(bad) << "[unit]\nouput_bits = 12\n";
  const Result typo = run({"cosim", "--scene", bad.string()});
  EXPECT_EQ(typo.code, 1);
  EXPECT_NE(typo.err.find("did you mean 'output_bits'"), std::string::npos) << typo.err;
  std::filesystem::remove(bad);
  // A scene and a configuration at once: refused.
  EXPECT_NE(run({"cosim", "--scene", "x.toml", "--config", "narrow"}).code, 0);
}

// Every count is capped, so no flag asks for a run that does not end: 2^64-1
// vectors is refused at once, with the limit.
TEST(CliCosim, CountsAreCappedAndSeedsTakenAsTyped) {
  const Result huge = run({"cosim", "--config", "minimal", "--vectors", "18446744073709551615"});
  EXPECT_NE(huge.code, 0);
  EXPECT_NE(huge.err.find("--vectors = 18446744073709551615 is out of range; allowed: a whole number in [1, 1000000000000]"),
            std::string::npos)
      << huge.err;
  EXPECT_TRUE(huge.out.empty()) << huge.out;
  // -1 and 2^64 are refused, not wrapped or clamped to 2^64-1; 2^64-1 itself is a seed.
  for (const char* seed : {"-1", "18446744073709551616"}) {
    const Result r = run({"cosim", "--config", "minimal", "--vectors", "10", "--seed", seed});
    EXPECT_NE(r.code, 0) << seed;
    EXPECT_NE(r.err.find(std::string("--seed = ") + seed + " is out of range"), std::string::npos) << r.err;
  }
  const Result top = run({"cosim", "--config", "minimal", "--vectors", "010", "--seed", "18446744073709551615", "--json"});
  ASSERT_EQ(top.code, 0) << top.err;
  const auto j = nlohmann::json::parse(top.out);
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 18446744073709551615u);
  EXPECT_EQ(j["vectors"], 10);  // decimal, not octal 8
}

TEST(CliCosim, SceneUnitVerilatedAtRunTime) {
  const Result r = run({"cosim", "--scene", std::string(LOBEFX_SCENE_DIR) + "/glossy.toml", "--vectors",
                        "3000", "--directed", "--stall", "0.2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"], "scene");
  EXPECT_GT(j["vectors"], 3000);  // the directed corners first
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["busy_cycles"].get<long long>(),
            j["vectors"].get<long long>() + j["latency_cycles"].get<long long>() + j["blocked_cycles"].get<long long>())
      << "one job, no input gaps: every cycle accounted for";
}

TEST(CliEmitRtl, WritesPackageAndTables) {
  const auto d = std::filesystem::temp_directory_path() / "lobefx_cli_emit_rtl";
  std::filesystem::remove_all(d);
  const Result r = run({"emit-rtl", "--config", "minimal", "--out", d.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"lobefx_cfg_pkg.sv", "lobefx_r.memh", "lobefx_c.memh", "lobefx_mat.memh"})
    EXPECT_TRUE(std::filesystem::exists(d / f)) << f;
  const std::string pkg = lobefx::testing_files::file_text(d / "lobefx_cfg_pkg.sv");
  EXPECT_NE(pkg.find("package lobefx_cfg_pkg;"), std::string::npos);
  EXPECT_NE(pkg.find("localparam bit NORMALISE = 1'b0;"), std::string::npos);
  EXPECT_NE(pkg.find("localparam bit CHORD = 1'b0;"), std::string::npos);
  EXPECT_NE(pkg.find("localparam int LATENCY = 5;"), std::string::npos);
  EXPECT_NE(run({"emit-rtl", "--config", "nosuch", "--out", d.string()}).code, 0);
  std::filesystem::remove_all(d);
}

}  // namespace
