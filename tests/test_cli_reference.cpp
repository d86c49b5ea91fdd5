// The reference subcommands through the real command line, in-process:
// output formats, JSON keys (a public interface), and every kind of bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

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
                           {"10", "1.5", "k = 1.5 is out of range; allowed: a whole number"},
                           {"0", "1", "n = 0 is out of range; allowed: finite n >= 1"}}) {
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
}

TEST(Cli, UnknownSubcommandFails) { EXPECT_NE(run({"frobnicate"}).code, 0); }

}  // namespace
}  // namespace lobefx
