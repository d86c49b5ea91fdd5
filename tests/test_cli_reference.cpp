// The reference subcommands through the real command line, in-process:
// output formats, JSON keys (a public interface), and every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "cli/csv_input.hpp"
#include "cli_runner.hpp"
#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx {
namespace {

using testing_cli::Result;
using testing_cli::run;

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

TEST(CliEval, WritesEveryModelPerRow) {
  const Result r = run({"eval"}, "n,k,x\n300,3,0.02\n2,1,0\n\n1e6,5,0.001\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto l = lines(r.out);
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0], "n,k,x,blinn,schlick,far,fmod,coef,fmod_norm");
  std::istringstream row(l[1]);
  std::vector<double> v;
  for (std::string c; std::getline(row, c, ',');) v.push_back(std::stod(c));
  ASSERT_EQ(v.size(), 9u);
  EXPECT_EQ(v[3], blinn(0.02, 300));
  EXPECT_EQ(v[4], schlick(std::cos(0.02), 300));
  EXPECT_EQ(v[5], f_ar(0.02, 300, 3));
  EXPECT_EQ(v[6], f_mod(0.02, 300, 3));
  EXPECT_EQ(v[7], coef(300, 3));
  EXPECT_EQ(v[8], coef(300, 3) * f_mod(0.02, 300, 3));
}

struct BadRow {
  const char* row;
  const char* expect;  // a piece of the message that must be there
};

class CliEvalBadRow : public testing::TestWithParam<BadRow> {};

TEST_P(CliEvalBadRow, StopsWithMessageAndKeepsEarlierRows) {
  const BadRow& b = GetParam();
  const Result r = run({"eval"}, std::string("n,k,x\n10,2,0.1\n") + b.row + "\n10,2,0.2\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("line 3 (row 2)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
  const auto l = lines(r.out);
  ASSERT_EQ(l.size(), 2u) << r.out;  // header and the good first row, not the row after
  EXPECT_EQ(l[1].substr(0, 9), "10,2,0.1,");
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, CliEvalBadRow,
    testing::Values(BadRow{"0.5,1,0.1", "field n = 0.5 is invalid; allowed: finite n >= 1"},
                    BadRow{"nan,1,0.1", "field n = nan"}, BadRow{"inf,1,0.1", "field n = inf"},
                    BadRow{"-inf,1,0.1", "field n = -inf"},
                    BadRow{"10,2.5,0.1", "field k = 2.5 is invalid; allowed: a whole number"},
                    BadRow{"10,0,0.1", "field k = 0 is invalid; allowed: k >= 1"},
                    BadRow{"10,10,0.1", "field k = 10 is invalid; allowed: k < n (n = 10)"},
                    BadRow{"10,2,nan", "field x = nan is invalid; allowed: 0 <= x <= pi"},
                    BadRow{"10,2,-0.1", "field x = -0.1"}, BadRow{"10,2,4", "field x = 4"},
                    BadRow{"10,2", "2 fields; expected 3"},
                    BadRow{"10,2,0.1,7", "4 fields; expected 3"},
                    BadRow{"10,two,0.1", "field k = 'two' is invalid; allowed: a decimal number"},
                    BadRow{"10,,0.1", "field k = '' is invalid"},
                    BadRow{"10,2,0.1x", "field x = '0.1x'"},
                    BadRow{"1e999,2,0.1", "within double range"}),
    [](const testing::TestParamInfo<BadRow>& info) { return "case" + std::to_string(info.index); });

TEST(CliEval, JsonKeepsRowsBeforeABadOne) {
  const Result r = run({"eval", "--json"}, "n,k,x\n300,3,0.02\n300,3,nan\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("field x = nan"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["fmod"], f_mod(0.02, 300, 3));
  EXPECT_EQ(j[0]["coef"], coef(300, 3));
  const Result fixed = run({"eval", "--fixed", "--json"}, "nx,ny,nz,hx,hy,hz,n,k\n0,0,1,0,0,1,40,2\n");
  ASSERT_EQ(fixed.code, 0) << fixed.err;
  EXPECT_EQ(nlohmann::json::parse(fixed.out)[0]["fixed"], 1.0);
}

TEST(CliEval, BadHeaderIsAnError) {
  const Result r = run({"eval"}, "n,x,k\n10,0.1,2\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("header is 'n,x,k'; expected 'n,k,x'"), std::string::npos) << r.err;
  const Result empty = run({"eval"}, "");
  EXPECT_NE(empty.code, 0);
  EXPECT_NE(empty.err.find("no header"), std::string::npos) << empty.err;
}

// k is range-checked before it is narrowed to an int, and reported as typed.
TEST(CliEval, HugeKIsReportedAsTyped) {
  for (const char* k : {"2147483648", "4294967297", "2.147483648e9", "1000001"}) {
    const Result r = run({"eval"}, std::string("n,k,x\n1e10,") + k + ",0.1\n");
    EXPECT_EQ(r.code, 1) << k;
    EXPECT_NE(r.err.find(std::string("field k = ") + k + " is invalid; allowed: k <= 1000000"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("-2147483648"), std::string::npos) << r.err;
  }
  const Result top = run({"eval"}, "n,k,x\n1e10,1000000,0.0001\n");
  EXPECT_EQ(top.code, 0) << top.err;
}

TEST(CliEval, ByteOrderMarkIsSkipped) {
  const Result r = run({"eval"}, "\xEF\xBB\xBFn,k,x\n10,2,0.1\n");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.out).size(), 2u) << r.out;
  const Result fixed = run({"eval", "--fixed"}, "\xEF\xBB\xBFnx,ny,nz,hx,hy,hz,n,k\n0,0,1,0,0,1,40,2\n");
  EXPECT_EQ(fixed.code, 0) << fixed.err;
}

// A long field or header is cut in the message (with its length); control
// characters such as NUL are shown escaped.
TEST(CliEval, EchoedValuesAreCut) {
  const Result field = run({"eval"}, "n,k,x\n" + std::string(4000, '1') + "x,1,0.1\n");
  EXPECT_EQ(field.code, 1);
  EXPECT_LT(field.err.size(), 300u) << field.err;
  EXPECT_NE(field.err.find("field n = '" + std::string(64, '1') + "... (4001 characters, first 64 shown)'"),
            std::string::npos)
      << field.err;
  const Result header = run({"eval"}, std::string(3000, 'q') + "\n");
  EXPECT_EQ(header.code, 1);
  EXPECT_LT(header.err.size(), 300u) << header.err;
  EXPECT_NE(header.err.find("(3000 characters, first 64 shown)"), std::string::npos) << header.err;
  const Result nul = run({"eval"}, std::string("n,k,x\n10,2\0,0.1\n", 17));
  EXPECT_EQ(nul.code, 1);
  EXPECT_NE(nul.err.find("field k = '2\\x00' is invalid"), std::string::npos) << nul.err;
}

// Standard input is read a bounded line at a time: a line past 4096 bytes
// (a million digits, or /dev/zero with no newline at all) is an error.
TEST(CliEval, LongLineIsAnErrorNotAnUnboundedRead) {
  const Result digits = run({"eval"}, "n,k,x\n" + std::string(1000000, '1') + ",1,0.1\n");
  EXPECT_EQ(digits.code, 1);
  EXPECT_NE(digits.err.find("stdin line 2: longer than 4096 bytes"), std::string::npos) << digits.err;
  EXPECT_LT(digits.err.size(), 300u);
  const Result zeros = run({"eval", "--fixed"}, std::string(100000, '\0'));
  EXPECT_EQ(zeros.code, 1);
  EXPECT_NE(zeros.err.find("stdin line 1: longer than 4096 bytes"), std::string::npos) << zeros.err;
  const Result ok = run({"eval"}, "n,k,x\n" + std::string(4000, ' ') + "10,2,0.1\n");
  EXPECT_EQ(ok.code, 0) << ok.err;  // 4090 bytes: within the limit
}

// The total is capped too (1 GiB by default; here a small cap, the same code).
TEST(CsvInput, TotalInputIsCapped) {
  EXPECT_EQ(cli::CsvLimits{}.line_bytes, 4096u);
  EXPECT_EQ(cli::CsvLimits{}.input_bytes, std::uint64_t{1} << 30);
  std::istringstream in("n,k,x\n" + std::string(200, '\n'));
  cli::CsvLimits small;
  small.input_bytes = 100;
  cli::CsvInput csv(in, {"n", "k", "x"}, small);
  try {
    while (csv.next()) {
    }
    FAIL() << "read past the cap";
  } catch (const cli::RowError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 100 bytes of input"), std::string::npos) << e.what();
  }
}

// --json re-reads the CSV it wrote; a subnormal result (cos(x)^n = 4.2e-309)
// made std::stod throw.
TEST(CliEval, JsonKeepsSubnormalResults) {
  const Result r = run({"eval", "--json"}, "n,k,x\n1000000,1,0.03768\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_GT(j[0]["blinn"].get<double>(), 0);
  EXPECT_LT(j[0]["blinn"].get<double>(), 1e-300);
}

// Huge n: every figure of coef (text and JSON) and of eval is a finite number.
TEST(CliCoef, HugeNGivesFiniteFiguresEverywhere) {
  for (auto [n, k] : {std::pair{"1e300", "3"}, {"1e308", "1"}, {"1.7976931348623157e308", "1"},
                      {"1.7976931348623157e308", "1000000"}, {"2e154", "2"}}) {
    const Result text = run({"coef", "--n", n, "--k", k});
    ASSERT_EQ(text.code, 0) << n << " " << k << ": " << text.err;
    for (const char* bad : {"inf", "nan"}) EXPECT_EQ(text.out.find(bad), std::string::npos) << text.out;
    const Result js = run({"coef", "--n", n, "--k", k, "--json"});
    ASSERT_EQ(js.code, 0) << js.err;
    EXPECT_EQ(js.out.find("null"), std::string::npos) << js.out;
    const auto j = nlohmann::json::parse(js.out);
    const double nd = j["n"].get<double>();
    for (const char* peer : {"phong", "blinn_phong_exact", "blinn_phong_approx"})
      EXPECT_TRUE(std::isfinite(j["peers"][peer].get<double>())) << peer;
    // For large n the exact Blinn-Phong factor tends to (n+8)/(8 pi).
    EXPECT_NEAR(j["peers"]["blinn_phong_exact"].get<double>() / (nd / (8 * std::numbers::pi)), 1, 1e-12) << n;
    for (const char* f : {"published", "unrounded"})
      EXPECT_LT(j["fits"][f]["delta"].get<double>(), 0.05) << n << " " << f;
  }
  const Result e = run({"eval"}, "n,k,x\n1.7976931348623157e308,1,0\n1e300,3,0.1\n");
  ASSERT_EQ(e.code, 0) << e.err;
  for (const char* bad : {"inf", "nan"}) EXPECT_EQ(e.out.find(bad), std::string::npos) << e.out;
}

// Scene files, through any subcommand that reads one: bounded reads, and a
// directory named as such.
TEST(CliScene, FilesAreReadBoundedAndDirectoriesNamed) {
  for (const auto& cmd : std::vector<std::vector<std::string>>{
           {"plan", "/dev/zero"}, {"emit-rtl", "/dev/zero", "--out", "unused"}}) {
    const Result r = run(cmd);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("/dev/zero:0: (file) = /dev/zero: more than 16 MiB; allowed: a scene file of at most 16 MiB"),
              std::string::npos)
        << r.err;
  }
  const auto dir = std::filesystem::temp_directory_path();
  const Result d = run({"plan", dir.string()});
  EXPECT_EQ(d.code, 1);
  EXPECT_NE(d.err.find(dir.string() + ": a directory; allowed: a scene file (TOML)"), std::string::npos) << d.err;
}

// A scene without [unit] or [frame] gets the documented defaults, and plan says which.
TEST(CliScene, PlanSaysWhichDefaultsItTook) {
  const auto f = std::filesystem::temp_directory_path() / "lobefx_cli_defaults.toml";
  std::ofstream(f) << "[frame]\nwidth = 640\n[[material]]\nname = \"m\"\nn = 20\nk = 1\n";
  const Result r = run({"plan", f.string(), "--samples", "16"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("defaults taken for what the scene leaves out: unit.output_bits = 16, "
                       "unit.accuracy_ulps = 1, unit.angle = \"chord\", frame.height = 1080, "
                       "frame.lights = 1\n"),
            std::string::npos)
      << r.out;
  const Result j = run({"plan", f.string(), "--samples", "16", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(j.out)["scene_defaults"].size(), 5u);
  std::filesystem::remove(f);
}

TEST(CliCoef, JsonKeys) {
  const Result r = run({"coef", "--n", "300", "--k", "3", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n"], 300.0);
  EXPECT_EQ(j["k"], 3);
  EXPECT_EQ(j["int"], lobe_integral(300, 3));
  EXPECT_EQ(j["coef"], coef(300, 3));
  for (const char* f : {"published", "unrounded"}) {
    EXPECT_TRUE(j["fits"][f]["coef"].is_number()) << f;
    EXPECT_TRUE(j["fits"][f]["delta"].is_number()) << f;
  }
  EXPECT_EQ(j["fits"]["published"]["delta"], fit_delta(CoefFit::published, 300, 3));
}

TEST(CliCoef, TextAndBadArguments) {
  const Result ok = run({"coef", "--n", "2", "--k", "1"});
  EXPECT_EQ(ok.code, 0);
  EXPECT_NE(ok.out.find("coef (exact)      = 0.7012751581"), std::string::npos) << ok.out;
  for (auto [n, k, msg] : {std::tuple{"3", "3", "k = 3 is out of range; allowed: k < n (n = 3)"},
                           {"nan", "1", "n = nan"},
                           {"10", "1.5", "--k = 1.5 is not a whole number; allowed: a whole number"},
                           {"0", "1", "--n = 0 is out of range; allowed: a finite number >= 1"}}) {
    const Result r = run({"coef", "--n", n, "--k", k});
    EXPECT_NE(r.code, 0) << n << " " << k;
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
  }
  EXPECT_NE(run({"coef", "--n", "10"}).code, 0);            // --k missing
  EXPECT_NE(run({"coef", "--n", "ten", "--k", "1"}).code, 0);  // not a number
}

TEST(CliPaper, JsonHasEveryPublicKey) {
  const Result r = run({"paper", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["a_search"]["best_a"], 0.95);
  ASSERT_EQ(j["coef_table"].size(), 11u);
  for (const auto& row : j["coef_table"]) {
    for (const char* key : {"n", "k", "published", "computed"}) EXPECT_TRUE(row.contains(key));
    EXPECT_TRUE(row["match"].get<bool>()) << row;
  }
  ASSERT_EQ(j["fits"].size(), 4u);
  for (const auto& f : j["fits"])
    for (const char* key : {"name", "range", "max_delta", "n", "k"}) EXPECT_TRUE(f.contains(key));
  ASSERT_EQ(j["epicenter"].size(), 10u);
  for (const auto& e : j["epicenter"])
    for (const char* key : {"model", "k", "max_delta_pct", "n"}) EXPECT_TRUE(e.contains(key));
  // The best a per k: each at or below the paper's a = 0.95 delta for its k.
  ASSERT_EQ(j["best_a_per_k"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& b = j["best_a_per_k"][i];
    for (const char* key : {"k", "a", "max_delta_pct", "n"}) ASSERT_TRUE(b.contains(key)) << b;
    EXPECT_EQ(b["k"], static_cast<int>(i) + 1);
    const auto& mod = j["epicenter"][5 + i];  // F_mod rows follow the F_ar ones
    ASSERT_EQ(mod["model"], "F_mod");
    ASSERT_EQ(mod["k"], b["k"]);
    EXPECT_LE(b["max_delta_pct"].get<double>(), mod["max_delta_pct"].get<double>() + 1e-12) << b;
  }
  EXPECT_LT(j["best_a_per_k"][2]["max_delta_pct"].get<double>(), 0.85);  // the paper's 0.8 % variant at k = 3
}

TEST(Cli, VersionNamesTheBuildAndTheTools) {
  const Result r = run({"--version"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^lobefx \d+\.\d+\.\d+ \(git ([0-9a-f]+(-dirty)?|unknown)\)\n)")))
      << r.out;
  for (const char* tool : {"verilator: Verilator ", "yosys: Yosys ", "sta: ", "nextpnr-ice40: ", "iverilog: "})
    EXPECT_NE(r.out.find(tool), std::string::npos) << tool << " in " << r.out;
}

TEST(Cli, VersionSaysWhichToolsAreMissing) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  const Result r = run({"--version"});
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("verilator: not found on PATH"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("yosys: not found on PATH"), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandFails) { EXPECT_NE(run({"frobnicate"}).code, 0); }

const char* kSubcommands[] = {"paper", "coef", "eval", "quant", "emit-rtl", "cosim", "plan", "run", "synth", "equiv", "merge", "vectors", "import"};

TEST(Cli, UnknownOrMissingSubcommandListsThem) {
  const Result r = run({"frobnicate"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
  for (const char* s : kSubcommands) EXPECT_NE(r.err.find(s), std::string::npos) << s << ": " << r.err;
  const Result none = run({});
  EXPECT_NE(none.code, 0);
  for (const char* s : kSubcommands) EXPECT_NE(none.err.find(s), std::string::npos) << s << ": " << none.err;
}

// Every subcommand's numeric and named flags: a bad value is reported with the
// subcommand, the flag, the value as typed and the allowed range in words, not
// CLI11's "Value 0 not in range 0.000000 to 1797..." or "Could not convert".
struct BadFlag {
  std::vector<std::string> args;
  std::string message;
};

class CliBadFlag : public testing::TestWithParam<BadFlag> {};

TEST_P(CliBadFlag, NamesFlagValueAndRange) {
  const BadFlag& b = GetParam();
  const Result r = run(b.args);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
  for (const char* cli11 : {"Value ", "not in range", "Could not convert", "1797693134862315708"})
    EXPECT_EQ(r.err.find(cli11), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // refused before anything runs
}

const std::string kWhole = "is out of range; allowed: a whole number in ";

INSTANTIATE_TEST_SUITE_P(
    EverySubcommand, CliBadFlag,
    testing::Values(
        BadFlag{{"coef", "--n", "1e10", "--k", "2147483648"}, "lobefx coef: --k = 2147483648 is out of range; allowed: a whole number in [1, 1000000]"},
        BadFlag{{"coef", "--n", "1e400", "--k", "1"}, "lobefx coef: --n = 1e400 is out of range; allowed: a finite number >= 1"},
        BadFlag{{"coef", "--n", "nan", "--k", "1"}, "--n = nan is out of range"},
        BadFlag{{"quant", "--n", "100", "--k", "1", "--samples", "0"}, "lobefx quant: --samples = 0 is out of range; allowed: a whole number in [1, 10000000]"},
        BadFlag{{"quant", "--n", "100", "--k", "1", "--samples", "18446744073709551615"}, "--samples = 18446744073709551615 is out of range"},
        BadFlag{{"quant", "--n", "100", "--k", "1", "--seed", "-1"}, "lobefx quant: --seed = -1 is out of range; allowed: a whole number in [0, 18446744073709551615]"},
        BadFlag{{"quant", "--n", "100", "--k", "2147483648"}, "lobefx quant: --k = 2147483648 is out of range; allowed: a whole number in [1, 5]"},
        BadFlag{{"quant", "--n", "100", "--k", "1", "--input-bits", "1e30"}, "--input-bits = 1e30 is not a whole number; allowed: a whole number in [4, 30]"},
        BadFlag{{"quant", "--n", "100", "--k", "1", "--mode", "acos"}, "lobefx quant: --mode = acos is unknown; allowed: chord, dot"},
        BadFlag{{"cosim", "--vectors", "-1"}, "lobefx cosim: --vectors = -1 is out of range; allowed: a whole number in [1, 1000000000000]"},
        BadFlag{{"cosim", "--vectors", "0"}, "--vectors = 0 " + kWhole + "[1, 1000000000000]"},
        BadFlag{{"cosim", "--vectors", "1e30"}, "--vectors = 1e30 is not a whole number"},
        BadFlag{{"cosim", "--vectors", "18446744073709551615"}, "--vectors = 18446744073709551615 " + kWhole},
        BadFlag{{"cosim", "--vectors", "18446744073709551616"}, "--vectors = 18446744073709551616 " + kWhole},
        BadFlag{{"cosim", "--seed", "-1"}, "lobefx cosim: --seed = -1 " + kWhole + "[0, 18446744073709551615]"},
        BadFlag{{"cosim", "--seed", "18446744073709551616"}, "--seed = 18446744073709551616 " + kWhole},
        BadFlag{{"cosim", "--jobs", "0"}, "lobefx cosim: --jobs = 0 " + kWhole + "[1, 256]"},
        BadFlag{{"cosim", "--jobs", "0x10"}, "--jobs = 0x10 is not a whole number"},
        BadFlag{{"cosim", "--stall", "1.5"}, "lobefx cosim: --stall = 1.5 is out of range; allowed: a number in [0, 0.99]"},
        BadFlag{{"cosim", "--gap", "nan"}, "lobefx cosim: --gap = nan is out of range; allowed: a number in [0, 0.99]"},
        BadFlag{{"cosim", "--config", "bogus"}, "lobefx cosim: --config = bogus is unknown; allowed: default, narrow, minimal"},
        BadFlag{{"emit-rtl", "--config", "bogus", "--out", "unused"}, "lobefx emit-rtl: --config = bogus is unknown; allowed: default, narrow, minimal"},
        BadFlag{{"synth", "--config", "bogus"}, "lobefx synth: --config = bogus is unknown; allowed: default, narrow, minimal"},
        BadFlag{{"synth", "--seed", "-1"}, "lobefx synth: --seed = -1 " + kWhole + "[0, 1073741824]"},
        BadFlag{{"synth", "--pnr-timeout", "0"}, "lobefx synth: --pnr-timeout = 0 " + kWhole + "[1, 86400]"},
        BadFlag{{"plan", "--samples", "0"}, "lobefx plan: --samples = 0 " + kWhole + "[16, 1000000]"},
        BadFlag{{"run", "--samples", "-1"}, "lobefx run: --samples = -1 " + kWhole + "[16, 1000000]"},
        BadFlag{{"run", "--cosim-vectors", "18446744073709551615"}, "lobefx run: --cosim-vectors = 18446744073709551615 " + kWhole + "[1, 100000000]"},
        BadFlag{{"run", "--clock-mhz", "nan"}, "lobefx run: --clock-mhz = nan is out of range; allowed: a number in [1, 2000]"},
        BadFlag{{"run", "--clock-mhz", "0"}, "lobefx run: --clock-mhz = 0 is out of range; allowed: a number in [1, 2000]"},
        BadFlag{{"run", "--clock-mhz", "-inf"}, "--clock-mhz = -inf is out of range"},
        BadFlag{{"run", "--clock-mhz", "fast"}, "--clock-mhz = fast is not a number"},
        // Directories written to: checked before the run, not "filesystem error:
        // cannot create directories: Invalid argument []".
        BadFlag{{"emit-rtl", "--config", "minimal", "--out", ""}, "lobefx emit-rtl: --out is empty; allowed: a directory path"},
        BadFlag{{"synth", "--out", "/dev/null"}, "lobefx synth: --out = /dev/null exists and is not a directory"}),
    [](const testing::TestParamInfo<BadFlag>& info) { return "case" + std::to_string(info.index); });

// A value of a million characters is cut in the message, with its length.
TEST(CliBadFlag, LongValueIsCut) {
  const Result r = run({"cosim", "--vectors", std::string(1000000, '7')});
  EXPECT_NE(r.code, 0);
  EXPECT_LT(r.err.size(), 400u) << r.err.size();
  EXPECT_NE(r.err.find("(1000000 characters, first 64 shown) is out of range"), std::string::npos) << r.err;
}

// A value CLI11 would read otherwise (octal 010, a sign) is read as decimal.
TEST(CliFlags, WholeNumbersAreDecimal) {
  const Result r = run({"quant", "--n", "+100", "--k", "01", "--samples", "010", "--seed", "007", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"], 10);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["n"], 100.0);
  EXPECT_EQ(j["k"], 1);
}

}  // namespace
}  // namespace lobefx
