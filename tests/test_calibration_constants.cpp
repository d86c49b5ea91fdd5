// The osu018 delay and area model's constants are the calibration's fits:
// the block fits fit.py makes of sim/synth/calibration/cal.csv (and its
// report, fit.txt, is that fit), the per-kind area factors area_factors.csv
// holds (and fit_units.py, run against the measured units, fits the same
// factors: slow). constants.py refuses a malformed factors file, naming the
// file, the line and the value.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "area_model.hpp"
#include "timing_model.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
const std::string kCal = LOBEFX_CALIBRATION_DIR;
const std::string kPython = LOBEFX_PYTHON;

struct ScriptRun {
  int code;
  std::string out;
};
ScriptRun run(const std::string& cmd) {
  ScriptRun r{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::array<char, 4096> b{};
  for (std::size_t n; (n = std::fread(b.data(), 1, b.size(), p)) > 0;) r.out.append(b.data(), n);
  r.code = pclose(p);
  return r;
}

std::string text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The model's fields the block fits set, by fit.py's names.
std::map<std::string, double> block_fields(const TargetModel& m) {
  return {{"mul_c0", m.mul_c0},   {"mul_c1", m.mul_c1},   {"mul_a2", m.mul_a2},     {"mul_a1", m.mul_a1},
          {"smul_c0", m.smul_c0}, {"smul_c1", m.smul_c1}, {"smul_a2", m.smul_a2},   {"smul_a1", m.smul_a1},
          {"add_c0", m.add_c0},   {"add_c1", m.add_c1},   {"add_a1", m.add_a1},     {"cmpc_c0", m.cmpc_c0},
          {"cmpc_c1", m.cmpc_c1}, {"cmpc_a1", m.cmpc_a1}, {"rom_c0", m.rom_c0},     {"rom_ca", m.rom_ca},
          {"rom_cd", m.rom_cd},   {"rom_a0", m.rom_a0},   {"rom_ae", m.rom_ae},     {"rom_ad", m.rom_ad},
          {"romi_c0", m.romi_c0}, {"romi_ca", m.romi_ca}, {"romi_cd", m.romi_cd},   {"romi_a0", m.romi_a0},
          {"romi_aa", m.romi_aa}, {"romi_ad", m.romi_ad}, {"romi_as", m.romi_as},   {"shr_c0", m.shr_c0},
          {"shr_c1", m.shr_c1},   {"t_reg", m.t_reg},     {"flop_area", m.flop_area}};
}

std::map<std::string, double> factors_csv(const std::string& path) {
  std::map<std::string, double> f;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "kind,factor") << path;
  while (std::getline(in, line)) {
    const auto c = line.find(',');
    f[line.substr(0, c)] = std::stod(line.substr(c + 1));
  }
  return f;
}

TEST(CalibrationConstants, FitReportIsTheFitOfCalCsv) {
  const ScriptRun r = run(kPython + " " + kCal + "/fit.py " + kCal + "/cal.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, text(kCal + "/fit.txt")) << "fit.txt is not fit.py's report of cal.csv: regenerate it";
}

TEST(CalibrationConstants, TheModelUsesTheBlockFitsOfCalCsv) {
  const ScriptRun r = run(kPython + " " + kCal + "/fit.py --json " + kCal + "/cal.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto fitted = nlohmann::json::parse(r.out);
  const auto used = block_fields(target_model("asic-osu018"));
  EXPECT_EQ(fitted.size(), used.size());
  for (const auto& [k, v] : used) {
    ASSERT_TRUE(fitted.contains(k)) << k;
    EXPECT_EQ(v, fitted[k].get<double>()) << k;
  }
}

TEST(CalibrationConstants, TheModelUsesTheAreaFactorsOfAreaFactorsCsv) {
  const auto f = factors_csv(kCal + "/area_factors.csv");
  const TargetModel& m = target_model("asic-osu018");
  EXPECT_EQ(f.size(), static_cast<std::size_t>(kAreaKinds));
  for (int k = 0; k < kAreaKinds; ++k) {
    const char* n = name(static_cast<AreaKind>(k));
    ASSERT_TRUE(f.count(n)) << n;
    EXPECT_EQ(m.area_factor[k], f.at(n)) << n;
  }
}

// The factors fitted again from the measured units (fit_units.py runs
// `lobefx plan` on each): the file the build reads is that fit.
TEST(CalibrationConstantsSlow, AreaFactorsAreTheFitOfTheMeasuredUnits) {
  const fs::path out = fs::temp_directory_path() / "area_factors.csv";
  const ScriptRun r = run(kPython + " " + kCal + "/fit_units.py --factors " + out.string() + " " + LOBEFX_BIN);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("left out"), std::string::npos) << "a measured unit is not the plan's: " << r.out;
  EXPECT_EQ(text(out.string()), text(kCal + "/area_factors.csv"));
}

// constants.py on a broken factors file: exit 1, the file, line and value named.
TEST(CalibrationConstants, AMalformedFactorsFileIsNamed) {
  const fs::path d = fs::temp_directory_path() / "constants";
  fs::create_directories(d);
  const std::string good = text(kCal + "/area_factors.csv");
  struct Case {
    std::string csv, message;
  };
  const std::string bad_value = std::string(good).replace(good.find("mul,"), 4, "mul,x");
  const Case cases[] = {
      {"kind;factor\n", "factors.csv:1: the header must be 'kind,factor'"},
      {"kind,factor\nmul,0.8\ncmul,0.9\n", "factors.csv: no factor for smul, interp, table, adder, compare, reg, square"},
      {"kind,factor\nmul,-1\n", "factors.csv:2: factor '-1' of mul: a number in (0, 10)"},
      {"kind,factor\nfoo,1\n", "factors.csv:2: 'foo,1': a kind (mul, cmul,"},
      {"kind,factor\nmul,1\nmul,1\n", "factors.csv:3: mul given twice"},
      {bad_value, "factor 'x"},
  };
  for (const auto& c : cases) {
    const std::string csv = (d / "factors.csv").string(), out = (d / "out.hpp").string();
    std::ofstream(csv) << c.csv;
    fs::remove(out);
    const ScriptRun r = run(kPython + " " + kCal + "/constants.py " + out + " " + kCal + "/cal.csv " + csv);
    EXPECT_NE(r.code, 0) << c.csv;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.csv;
  }
}

}  // namespace
}  // namespace lobefx
