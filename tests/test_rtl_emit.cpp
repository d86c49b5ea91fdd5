// The RTL side of a configuration (core/rtl/rtl_emit.hpp, named_configs.hpp):
// the generated package carries the datapath's shape, the files it names
// exist and hold the model's tables, and the named configurations are one
// valid list.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "domain.hpp"
#include "rtl_emit.hpp"
#include "unit_model.hpp"
#include "file_text.hpp"

namespace lobefx {
namespace {

using testing_files::file_text;

namespace fs = std::filesystem;

// Every "localparam int NAME = V;" of a package text. Parsed by hand: GCC 12's
// <regex> trips -Wmaybe-uninitialized in the sanitizer build.
std::map<std::string, long long> int_params(const std::string& pkg) {
  std::map<std::string, long long> m;
  const std::string lead = "localparam int ";
  std::istringstream in(pkg);
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find(lead);
    if (at == std::string::npos) continue;
    std::istringstream fields(line.substr(at + lead.size()));
    std::string name, eq;
    long long v = 0;
    char semi = 0;
    if (fields >> name >> eq >> v >> semi && eq == "=" && semi == ';') m[name] = v;
  }
  return m;
}

TEST(NamedConfigs, OneListOfValidDistinctConfigurations) {
  const auto& names = rtl_config_names();
  ASSERT_EQ(names.size(), named_configs().size());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const auto& nc : named_configs()) {
    const UnitConfig c = rtl_config(nc.name);
    EXPECT_NO_THROW(c.validate()) << nc.name;
    EXPECT_FALSE(c.materials.empty()) << nc.name;
    EXPECT_FALSE(nc.purpose.empty()) << nc.name;
  }
  // default: every k in 1..k_max has a material.
  const UnitConfig d = rtl_config("default");
  std::set<int> ks;
  for (const auto& m : d.materials) ks.insert(m.k);
  EXPECT_EQ(static_cast<int>(ks.size()), d.k_max);
}

TEST(NamedConfigs, AnUnknownNameListsTheKnownOnes) {
  try {
    rtl_config("bogus");
    FAIL() << "no error";
  } catch (const DomainError& e) {
    const std::string what = e.what();
    for (const auto& n : rtl_config_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
    EXPECT_NE(what.find("config = bogus"), std::string::npos) << what;
    EXPECT_EQ(what.find("nan"), std::string::npos) << what;
  }
}

TEST(RtlEmit, PackageCarriesTheDatapathShape) {
  for (const auto& name : rtl_config_names()) {
    const UnitModel m(rtl_config(name));
    const DatapathShape& S = m.shape();
    const auto p = int_params(rtl_package_text(m, name, {"", "R", "C", "M"}));
    const std::map<std::string, long long> want = {
        {"B", S.input_bits}, {"F", S.in_frac},     {"QFULL_W", S.qfull_w}, {"QS", S.qs},
        {"Q_W", S.q_w},      {"RS", S.rs},          {"R_W", S.r_w},         {"TS", S.ts},
        {"T_W", S.t_w},      {"S2_W", S.s2_w},      {"WS", S.ws},           {"WR_W", S.wr_w},
        {"W_W", S.w_w},      {"CS", S.cs},          {"CE_W", S.ce_w},       {"C_W", S.c_w},
        {"POWER_STAGES", S.power_stages},           {"YS", S.ys},           {"Y_W", S.y_w},
        {"COEF_W", S.coef_w}, {"OS", S.os},         {"OUT_W", S.out_w},     {"LATENCY", S.latency},
        {"K_MAX", S.k_max},
        {"R_ENTRIES", static_cast<long long>(m.r_table().entries.size())},
        {"C_ENTRIES", static_cast<long long>(m.c_table().entries.size())},
        {"N_MAT", static_cast<long long>(m.materials().size())},
        {"MAT_W", m.config().material_word_bits()}};
    for (const auto& [k, v] : want) {
      ASSERT_TRUE(p.count(k)) << name << ": no " << k;
      EXPECT_EQ(p.at(k), v) << name << ": " << k;
    }
  }
}

TEST(RtlEmit, WritesThePackageAndTablesItNames) {
  const fs::path d = fs::temp_directory_path() / "lobefx_test_rtl_emit";
  fs::remove_all(d);
  const UnitModel m(rtl_config("narrow"));
  const RtlFiles f = emit_rtl(m, "narrow", d.string());
  for (const auto& path : {f.package, f.r_memh, f.c_memh, f.mat_memh}) {
    EXPECT_TRUE(fs::path(path).is_absolute()) << path;
    EXPECT_TRUE(fs::exists(path)) << path;
  }
  const std::string pkg = file_text(f.package);
  EXPECT_NE(pkg.find("localparam R_FILE = \"" + f.r_memh + "\""), std::string::npos);
  EXPECT_NE(pkg.find("localparam MAT_FILE = \"" + f.mat_memh + "\""), std::string::npos);
  // One data line per entry, after the comment lines.
  auto data_lines = [](const std::string& text) {
    std::istringstream s(text);
    std::size_t n = 0;
    for (std::string l; std::getline(s, l);) n += !l.empty() && l.rfind("//", 0) != 0;
    return n;
  };
  EXPECT_EQ(data_lines(file_text(f.r_memh)), m.r_table().entries.size());
  EXPECT_EQ(data_lines(file_text(f.c_memh)), m.c_table().entries.size());
  EXPECT_EQ(data_lines(file_text(f.mat_memh)), m.materials().size());
  fs::remove_all(d);
}

// A path is a string literal whatever it holds: a quote or a backslash
// escaped, a newline or a byte outside ASCII as an octal escape (raw, a
// newline or a quote ended the string: Verilator's "Unterminated string").
TEST(RtlEmit, PathsAreStringLiteralsWhateverTheyHold) {
  EXPECT_EQ(sv_string_literal("/tmp/r.memh"), "\"/tmp/r.memh\"");
  EXPECT_EQ(sv_string_literal("a\"b\\c\nd\te\x7f\xc3\xa9"), "\"a\\\"b\\\\c\\012d\\011e\\177\\303\\251\"");
  const fs::path d = fs::temp_directory_path() / "lobefx_test_rtl_emit_q\"uote\nline";
  fs::remove_all(d);
  const RtlFiles f = emit_rtl(UnitModel(rtl_config("narrow")), "narrow", d.string());
  const std::string pkg = file_text(f.package);
  EXPECT_NE(pkg.find("localparam R_FILE = " + sv_string_literal(f.r_memh) + ";"), std::string::npos) << pkg;
  EXPECT_NE(pkg.find("lobefx_test_rtl_emit_q\\\"uote\\012line/lobefx_r.memh\";"), std::string::npos) << pkg;
  fs::remove_all(d);
}

TEST(RtlEmit, MaterialIndexBits) {
  EXPECT_EQ(rtl_material_index_bits(1), 1);
  EXPECT_EQ(rtl_material_index_bits(2), 1);
  EXPECT_EQ(rtl_material_index_bits(3), 2);
  EXPECT_EQ(rtl_material_index_bits(4), 2);
  EXPECT_EQ(rtl_material_index_bits(5), 3);
  EXPECT_EQ(rtl_material_index_bits(256), 8);
  EXPECT_EQ(rtl_material_index_bits(257), 9);
}

}  // namespace
}  // namespace lobefx
