// Co-simulation of the verilated RTL against the C++ golden model
// (sim/verilator/cosim.hpp), every configuration.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cosim.hpp"
#include "rtl_emit.hpp"

namespace lobefx::cosim {
namespace {

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lobefx_test_" + name)).string();
}

void expect_clean(const RunResult& r, std::uint64_t vectors, const std::string& what) {
  EXPECT_EQ(r.vectors, vectors) << what;
  EXPECT_EQ(r.mismatches, 0u) << what << "\n" << (r.first ? r.first->report() : "");
  EXPECT_EQ(r.lost, 0u) << what;
  EXPECT_EQ(r.extra, 0u) << what;
  EXPECT_EQ(r.outputs, vectors) << what;
}

class PerConfig : public ::testing::TestWithParam<std::string> {};

// >= 1e5 seeded random vectors with back-pressure and input gaps.
TEST_P(PerConfig, RandomVectorsWithBackPressure) {
  auto h = make_harness(GetParam());
  RunOptions o;
  o.seed = 7;
  o.stall = 0.3;
  o.gap = 0.2;
  const std::uint64_t n = 100000;
  const RunResult r = h->run(random_source(h->model(), 7, n), o);
  expect_clean(r, n, GetParam());
  EXPECT_EQ(r.latency_min, static_cast<std::uint64_t>(h->latency()));
  EXPECT_GT(r.latency_max, r.latency_min);  // back-pressure did stall it
}

// Zero-delay mode: one result per clock once the pipeline is full.
TEST_P(PerConfig, ZeroDelayOneResultPerClock) {
  auto h = make_harness(GetParam());
  RunOptions o;
  o.zero_delay = true;
  const std::uint64_t n = 20000;
  const RunResult r = h->run(random_source(h->model(), 11, n), o);
  expect_clean(r, n, GetParam());
  const auto L = static_cast<std::uint64_t>(h->latency());
  EXPECT_EQ(r.latency_min, L);
  EXPECT_EQ(r.latency_max, L);
  // reset (2) + n input cycles + L to drain + the extra-output watch (2L + 5).
  EXPECT_LE(r.cycles, n + 3 * L + 8);
  EXPECT_EQ(h->model().shape().latency, h->latency());
}

TEST_P(PerConfig, DirectedCorners) {
  auto h = make_harness(GetParam());
  const auto vs = directed_vectors(h->model());
  for (double stall : {0.0, 0.5}) {
    RunOptions o;
    o.stall = stall;
    o.gap = stall / 2;
    const RunResult r = h->run(list_source(vs), o);
    expect_clean(r, vs.size(), GetParam() + " stall " + std::to_string(stall));
  }
  // The corners do reach what they are meant to: zero from t <= 0, zero from
  // the cut, y = 1 at x = 0, every material and every k.
  bool t_le0 = false, cut = false, one = false, sat = false;
  std::vector<bool> mat(h->model().materials().size()), k(h->model().config().k_max + 1);
  const std::int64_t one_y = std::int64_t{1} << h->model().config().y_frac;
  const std::int64_t o_max = h->model().config().out_fmt().max_raw();
  for (const auto& v : vs) {
    const StageTrace t = h->model().trace(v.in, v.material);
    t_le0 |= t.t_le0;
    cut |= t.cut && !t.t_le0;
    one |= t.y == one_y;
    sat |= h->model().config().normalise && t.out == o_max;
    mat[v.material] = true;
    k[t.k] = true;
  }
  EXPECT_TRUE(t_le0);
  EXPECT_TRUE(cut);
  EXPECT_TRUE(one);
  for (bool b : mat) EXPECT_TRUE(b);
  for (int j = 1; j <= h->model().config().k_max; ++j) EXPECT_TRUE(k[j]) << "k = " << j;
  if (GetParam() == "narrow") {
    EXPECT_TRUE(sat) << "the normalise stage saturates in narrow";
  }
}

// Reset in mid-stream: in-flight results are dropped, what follows matches.
TEST_P(PerConfig, ResetInMidStream) {
  auto h = make_harness(GetParam());
  RunOptions o;
  o.stall = 0.25;
  o.reset_after = {100, 101, 500, 1999};
  const std::uint64_t n = 3000;
  const RunResult r = h->run(random_source(h->model(), 3, n), o);
  EXPECT_EQ(r.vectors, n);
  EXPECT_EQ(r.mismatches, 0u) << (r.first ? r.first->report() : "");
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.extra, 0u);
  EXPECT_GT(r.flushed, 0u);
  EXPECT_EQ(r.outputs + r.flushed, n);
}

// Random initial state (Verilator +verilator+rand+reset+2, several seeds):
// after the synchronous reset everything matches.
TEST_P(PerConfig, RandomInitialStateThenReset) {
  auto h = make_harness(GetParam());
  for (std::uint32_t seed : {1u, 2u, 77u, 12345u}) {
    RunOptions o;
    o.rand_reset = 2;
    o.rand_seed = seed;
    o.stall = 0.2;
    o.seed = seed;
    const std::uint64_t n = 5000;
    const RunResult r = h->run(random_source(h->model(), seed, n), o);
    expect_clean(r, n, GetParam() + " rand seed " + std::to_string(seed));
  }
}

INSTANTIATE_TEST_SUITE_P(Cosim, PerConfig, ::testing::Values("default", "narrow", "minimal"),
                         [](const auto& i) { return i.param; });

// The checker is tested: a model with one rounding changed (y = p >> YS,
// truncating, instead of half-up) is caught, with a report of both sides'
// stages and a waveform around the first mismatch.
TEST(CosimChecker, AlteredRoundingIsCaught) {
  auto h = make_harness("default");
  const UnitModel& m = h->model();
  const UnitConfig& c = m.config();
  const int ys = c.c_frac - c.y_frac, os = c.coef_frac + c.y_frac - c.out_frac;
  const Reference altered = [&](const Vector& v) {
    const StageTrace t = m.trace(v.in, v.material);
    UnitOutput u;
    u.y = (t.t_le0 || t.cut) ? 0 : (t.p[c.k_max - 1] >> ys);  // the one changed rounding
    const auto prod = static_cast<unsigned __int128>(t.coef) * static_cast<unsigned __int128>(u.y);
    const auto o = static_cast<std::int64_t>((prod + (static_cast<unsigned __int128>(1) << (os - 1))) >> os);
    u.out = std::min(o, c.out_fmt().max_raw());
    return u;
  };
  RunOptions o;
  o.stall = 0.3;
  o.mismatch_trace = tmp_path("altered.fst");
  std::filesystem::remove(o.mismatch_trace);
  const RunResult r = h->run(random_source(m, 5, 20000), altered, o);
  EXPECT_GT(r.mismatches, 1000u);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.extra, 0u);
  ASSERT_TRUE(r.first.has_value());
  const Mismatch& mm = *r.first;
  EXPECT_NE(mm.rtl.y, mm.model.y);
  // The RTL agrees with the true model on that vector, and the report shows
  // both sides' stages: the RTL's q, theta2, w, c as the model traces them.
  EXPECT_EQ(mm.rtl.y, m.eval(mm.v.in, mm.v.material).y);
  const StageTrace t = m.trace(mm.v.in, mm.v.material);
  const std::string rep = mm.report();
  EXPECT_NE(rep.find("q_full = "), std::string::npos) << rep;
  EXPECT_NE(rep.find("q = " + std::to_string(t.q) + " "), std::string::npos) << rep;
  EXPECT_NE(rep.find("theta2 = " + std::to_string(t.theta2) + " "), std::string::npos) << rep;
  EXPECT_NE(rep.find("w = " + std::to_string(t.w) + " "), std::string::npos) << rep;
  EXPECT_NE(rep.find("c = " + std::to_string(t.c) + " "), std::string::npos) << rep;
  EXPECT_EQ(rep.find("not captured"), std::string::npos) << rep;
  EXPECT_EQ(mm.trace_file, o.mismatch_trace);
  ASSERT_TRUE(std::filesystem::exists(o.mismatch_trace));
  EXPECT_GT(std::filesystem::file_size(o.mismatch_trace), 100u);
  std::filesystem::remove(o.mismatch_trace);
}

// Leftovers are failures: outputs still expected when the run gives up.
TEST(CosimChecker, LeftoversAreLost) {
  auto h = make_harness("narrow");
  RunOptions o;
  o.stall = 0.98;
  o.max_idle_cycles = 0;
  const RunResult r = h->run(random_source(h->model(), 1, 200), o);
  EXPECT_GT(r.lost, 0u);
  EXPECT_FALSE(r.ok());
}

TEST(CosimTrace, WholeRunWaveform) {
  auto h = make_harness("narrow");
  RunOptions o;
  o.trace_file = tmp_path("whole.fst");
  const RunResult r = h->run(random_source(h->model(), 2, 300), o);
  EXPECT_TRUE(r.ok());
  ASSERT_TRUE(std::filesystem::exists(o.trace_file));
  EXPECT_GT(std::filesystem::file_size(o.trace_file), 100u);
  std::filesystem::remove(o.trace_file);
}

// Seeded vectors are replayable: vector i depends on (seed, i) alone.
TEST(CosimRandom, Replayable) {
  auto m = golden_model("default");
  const Vector a = random_vector(*m, 99, 12345), b = random_vector(*m, 99, 12345);
  EXPECT_EQ(a.in, b.in);
  EXPECT_EQ(a.material, b.material);
  const Vector c = random_vector(*m, 100, 12345);
  EXPECT_NE(a.in, c.in);
}

// Jobs: independent models on several threads add up.
TEST(CosimJobs, TwoJobs) {
  CosimOptions o;
  o.config = "minimal";
  o.vectors = 20001;
  o.jobs = 2;
  o.stall = 0.1;
  const CosimResult r = run_cosim(o);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.vectors, 20001u);
  EXPECT_EQ(r.latency_cycles, static_cast<std::uint64_t>(golden_model("minimal")->config().k_max - 1 + 4));
  EXPECT_GT(r.throughput, 0.5);
  EXPECT_GT(r.vectors_per_second, 0);
}

// Every input code of the narrow configuration: 2^(6B) = 2^24 (N, H) codes.
// Fast suite: every code, materials taking turns (each code once).
VectorSource all_codes(const UnitModel& m, bool every_material) {
  const int B = m.config().input_bits;
  const std::uint64_t codes = std::uint64_t{1} << (6 * B);
  const std::uint64_t nm = m.materials().size();
  const std::int64_t half = std::int64_t{1} << (B - 1), mask = (std::int64_t{1} << B) - 1;
  return [=](std::uint64_t i, Vector& v) {
    const std::uint64_t code = every_material ? i / nm : i;
    if (code >= codes) return false;
    for (int c = 0; c < 6; ++c) {
      const std::int64_t raw = static_cast<std::int64_t>(code >> (B * c)) & mask;
      v.in[c] = raw >= half ? raw - (mask + 1) : raw;
    }
    v.material = static_cast<std::uint32_t>(i % nm);
    return true;
  };
}

TEST(CosimExhaustive, NarrowEveryInputCode) {
  auto h = make_harness("narrow");
  RunOptions o;
  o.zero_delay = true;
  const RunResult r = h->run(all_codes(h->model(), false), o);
  expect_clean(r, std::uint64_t{1} << 24, "narrow, every code");
}

// Slow suite: every code with every material.
TEST(CosimExhaustiveSlow, NarrowEveryInputCodeEveryMaterial) {
  auto h = make_harness("narrow");
  RunOptions o;
  o.zero_delay = true;
  const RunResult r = h->run(all_codes(h->model(), true), o);
  expect_clean(r, (std::uint64_t{1} << 24) * h->model().materials().size(), "narrow, every code x material");
}

}  // namespace
}  // namespace lobefx::cosim
