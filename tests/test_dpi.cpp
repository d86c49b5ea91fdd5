// The C ABI of the DPI-C golden model (sim/dpi/lobefx_dpi.h): the same bits
// as UnitModel, the unit's facts, and bad input as -1 / NULL with a message.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "lobefx_dpi.h"
#include "named_configs.hpp"
#include "unit_model.hpp"

namespace {

TEST(Dpi, EvalIsTheModelsBits) {
  for (const char* name : {"default", "narrow", "minimal"}) {
    void* h = lobefx_dpi_open(name);
    ASSERT_NE(h, nullptr) << lobefx_dpi_error();
    const lobefx::UnitModel m(lobefx::rtl_config(name));
    EXPECT_EQ(lobefx_dpi_latency(h), m.shape().latency);
    EXPECT_EQ(lobefx_dpi_input_bits(h), m.config().input_bits);
    EXPECT_EQ(lobefx_dpi_materials(h), static_cast<int>(m.materials().size()));
    EXPECT_EQ(std::string(lobefx_dpi_unit_hash(h)).size(), 16u);
    const auto f = m.config().input_fmt();
    std::uint64_t s = 12345;
    for (int i = 0; i < 20000; ++i) {
      lobefx::InputCodes c{};
      for (auto& v : c) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        v = f.min_raw() + static_cast<std::int64_t>((s >> 20) % static_cast<std::uint64_t>(f.max_raw() - f.min_raw() + 1));
      }
      const auto mat = static_cast<std::uint32_t>((s >> 8) % m.materials().size());
      long long y = -1, out = -1;
      ASSERT_EQ(lobefx_dpi_eval(h, c[0], c[1], c[2], c[3], c[4], c[5], static_cast<int>(mat), 0, &y, &out), 0)
          << lobefx_dpi_error();
      const auto e = m.eval(c, mat);
      ASSERT_EQ(y, e.y) << name << " vector " << i;
      ASSERT_EQ(out, e.out) << name << " vector " << i;
    }
    lobefx_dpi_close(h);
  }
}

TEST(Dpi, BadInputIsNamed) {
  EXPECT_EQ(lobefx_dpi_open("/nonexistent.toml"), nullptr);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("/nonexistent.toml"), std::string::npos) << lobefx_dpi_error();
  EXPECT_EQ(lobefx_dpi_open(""), nullptr);
  long long y = 7, out = 7;
  EXPECT_EQ(lobefx_dpi_eval(nullptr, 0, 0, 0, 0, 0, 0, 0, 0, &y, &out), -1);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("null handle"), std::string::npos);
  void* h = lobefx_dpi_open("narrow");  // 4-bit codes: -8..7
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(lobefx_dpi_eval(h, 8, 0, 0, 0, 0, 0, 0, 0, &y, &out), -1);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("input code 0 = 8 is outside [-8, 7]"), std::string::npos)
      << lobefx_dpi_error();
  EXPECT_EQ(lobefx_dpi_eval(h, 0, 0, 0, 0, 0, 0, 99, 0, &y, &out), -1);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("material 99 is outside"), std::string::npos) << lobefx_dpi_error();
  EXPECT_EQ(y, 7);  // nothing written
  lobefx_dpi_close(h);
  lobefx_dpi_close(nullptr);  // (like free)
}

// A handle is checked before use: one that lobefx_dpi_open did not return,
// one closed, one closed twice is -1 (or "", or nothing done) and a message,
// never a crash.
void expect_refused(void* h, const std::string& what) {
  long long y = 7, out = 7;
  EXPECT_EQ(lobefx_dpi_eval(h, 0, 0, 0, 0, 0, 0, 0, 0, &y, &out), -1) << what;
  EXPECT_NE(std::string(lobefx_dpi_error()).find("lobefx_dpi_eval: " + what), std::string::npos) << lobefx_dpi_error();
  EXPECT_EQ(y, 7);
  EXPECT_EQ(out, 7);
  EXPECT_EQ(lobefx_dpi_latency(h), -1);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("lobefx_dpi_latency: " + what), std::string::npos) << lobefx_dpi_error();
  EXPECT_EQ(lobefx_dpi_input_bits(h), -1);
  EXPECT_EQ(lobefx_dpi_materials(h), -1);
  EXPECT_STREQ(lobefx_dpi_unit_hash(h), "");
  EXPECT_NE(std::string(lobefx_dpi_error()).find("lobefx_dpi_unit_hash: " + what), std::string::npos)
      << lobefx_dpi_error();
}

TEST(Dpi, GarbageHandleIsRefused) {
  int not_a_unit[64] = {};
  for (void* g : {reinterpret_cast<void*>(0xdeadbeefULL), static_cast<void*>(not_a_unit)}) {
    char hex[32];
    std::snprintf(hex, sizeof hex, "%p", g);
    expect_refused(g, std::string(hex) + " is not an open handle");
    lobefx_dpi_close(g);  // nothing to close: said, not done
    EXPECT_NE(std::string(lobefx_dpi_error()).find("lobefx_dpi_close: " + std::string(hex) + " is not an open handle"),
              std::string::npos)
        << lobefx_dpi_error();
  }
}

TEST(Dpi, UseAfterCloseIsRefused) {
  void* h = lobefx_dpi_open("narrow");
  ASSERT_NE(h, nullptr) << lobefx_dpi_error();
  EXPECT_EQ(lobefx_dpi_input_bits(h), 4);
  lobefx_dpi_close(h);
  char hex[32];
  std::snprintf(hex, sizeof hex, "%p", h);
  expect_refused(h, std::string(hex) + " is not an open handle (closed already");
  // A handle is never handed out again: a unit opened later is not the closed one.
  void* later = lobefx_dpi_open("minimal");
  ASSERT_NE(later, nullptr);
  EXPECT_NE(later, h);
  EXPECT_EQ(lobefx_dpi_input_bits(h), -1);
  EXPECT_GT(lobefx_dpi_input_bits(later), 0);
  lobefx_dpi_close(later);
}

TEST(Dpi, DoubleCloseIsRefused) {
  void* h = lobefx_dpi_open("minimal");
  ASSERT_NE(h, nullptr) << lobefx_dpi_error();
  void* other = lobefx_dpi_open("narrow");  // untouched by h's closes
  ASSERT_NE(other, nullptr);
  lobefx_dpi_close(h);
  EXPECT_STREQ(lobefx_dpi_error(), "");
  lobefx_dpi_close(h);
  EXPECT_NE(std::string(lobefx_dpi_error()).find("lobefx_dpi_close: "), std::string::npos) << lobefx_dpi_error();
  EXPECT_NE(std::string(lobefx_dpi_error()).find("is not an open handle (closed already"), std::string::npos);
  long long y = -1, out = -1;
  EXPECT_EQ(lobefx_dpi_eval(other, 0, 0, 0, 0, 0, 0, 0, 0, &y, &out), 0) << lobefx_dpi_error();
  lobefx_dpi_close(other);
}

}  // namespace
