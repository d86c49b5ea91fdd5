// Bring your own RTL: `lobefx cosim --rtl DIR --top MODULE` verilates a
// user's copy of the unit and checks it against the model, with the same
// scoreboard and mismatch report: a copy of hdl/ passes, the copy with one
// rounding changed is caught (exit code 1, the stage named), the angle
// stage's rounding floored is caught by the stage scoreboard and by the
// directed edges, a broken handshake is a hang (not an endless run), a top
// without lobefx_top's ports is refused naming the port; what the RTL prints
// goes to stderr (stdout holds the JSON alone); Verilator's lint warnings are
// named, and --lint-warn goes on past them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "file_text.hpp"

namespace {

namespace fs = std::filesystem;
using lobefx::testing_cli::Result;
using lobefx::testing_cli::run;
using lobefx::testing_files::file_text;
using J = nlohmann::json;

// A fresh copy of hdl/ under the temp directory.
fs::path copy_of_hdl(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_byo_" + name);
  fs::remove_all(d);
  fs::copy(LOBEFX_HDL_SOURCE_DIR, d, fs::copy_options::recursive);
  return d;
}

void replace_once(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = file_text(p);
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from << " in " << p;
  ASSERT_EQ(s.find(from, at + 1), std::string::npos) << from << " twice in " << p;
  s.replace(at, from.size(), to);
  std::ofstream(p, std::ios::binary) << s;
}

// A module `name` with lobefx_top's ports and `body` (which may instantiate
// lobefx_top with .*), added to dir's lobefx.f.
void add_top(const fs::path& dir, const std::string& name, const std::string& body) {
  std::ofstream(dir / (name + ".sv")) << "module " << name << R"( (
    input logic clk, input logic rst,
    input logic in_valid, output logic in_ready,
    input logic [lobefx_cfg_pkg::B-1:0] in_nx, in_ny, in_nz, in_hx, in_hy, in_hz,
    input logic [lobefx_cfg_pkg::MAT_IDX_W-1:0] in_mat,
    input logic [lobefx_cfg_pkg::N_W-1:0] in_n,
    output logic out_valid, input logic out_ready,
    output logic [lobefx_cfg_pkg::Y_W-1:0] out_y,
    output logic [lobefx_cfg_pkg::OUT_W-1:0] out_val
);
)" << body << "endmodule\n";
  std::ofstream(dir / "lobefx.f", std::ios::app) << name << ".sv\n";
}

// Stage 3's rounding of w = s2 * theta2 changed (half-up to truncation, or
// the other way).
fs::path rounding_mutant(const std::string& name) {
  const fs::path d = copy_of_hdl(name);
  replace_once(d / "lobefx_stage_scale.sv", ".HALF_UP(lobefx_cfg_pkg::HALF_UP)\n  ) u_rnd_w",
               ".HALF_UP(!lobefx_cfg_pkg::HALF_UP)\n  ) u_rnd_w");
  return d;
}

// The built lobefx as a process, stdout and stderr kept apart.
struct Process {
  int code = -1;
  std::string out, err;
};
Process run_lobefx(const std::vector<std::string>& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{LOBEFX_BIN};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  Process p;
  if (posix_spawn(&pid, LOBEFX_BIN, &fa, nullptr, argv.data(), environ) == 0) {
    int st = 0;
    waitpid(pid, &st, 0);
    p.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  posix_spawn_file_actions_destroy(&fa);
  p.out = file_text(out);
  p.err = file_text(err);
  return p;
}

std::vector<std::string> words(const std::string& cmd) {
  std::istringstream s(cmd);
  std::vector<std::string> v;
  for (std::string w; s >> w;) v.push_back(w);
  return v;
}

TEST(ByoRtl, ACopyOfHdlPasses) {
  const fs::path d = copy_of_hdl("copy");
  const Result r = run({"cosim", "--rtl", d.string(), "--top", "lobefx_top", "--config", "narrow", "--vectors",
                        "20000", "--directed", "--stall", "0.1", "--gap", "0.1", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const J j = J::parse(r.out);
  EXPECT_EQ(j["rtl"], d.string());
  EXPECT_EQ(j["top"], "lobefx_top");
  EXPECT_GT(j["vectors"].get<std::uint64_t>(), 20000u);  // the corners first
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["lost"], 0);
  EXPECT_EQ(j["extra"], 0);
  EXPECT_EQ(j["latency_cycles"], 7);
  EXPECT_EQ(r.err.find("has not lobefx_top's stage signals"), std::string::npos) << r.err;
}

TEST(ByoRtl, OneRoundingChangedIsCaughtAndItsStageNamed) {
  const fs::path d = rounding_mutant("rounding");
  const std::vector<std::string> cmd = {"cosim",    "--rtl",    d.string(), "--top",     "lobefx_top",
                                        "--config", "narrow",   "--vectors", "300000",   "--seed",
                                        "4",        "--stall",  "0.1",       "--mismatch-trace",
                                        (d / "m.fst").string()};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = cmd;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const Result text = run(cmd);
  EXPECT_EQ(text.code, 1);
  EXPECT_NE(text.err.find("MISMATCH at vector"), std::string::npos) << text.err;
  EXPECT_NE(text.err.find("--- first stage that differs: stage 3 (scale, lobefx_stage_scale): w rtl = "),
            std::string::npos)
      << text.err;
  const Result whole = run(with({"--json"}));
  ASSERT_EQ(whole.code, 1) << whole.err;
  const J w = J::parse(whole.out);
  EXPECT_GT(w["mismatches"].get<std::uint64_t>(), 0u);
  const J& f = w["first_mismatch"];
  EXPECT_EQ(f["stage_at_fault"].get<std::string>().rfind("stage 3 (scale, lobefx_stage_scale): w", 0), 0u)
      << f["stage_at_fault"];
  // Two shards, merged: the same first mismatch, and its replay command
  // (that block alone) finds it again.
  std::vector<std::string> files;
  for (int i = 0; i < 2; ++i) {
    const Result s = run(with({"--json", "--shard", std::to_string(i) + "/2"}));
    const J js = J::parse(s.out);
    EXPECT_EQ(s.code, js["mismatches"] == 0 ? 0 : 1);
    files.push_back((d / ("shard" + std::to_string(i) + ".json")).string());
    std::ofstream(files.back()) << s.out;
  }
  const Result m = run({"merge", files[0], files[1]});
  EXPECT_EQ(m.code, 1);
  EXPECT_NE(m.err.find("lobefx merge: the campaign failed: mismatches = " + w["mismatches"].dump()),
            std::string::npos)
      << m.err;
  const J merged = J::parse(m.out);
  EXPECT_EQ(merged["mismatches"], w["mismatches"]);
  EXPECT_EQ(merged["first_mismatch"]["vector"], f["vector"]);
  EXPECT_EQ(merged["first_mismatch"]["replay"], f["replay"]);
  std::vector<std::string> replay = words(f["replay"].get<std::string>());
  ASSERT_GE(replay.size(), 2u);
  EXPECT_EQ(replay[0], "lobefx");
  replay.erase(replay.begin());
  for (const char* a : {"--json", "--mismatch-trace"}) replay.push_back(a);
  replay.push_back((d / "replay.fst").string());
  const Result again = run(replay);
  EXPECT_EQ(again.code, 1) << again.err;
  const J a = J::parse(again.out);
  EXPECT_EQ(a["first_mismatch"]["vector"], f["vector"]);
  EXPECT_EQ(a["first_mismatch"]["stage_at_fault"], f["stage_at_fault"]);
  EXPECT_EQ(a["first_mismatch"]["cycle"], f["cycle"]);
}

// The angle stage's interpolation rounded by floor instead of half-up (its
// first lobefx_round): an internal value that later roundings hide from y and
// out on all but about 2e-5 of the vectors. The stage scoreboard sees it on
// the random vectors, and the directed vectors alone (each rounding's dropped
// bits at the half) catch it too.
fs::path angle_floor_mutant(const std::string& name) {
  const fs::path d = copy_of_hdl(name);
  std::string s = file_text(d / "lobefx_stage_angle.sv");
  const std::string from = ".HALF_UP(lobefx_cfg_pkg::HALF_UP)";
  const auto at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), ".HALF_UP(1'b0)");
  std::ofstream(d / "lobefx_stage_angle.sv", std::ios::binary) << s;
  return d;
}

TEST(ByoRtlSlow, AngleRoundingToFloorIsCaughtByTheStageScoreboardAndTheEdges) {
  const fs::path d = angle_floor_mutant("angle_floor");
  ASSERT_NE(file_text(d / "lobefx_stage_angle.sv").find(".HALF_UP(1'b0)"), std::string::npos);
  const Result r = run({"cosim", "--rtl", d.string(), "--top", "lobefx_top", "--config", "narrow", "--vectors",
                        "20000", "--json", "--mismatch-trace", (d / "m.fst").string()});
  ASSERT_EQ(r.code, 1) << r.err;
  const J j = J::parse(r.out);
  EXPECT_EQ(j["stages_checked"], true);
  EXPECT_GT(j["stage_mismatches"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["first_mismatch"]["stage_at_fault"].get<std::string>().rfind("stage 2 (angle, lobefx_stage_angle): theta2", 0),
            0u)
      << j["first_mismatch"]["stage_at_fault"];
  EXPECT_NE(j["first_mismatch"]["report"].get<std::string>().find("lobefx_top's t2, handshake in cycle"),
            std::string::npos);
  // The directed vectors alone (one random vector after them).
  const Result e = run({"cosim", "--rtl", d.string(), "--top", "lobefx_top", "--config", "narrow", "--vectors", "1",
                        "--directed", "--json", "--mismatch-trace", (d / "e.fst").string()});
  ASSERT_EQ(e.code, 1) << e.err;
  const J je = J::parse(e.out);
  EXPECT_LT(je["first_mismatch"]["vector"].get<std::uint64_t>(), je["directed_vectors"].get<std::uint64_t>());
  EXPECT_GT(je["directed_kinds"]["rounding_half"].get<std::uint64_t>() +
                je["directed_kinds"]["rounding_nearest_above"].get<std::uint64_t>(),
            0u);
}

// lobefx_pipe's registered ready made `!v_q && out_ready`: a register once
// full never takes again, so the input waits for ever (and the last register
// offers its value on every cycle). The watchdog ends the run: exit 1, the
// cycle, the stages holding valid data, the ready chain, and the waveform
// up to it.
TEST(ByoRtlSlow, ABrokenHandshakeIsAHangNotAnEndlessRun) {
  const fs::path d = copy_of_hdl("hang");
  replace_once(d / "lobefx_pipe.sv", "assign in_ready  = !v_q || out_ready;", "assign in_ready  = !v_q && out_ready;");
  ASSERT_EQ(setenv("LOBEFX_HDL_DIR", d.c_str(), 1), 0);
  const fs::path wave = d / "hang.fst";
  const Result r = run({"cosim", "--config", "narrow", "--vectors", "2000", "--stall", "0.2", "--gap", "0.1",
                        "--hang-trace", wave.string(), "--json"});
  unsetenv("LOBEFX_HDL_DIR");
  ASSERT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("HANG in cycle "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("offered and not taken for 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  valid: v1=1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  ready: in_ready=0 r1=0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--- waveform up to it: " + wave.string()), std::string::npos) << r.err;
  const J j = J::parse(r.out);
  ASSERT_TRUE(j.contains("hang")) << r.out;
  EXPECT_TRUE(j["hang"]["input_waiting"].get<bool>());
  EXPECT_GT(j["hang"]["cycle"].get<std::uint64_t>(), 1000u);  // latency + the watchdog's bound
  EXPECT_LT(j["hang"]["cycle"].get<std::uint64_t>(), 10000u);
  EXPECT_EQ(j["hang"]["trace"], wave.string());
  ASSERT_TRUE(fs::exists(wave));
  EXPECT_GT(fs::file_size(wave), 100u);
}

TEST(ByoRtl, BadRtlIsNamed) {
  const Result none = run({"cosim", "--rtl", "/nonexistent_rtl", "--top", "x", "--config", "narrow"});
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("the RTL directory /nonexistent_rtl does not exist"), std::string::npos) << none.err;
  const fs::path empty = fs::temp_directory_path() / "lobefx_test_byo_empty";
  fs::remove_all(empty);
  fs::create_directories(empty);
  const Result nosrc = run({"cosim", "--rtl", empty.string(), "--top", "x", "--config", "narrow"});
  EXPECT_EQ(nosrc.code, 1);
  EXPECT_NE(nosrc.err.find("holds no source"), std::string::npos) << nosrc.err;
  // --rtl and --top go together.
  EXPECT_NE(run({"cosim", "--rtl", empty.string(), "--config", "narrow"}).code, 0);
  EXPECT_NE(run({"cosim", "--top", "lobefx_top", "--config", "narrow"}).code, 0);
}

// The issue's check as written: the default unit with the angle stage's
// interpolation floored, at the default length (verilating the default unit
// takes half a minute: slow).
TEST(ByoRtlSlow, AngleRoundingToFloorFailsTheDefaultUnitsDefaultRun) {
  const fs::path d = angle_floor_mutant("angle_floor_default");
  const Result r = run({"cosim", "--rtl", d.string(), "--top", "lobefx_top", "--config", "default", "--mismatch-trace",
                        (d / "m.fst").string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--- first stage that differs: stage 2 (angle, lobefx_stage_angle): theta2"), std::string::npos)
      << r.err;
}

// A top of another name, and one that wraps lobefx_top (so its stage signals
// are one level down, not visible): both checked; a port renamed is refused.
TEST(ByoRtlSlow, AnotherTopAWrapperAndABadPort) {
  const fs::path d = copy_of_hdl("renamed");
  replace_once(d / "lobefx_top.sv", "module lobefx_top", "module my_unit");
  const Result r = run({"cosim", "--rtl", d.string(), "--top", "my_unit", "--config", "minimal", "--vectors", "5000",
                        "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(J::parse(r.out)["mismatches"], 0);

  const fs::path wm = rounding_mutant("wrapper");
  add_top(wm, "my_wrap", "  lobefx_top u (.*);\n");
  const Result wr = run({"cosim", "--rtl", wm.string(), "--top", "my_wrap", "--config", "narrow", "--vectors",
                         "20000", "--json"});
  EXPECT_EQ(wr.code, 1) << wr.err;
  EXPECT_NE(wr.err.find("my_wrap has not lobefx_top's stage signals"), std::string::npos) << wr.err;
  const J jw = J::parse(wr.out);
  EXPECT_EQ(jw["first_mismatch"]["stage_at_fault"].get<std::string>().rfind("stages 1-5 (the lobe y)", 0), 0u)
      << jw["first_mismatch"]["stage_at_fault"];

  const fs::path bp = copy_of_hdl("badport");
  replace_once(bp / "lobefx_top.sv", "    input  logic                                 rst,\n",
               "    input  logic                                 rst,\n    input  logic in_extra,\n");
  const Result b = run({"cosim", "--rtl", bp.string(), "--top", "lobefx_top", "--config", "minimal"});
  EXPECT_EQ(b.code, 1);
  EXPECT_NE(b.err.find("lobefx_top has a port in_extra that lobefx_top has not"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("hdl/README.md"), std::string::npos) << b.err;
}

}  // namespace

namespace {

// A top that talks: a wrapper of lobefx_top that $displays at its start and
// on every result, and calls $finish after its first result (each run's
// model once). The JSON on stdout must parse; the RTL's lines are on stderr.
TEST(ByoRtl, WhatTheRtlPrintsGoesToStderrNotIntoTheJson) {
  const fs::path d = copy_of_hdl("display");
  add_top(d, "my_loud", R"(  lobefx_top u (.*);
  logic said = 1'b0;
  initial $display("my_loud: hello from the RTL");
  always_ff @(posedge clk) begin
    if (out_valid && out_ready) $display("my_loud: result y = %0d", out_y);
    if (out_valid && out_ready && !said) begin
      said <= 1'b1;
      $finish;
    end
  end
)");
  const Process p = run_lobefx({"cosim", "--rtl", d.string(), "--top", "my_loud", "--config", "narrow", "--vectors",
                                "300", "--json"},
                               d);
  ASSERT_EQ(p.code, 0) << p.err;
  J j;
  ASSERT_NO_THROW(j = J::parse(p.out)) << "stdout is not JSON alone:\n" << p.out.substr(0, 2000);
  EXPECT_EQ(j["mismatches"], 0);
  EXPECT_EQ(j["vectors"], 300);
  EXPECT_EQ(p.out.find("my_loud:"), std::string::npos);
  EXPECT_NE(p.err.find("my_loud: hello from the RTL"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("my_loud: result y = "), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("Verilog $finish"), std::string::npos) << p.err;
}

// A top with a lint warning (a sum cut to fewer bits): the error names the
// warning with the user's file and line, and offers --lint-warn; with it
// the run goes on and prints the warning.
TEST(ByoRtl, ALintWarningIsNamedAndLintWarnGoesOn) {
  const fs::path d = copy_of_hdl("lint");
  add_top(d, "my_lint", R"(  lobefx_top u (.*);
  logic [1:0] cut /*verilator public_flat_rd*/;
  assign cut = in_nx + in_ny;
)");
  const std::vector<std::string> cmd = {"cosim", "--rtl", d.string(), "--top", "my_lint", "--config", "narrow",
                                        "--vectors", "2000"};
  const Result fatal = run(cmd);
  EXPECT_EQ(fatal.code, 1);
  EXPECT_NE(fatal.err.find("Verilator's lint warns about the RTL (1 warning, fatal)"), std::string::npos) << fatal.err;
  EXPECT_NE(fatal.err.find("%Warning-WIDTH"), std::string::npos) << fatal.err;
  EXPECT_NE(fatal.err.find((d / "my_lint.sv").string() + ":13:"), std::string::npos) << fatal.err;
  EXPECT_NE(fatal.err.find("give --lint-warn to go on"), std::string::npos) << fatal.err;
  std::vector<std::string> warn = cmd;
  warn.push_back("--lint-warn");
  for (int pass = 0; pass < 2; ++pass) {  // built, then from the cache: the warning again
    const Result ok = run(warn);
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(ok.err.find("lint warning (not fatal: --lint-warn): %Warning-WIDTH"), std::string::npos) << ok.err;
    EXPECT_NE(ok.err.find((d / "my_lint.sv").string() + ":13:"), std::string::npos) << ok.err;
    EXPECT_NE(ok.out.find("mismatches = 0"), std::string::npos) << ok.out;
  }
}

}  // namespace
