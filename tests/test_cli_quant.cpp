// The command line of the fixed-point unit, in-process: `lobefx quant` and
// `lobefx eval --fixed`, their public keys and headers, and their bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "cli/run_steps.hpp"
#include "cli_runner.hpp"
#include "domain.hpp"
#include "models.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "scene.hpp"

namespace {

using lobefx::testing_cli::Result;
using lobefx::testing_cli::run;

const char* kKeys[] = {"n", "k", "arith_max_ulp", "arith_rms_ulp", "e2e_max_ulp", "e2e_rms_ulp",
                       "model_max_rel", "worst", "datapath_max_ulp", "norm_max_rel"};
const char* kWorstKeys[] = {"nx", "ny", "nz", "hx", "hy", "hz", "n", "k"};

void expect_stats_object(const nlohmann::json& j) {
  for (const char* key : kKeys) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : kWorstKeys) EXPECT_TRUE(j["worst"].contains(key)) << key;
  EXPECT_GE(j["arith_max_ulp"].get<double>(), j["arith_rms_ulp"].get<double>());
  EXPECT_GE(j["e2e_max_ulp"].get<double>(), j["e2e_rms_ulp"].get<double>());
}

TEST(CliQuant, SingleJsonHasEveryStatisticAndTheWorstCases) {
  const Result r = run({"quant", "--n", "1000", "--k", "2", "--samples", "3000", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  expect_stats_object(j);
  EXPECT_EQ(j["n"].get<double>(), 1000);
  EXPECT_EQ(j["k"].get<int>(), 2);
  EXPECT_EQ(j["mode"], "chord");
  EXPECT_EQ(j["input_bits"], 24);
  EXPECT_EQ(j["samples"], 3000);
  EXPECT_LE(j["arith_max_ulp"].get<double>(), 1.0);
}

TEST(CliQuant, GridJsonIsAnArrayOverTheGrid) {
  const Result r = run({"quant", "--grid", "--samples", "300", "--json", "--mode", "dot", "--input-bits", "16"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), lobefx::quant_grid().size());
  double nmin = 1e9, nmax = 0;
  for (const auto& o : j) {
    expect_stats_object(o);
    EXPECT_EQ(o["mode"], "dot");
    EXPECT_EQ(o["input_bits"], 16);
    nmin = std::min(nmin, o["n"].get<double>());
    nmax = std::max(nmax, o["n"].get<double>());
    EXPECT_GE(o["k"].get<int>(), 1);
    EXPECT_LE(o["k"].get<int>(), 5);
  }
  EXPECT_EQ(nmin, 2);
  EXPECT_EQ(nmax, 10000);
}

// --exhaustive: the bounds over every q code beside the sampled maxima (and
// nothing new without it).
TEST(CliQuant, ExhaustiveAddsTheBoundsBesideTheSampledMaxima) {
  const Result r = run({"quant", "--n", "300", "--k", "4", "--samples", "20000", "--exhaustive", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  expect_stats_object(j);
  ASSERT_TRUE(j.contains("datapath_max_ulp_bound"));
  ASSERT_TRUE(j.contains("e2e_max_ulp_bound"));
  EXPECT_GE(j["datapath_max_ulp_bound"].get<double>(), j["datapath_max_ulp"].get<double>());
  EXPECT_GE(j["e2e_max_ulp_bound"].get<double>(), j["e2e_max_ulp"].get<double>());
  const auto& b = j["bound"];
  for (const char* key : {"scan", "q_codes_max_ulp", "worst_q", "worst_n_code", "slope_ulp_per_q_ulp", "stage1_q_ulps",
                          "input_q_ulps", "datapath_max_ulp_bound", "e2e_max_ulp_bound", "q_codes", "n_codes", "evaluated"})
    EXPECT_TRUE(b.contains(key)) << key;
  EXPECT_EQ(b["scan"], "runs");
  EXPECT_EQ(b["q_codes"].get<std::uint64_t>(), std::uint64_t{1} << 35);  // q u35.34
  EXPECT_EQ(b["stage1_q_ulps"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(b["slope_ulp_per_q_ulp"].get<double>(), 0.95 * 300 / 2 * std::ldexp(1.0, 16 - 34));

  const Result plain = run({"quant", "--n", "300", "--k", "4", "--samples", "300", "--json"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("datapath_max_ulp_bound"));
  const Result text = run({"quant", "--n", "300", "--k", "4", "--samples", "300", "--exhaustive"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("bounds over every q code"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("dpath_bnd"), std::string::npos) << text.out;
}

// The cos^n lobes' grids (13 points each); F_mod's grid in part (a shard).
TEST(CliQuant, ExhaustiveGridOfEveryLobe) {
  for (const char* lobe : {"fmod", "blinn", "lut"}) {
    std::vector<std::string> args = {"quant", "--grid", "--lobe", lobe, "--input-bits", "16", "--samples", "2000", "--exhaustive", "--json"};
    if (std::string(lobe) == "fmod") args.insert(args.end(), {"--shard", "3/8"});
    const Result r = run(args);
    ASSERT_EQ(r.code, 0) << lobe << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.is_array());
    for (const auto& o : j) {
      const std::string at = std::string(lobe) + " n " + std::to_string(o["n"].get<double>());
      EXPECT_GE(o["datapath_max_ulp_bound"].get<double>(), o["datapath_max_ulp"].get<double>()) << at;
      EXPECT_GE(o["e2e_max_ulp_bound"].get<double>(), o["e2e_max_ulp"].get<double>()) << at;
    }
  }
}

// The plan's JSON and the run's quant.csv carry the bounds too (the CSV's
// new columns after the existing ones).
TEST(CliQuant, PlanJsonAndQuantCsvCarryTheBounds) {
  const Result r = run({"plan", std::string(LOBEFX_SCENE_DIR) + "/lut.toml", "--samples", "300", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["materials"].empty());
  for (const auto& m : j["materials"]) {
    EXPECT_GE(m["datapath_max_ulp_bound"].get<double>(), m["datapath_max_ulp"].get<double>()) << m["name"];
    EXPECT_GE(m["e2e_max_ulp_bound"].get<double>(), m["e2e_max_ulp"].get<double>()) << m["name"];
    EXPECT_EQ(m["bound"]["n_codes"], 1);
  }
  const Result text = run({"plan", std::string(LOBEFX_SCENE_DIR) + "/lut.toml", "--samples", "300"});
  EXPECT_NE(text.out.find("bound: datapath  e2e"), std::string::npos) << text.out;

  lobefx::PlanOptions po{300, 1};
  po.bounds = true;
  const lobefx::Plan p = lobefx::derive_plan(lobefx::load_scene(std::string(LOBEFX_SCENE_DIR) + "/lut.toml"), po);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lobefx_quant_csv_bounds";
  std::filesystem::create_directories(dir);
  const lobefx::cli::RunArgs args;
  std::ostringstream log;
  lobefx::cli::quant_step({args, dir, "", "", log, nullptr}, p);
  std::ifstream f(dir / "quant.csv");
  std::string header, row;
  std::getline(f, header);
  EXPECT_EQ(header,
            "material,n,k,datapath_max_ulp,arith_max_ulp,arith_rms_ulp,e2e_max_ulp,e2e_rms_ulp,model_max_rel,"
            "norm_max_rel,datapath_max_ulp_bound,e2e_max_ulp_bound");
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    ASSERT_TRUE(std::getline(f, row));
    std::vector<std::string> cells;
    std::istringstream cs(row);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 12u) << row;
    EXPECT_GE(std::stod(cells[10]), p.stats[i].datapath_max_ulp) << row;
    EXPECT_GE(std::stod(cells[11]), p.stats[i].e2e_max_ulp) << row;
  }
  std::filesystem::remove_all(dir);
}

TEST(CliQuant, TextReportsAndPrintsAReplayableWorstInput) {
  const Result r = run({"quant", "--n", "200", "--k", "1", "--samples", "2000"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"arith_max", "e2e_max", "model_rel", "worst e2e", "replay:", "eval --fixed"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(CliQuant, SeedMakesRunsReproducible) {
  const auto a = run({"quant", "--n", "500", "--k", "3", "--samples", "1000", "--seed", "5", "--json"});
  const auto b = run({"quant", "--n", "500", "--k", "3", "--samples", "1000", "--seed", "5", "--json"});
  const auto c = run({"quant", "--n", "500", "--k", "3", "--samples", "1000", "--seed", "6", "--json"});
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
}

// The worst input of a quant run, fed back through eval --fixed, shows the
// same error.
TEST(CliQuant, WorstInputReplaysThroughEvalFixed) {
  const auto q = nlohmann::json::parse(run({"quant", "--n", "10000", "--k", "1", "--samples", "4000", "--json"}).out);
  const auto& w = q["worst"];
  std::ostringstream csv;
  csv << "nx,ny,nz,hx,hy,hz,n,k\n";
  for (const char* key : {"nx", "ny", "nz", "hx", "hy", "hz", "n"})
    csv << lobefx::format_double(w[key].get<double>()) << ",";
  csv << w["k"].get<int>() << "\n";
  const Result r = run({"eval", "--fixed"}, csv.str());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream is(r.out);
  std::string header, row;
  std::getline(is, header);
  std::getline(is, row);
  std::vector<std::string> f;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
  ASSERT_EQ(f.size(), 12u);
  const double err = std::fabs(std::stod(f[10]) - std::stod(f[9])) * 65536;
  EXPECT_NEAR(err, q["e2e_max_ulp"].get<double>(), 1e-9);
}

TEST(CliQuant, BadArgumentsFail) {
  EXPECT_NE(run({"quant"}).code, 0);
  EXPECT_NE(run({"quant", "--n", "100"}).code, 0);
  EXPECT_NE(run({"quant", "--grid", "--n", "100", "--k", "1"}).code, 0);
  EXPECT_NE(run({"quant", "--n", "100", "--k", "1", "--mode", "acos"}).code, 0);
  EXPECT_NE(run({"quant", "--n", "100", "--k", "1", "--input-bits", "40"}).code, 0);
  EXPECT_NE(run({"quant", "--n", "100", "--k", "1", "--samples", "0"}).code, 0);
  const Result k = run({"quant", "--n", "5", "--k", "6"});
  EXPECT_NE(k.code, 0);
  EXPECT_NE(k.err.find("k"), std::string::npos) << k.err;
  const Result n = run({"quant", "--n", "20000", "--k", "1"});
  EXPECT_NE(n.code, 0);
  EXPECT_NE(n.err.find("n = 20000"), std::string::npos) << n.err;
}

const char* kHeader = "nx,ny,nz,hx,hy,hz,n,k\n";
const char* kOutHeader = "nx,ny,nz,hx,hy,hz,n,k,x,fmod_exact,fixed,fixed_raw";

TEST(CliEvalFixed, WritesTheInputsTheAngleAndBothValues) {
  const Result r = run({"eval", "--fixed"}, std::string(kHeader) +
                                                "0,0,1,0,0,1,100,2\n"
                                                "0,0,1,0.01,0,1,10000,1\n"
                                                "0,0,3,0,2,0,5,1\n");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream is(r.out);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, kOutHeader);
  std::getline(is, line);
  EXPECT_EQ(line, "0,0,1,0,0,1,100,2,0,1,1,65536");  // x = 0: y is exactly 1
  std::getline(is, line);
  EXPECT_EQ(line.rfind("0,0,1,0.01,0,1,10000,1,", 0), 0u) << line;
  std::getline(is, line);
  EXPECT_EQ(line, "0,0,3,0,2,0,5,1,1.5707963267948966,0,0,0");  // unnormalised input, t = 0
}

TEST(CliEvalFixed, TinyAndLongVectorsAreNormalisedFirst) {
  const Result r = run({"eval", "--fixed"}, std::string(kHeader) +
                                                "0,0,1e-300,0,0,5e-300,100,2\n"
                                                "0,0,1e300,0,0,3,100,2\n");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, std::string(kOutHeader) + "\n0,0,1e-300,0,0,5e-300,100,2,0,1,1,65536\n" +
                       "0,0,1e+300,0,0,3,100,2,0,1,1,65536\n");
}

// Everything after the six vector columns of an eval --fixed output row.
std::string results_of(const std::string& row) {
  std::size_t p = 0;
  for (int i = 0; i < 6; ++i) p = row.find(',', p) + 1;
  return row.substr(p);
}

std::vector<std::string> rows_of(const std::string& out) {
  std::vector<std::string> v;
  std::istringstream is(out);
  std::string line;
  std::getline(is, line);  // header
  while (std::getline(is, line)) v.push_back(line);
  return v;
}

// The exact angle is the one between the vectors scaled to unit length, as the
// unit's input stage sees them, at any scale: 1e-200 (where the unscaled cross
// product underflows to 0 and gave x = 0), 1 and 1e308 (where the unscaled
// length overflows) give the same row.
TEST(CliEvalFixed, ExactAngleIsOfTheScaledVectorsAtEveryScale) {
  const Result r = run({"eval", "--fixed"}, std::string(kHeader) +
                                                "1e-200,0,1e-200,0,0,1e-200,2,1\n"
                                                "1,0,1,0,0,1,2,1\n"
                                                "1e308,0,1e308,0,0,1e308,2,1\n"
                                                "1.5e308,1.5e308,0,1,1,0,2,1\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = rows_of(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;
  EXPECT_EQ(results_of(rows[0]), results_of(rows[1]));
  EXPECT_EQ(results_of(rows[2]), results_of(rows[1]));
  std::vector<double> f;
  std::stringstream ss(results_of(rows[0]));
  for (std::string c; std::getline(ss, c, ',');) f.push_back(std::stod(c));
  ASSERT_EQ(f.size(), 6u);
  EXPECT_NEAR(f[2], std::numbers::pi / 4, 1e-15);                       // x, not 0
  EXPECT_NEAR(f[3], lobefx::f_mod(std::numbers::pi / 4, 2, 1), 1e-15);  // fmod_exact, not 1
  EXPECT_NEAR(f[3], 0.4690366, 1e-7);
  EXPECT_LT(std::fabs(f[4] - f[3]) * 65536, 1.0);  // the unit agrees within an ulp
  EXPECT_EQ(results_of(rows[3]).substr(0, 6), "2,1,0,");  // parallel: x = 0
}

// A non-zero component below the smallest normal double has lost digits (the
// direction would not be the one typed): refused, naming the field.
TEST(CliEvalFixed, SubnormalComponentIsRefusedByName) {
  for (const auto& [row, field] : {std::pair{"1e-310,0,1,0,0,1,2,1", "nx"},
                                   {"0,0,1,0,-4e-320,1,2,1", "hy"}}) {
    const Result r = run({"eval", "--fixed"}, std::string(kHeader) + row + "\n");
    EXPECT_EQ(r.code, 1) << row;
    EXPECT_NE(r.err.find(std::string("field ") + field + " = "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("allowed: 0 or a magnitude of at least 2.2250738585072014e-308"),
              std::string::npos)
        << r.err;
  }
}

struct BadRow {
  const char* row;
  const char* field;
};

TEST(CliEvalFixed, BadRowsStopWithRowFieldValueAndRange) {
  const BadRow bad[] = {
      {"0,0,0,0,0,1,100,2", "|N|"},  {"0,0,1,0,0,0,100,2", "|H|"},  {"nan,0,1,0,0,1,100,2", "nx"},
      {"0,0,1,0,nan,1,100,2", "hy"}, {"0,0,1,0,0,inf,100,2", "hz"}, {"0,0,1,0,0,1,nan,2", "n"},
      {"0,0,1,0,0,1,0.5,1", "n"},    {"0,0,1,0,0,1,20000,1", "n"},  {"0,0,1,0,0,1,5.2,5", "n"},
      {"0,0,1,0,0,1,100,0", "k"},    {"0,0,1,0,0,1,100,1.5", "k"},  {"0,0,1,0,0,1,100,6", "k"},
      {"0,0,1,0,0,1,3,3", "k"},      {"0,0,1,0,0,1,100,x", "k"},    {"0,0,1,0,0,1,100", ""},
  };
  for (const BadRow& b : bad) {
    const Result r = run({"eval", "--fixed"}, std::string(kHeader) + "0,0,1,0,0,1,10,1\n" + b.row +
                                                  "\n0,0,1,0,0,1,10,1\n");
    EXPECT_EQ(r.code, 1) << b.row;
    // The good row before is written, the one after is not.
    EXPECT_EQ(r.out, std::string(kOutHeader) + "\n0,0,1,0,0,1,10,1,0,1,1,65536\n") << b.row;
    EXPECT_NE(r.err.find("row 2"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string(b.field)), std::string::npos) << r.err;
    if (*b.field) {
      EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
    }
  }
}

// With n = 1e10, k = 2^31 is below n: only a bound on k stops it before the
// narrowing to int (it was reported as k = -2147483648).
TEST(CliEvalFixed, HugeKIsReportedAsTyped) {
  const Result r = run({"eval", "--fixed"}, std::string(kHeader) + "0,0,1,0,0,1,1e10,2147483648\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("field k = 2147483648 is invalid"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("-2147483648"), std::string::npos) << r.err;
}

TEST(CliEvalFixed, WrongHeaderFails) {
  const Result r = run({"eval", "--fixed"}, "n,k,x\n100,2,0.1\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nx,ny,nz,hx,hy,hz,n,k"), std::string::npos) << r.err;
}

}  // namespace
