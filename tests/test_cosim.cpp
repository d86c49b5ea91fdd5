// Co-simulation of the verilated RTL against the C++ golden model
// (sim/cosim/cosim.hpp), every named configuration.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cosim.hpp"
#include "domain.hpp"
#include "fixed_point.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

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

// Every named configuration is verilated at run time (into the build tree's
// cache) and loads as a harness of its own name with the package's latency.
// CTest runs this first, as the fixture the co-simulation tests share.
TEST(NamedUnits, EachIsVerilatedAndLoads) {
  ASSERT_FALSE(configs().empty());
  for (const auto& name : configs()) {
    const auto u = named_unit(name);
    EXPECT_EQ(u->name(), name);
    auto h = u->make_harness();
    EXPECT_EQ(h->config(), name);
    EXPECT_EQ(h->latency(), golden_model(name)->shape().latency) << name;
    EXPECT_EQ(named_unit(name), u) << "verilated once per process";
  }
  EXPECT_THROW(named_unit("bogus"), DomainError);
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

// Every saturation and clamp a unit can reach is reached by some directed
// vector. Whether one is reachable comes from the unit's constants (widths,
// rounding, tables, materials); whether a vector reaches it from the model's
// own stage values (UnitModel::trace), each clamp's input before it clamps.
struct Clamp {
  const char* name;
  bool reachable = false;
  bool reached = false;
};

void expect_every_clamp_reached(const UnitModel& m, const std::vector<Vector>& vs, const std::string& what) {
  using fx::i128;
  const UnitConfig& c = m.config();
  const int qs = c.qfull_frac() - c.q_frac;
  const bool half_up = c.rounding == fx::Rounding::half_up;
  const std::int64_t two = std::int64_t{1} << (c.qfull_frac() + 1);
  const std::int64_t q_max = c.q_fmt().max_raw();
  const std::int64_t q_lim = (std::int64_t{1} << (c.q_frac + 1 - c.r_range_bits)) - 1;
  const std::int64_t one = std::int64_t{1} << c.c_frac;
  const int ts = c.q_frac + c.r_frac - c.theta2_frac, os = c.coef_frac + c.y_frac - c.out_frac;
  const int cs = c.w_frac + 2 - c.c_addr_bits, psh = c.n_frac_bits + c.n_int_bits;
  const std::int64_t n_top = c.n_fmt().max_raw();
  const auto& C = m.c_table().entries;
  auto rnd = [&](i128 v, int s) { return fx::shift_round(v, s, c.rounding); };
  auto c_interp = [&](std::int64_t w) {
    const auto i = static_cast<std::size_t>(w >> cs);
    return C[i] + static_cast<std::int64_t>(rnd(i128{C[i + 1] - C[i]} * (w & ((std::int64_t{1} << cs) - 1)), cs));
  };
  auto raw_s2 = [&](const MaterialConsts& mc, std::int64_t n) { return rnd(i128{n} * mc.s2_slope, psh); };
  auto raw_coef = [&](const MaterialConsts& mc, std::int64_t n) {
    return rnd(i128{n} * mc.coef_slope, psh) + mc.coef_offset;
  };
  auto out_raw = [&](std::int64_t coef, std::int64_t y) { return rnd(i128{coef} * y, os); };

  enum { kQSat, kRange, kCut, kCLow, kCHigh, kTheta2, kOut, kS2, kCoefLow, kCoefHigh, kDot, kCount };
  Clamp k[kCount] = {{"q saturates below 2 (rounds up to 2.0, t_le0 low)"},
                     {"the R table's range cut (q > q_lim, t_le0 low)"},
                     {"the cut w >= W_CUT (t_le0 and q_hi low)"},
                     {"C's interpolation below 0 (clamped to 0)"},
                     {"C's interpolation above 1 (clamped to 1)"},
                     {"theta2 saturates"},
                     {"out saturates"},
                     {"a per-pixel s2 saturates"},
                     {"a per-pixel coef clamped to 0"},
                     {"a per-pixel coef clamped to its maximum"},
                     {"dot mode: 2 - 2 N.H below 0, clamped to 0"}};
  // Reachable. q: q_full = 2 - 2 ulp(q_full) is in the window [2 - half, 2)
  // once half >= 2 (dot: N.H = 1 code; chord: a sum of three squares, being 6
  // mod 8); with half = 1 only 2 - 1 is, which neither mode gives (odd in dot,
  // 7 mod 8 in chord).
  k[kQSat].reachable = half_up && qs >= 2;
  k[kRange].reachable = c.r_range_bits > 0;
  k[kCut].reachable = true;  // s2 >= 1: w reaches (pi/2)^2 before q does 2
  // C decreases toward the cut: its smallest value below the cut is at W_CUT - 1.
  k[kCLow].reachable = c_interp(m.w_cut() - 1) < 0;
  for (std::int64_t w = 0; w < m.w_cut(); w += std::int64_t{1} << cs)  // the largest values are the entries
    k[kCHigh].reachable = k[kCHigh].reachable || C[static_cast<std::size_t>(w >> cs)] > one;
  std::int64_t r_max = 0;
  for (auto e : m.r_table().entries) r_max = std::max(r_max, e);
  k[kTheta2].reachable = rnd(i128{q_lim} * r_max, ts) > c.theta2_fmt().max_raw();  // an upper bound
  for (const MaterialConsts& mc : m.materials()) {
    // y = 1 at x = 0 is the largest y.
    const std::int64_t y1 = std::int64_t{1} << c.y_frac;
    if (!mc.per_pixel) {
      k[kOut].reachable = k[kOut].reachable || (c.normalise && out_raw(mc.coef, y1) > c.out_fmt().max_raw());
      continue;
    }
    for (std::int64_t n = 0; n <= n_top; ++n) {
      const MaterialConsts px = m.pixel_consts(mc, n);
      k[kOut].reachable = k[kOut].reachable || (c.normalise && out_raw(px.coef, y1) > c.out_fmt().max_raw());
      k[kS2].reachable = k[kS2].reachable || raw_s2(mc, n) > c.s2_fmt().max_raw();
      k[kCoefLow].reachable = k[kCoefLow].reachable || (c.normalise && raw_coef(mc, n) < 0);
      k[kCoefHigh].reachable = k[kCoefHigh].reachable || (c.normalise && raw_coef(mc, n) > c.coef_fmt().max_raw());
    }
  }
  k[kDot].reachable = c.mode == AngleMode::dot;  // N = H = the largest codes: N.H = 3

  for (const Vector& v : vs) {
    const StageTrace t = m.trace(v.in, v.material, v.n);
    const MaterialConsts& mc = m.materials()[v.material];
    const bool live = !t.t_le0 && !t.q_hi && !t.cut;
    const i128 q_r = qs > 0 ? rnd(t.q_full, qs) : i128{t.q_full} << -qs;
    k[kQSat].reached |= !t.t_le0 && q_r > q_max;
    k[kRange].reached |= !t.t_le0 && t.q_hi;
    k[kCut].reached |= !t.t_le0 && !t.q_hi && t.cut;
    k[kCLow].reached |= live && t.c_i < 0;
    k[kCHigh].reached |= live && t.c_i > one;
    k[kTheta2].reached |= rnd(i128{t.q} * t.r, ts) > c.theta2_fmt().max_raw();
    k[kOut].reached |= c.normalise && out_raw(t.coef, t.y) > c.out_fmt().max_raw();
    if (mc.per_pixel) {
      k[kS2].reached |= raw_s2(mc, v.n) > c.s2_fmt().max_raw();
      // Observable: coef meets a nonzero y.
      k[kCoefLow].reached |= c.normalise && raw_coef(mc, v.n) < 0 && t.y > 0;
      k[kCoefHigh].reached |= c.normalise && raw_coef(mc, v.n) > c.coef_fmt().max_raw() && t.y > 0;
    }
    if (c.mode == AngleMode::dot) k[kDot].reached |= 2 * i128{t.d[0] + t.d[1] + t.d[2]} > two;
  }
  for (const Clamp& x : k) {
    if (x.reachable) {
      EXPECT_TRUE(x.reached) << what << ": no directed vector reaches " << x.name;
    } else {
      EXPECT_FALSE(x.reached) << what << ": " << x.name << " was reached though judged out of reach";
    }
  }
}

TEST(CosimCorners, EverySaturationAndClampIsReachedInTheNamedConfigs) {
  for (const auto& name : configs()) {
    const auto m = golden_model(name);
    expect_every_clamp_reached(*m, directed_vectors(*m), name);
  }
}

// The example scenes and the mutation run's dot-mode plan (sim/mutation).
TEST(CosimCorners, EverySaturationAndClampIsReachedInTheExampleScenePlans) {
  const std::string dir = LOBEFX_SCENE_DIR;
  for (const std::string scene : {"glossy", "mixed", "glossmap", "glossmap-mixed", "extreme", "../mutation/dot"}) {
    const Plan p = derive_plan(load_scene(dir + "/" + scene + ".toml"), {300, 1});
    const UnitModel m(p.cfg);
    expect_every_clamp_reached(m, directed_vectors(m), scene);
  }
}

// The aiming tools land where they are aimed, in both angle modes.
TEST(CosimCorners, CodesLandInTheirQWindow) {
  for (const auto& name : configs()) {
    const auto m = golden_model(name);
    const UnitConfig& c = m->config();
    for (std::int64_t q : {std::int64_t{0}, std::int64_t{4}, std::int64_t{1} << c.q_frac, c.q_fmt().max_raw()}) {
      const auto [lo, hi] = q_full_window(*m, q);
      const auto codes = codes_for_q(*m, q);
      if (lo > hi) {
        EXPECT_FALSE(codes.has_value()) << name << " q " << q;
        continue;
      }
      ASSERT_TRUE(codes.has_value()) << name << " q " << q;
      const StageTrace t = m->trace(*codes, 0);
      EXPECT_EQ(t.q, q) << name;
      EXPECT_GE(t.q_full, lo) << name;
      EXPECT_LE(t.q_full, hi) << name;
    }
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

INSTANTIATE_TEST_SUITE_P(Cosim, PerConfig, ::testing::ValuesIn(configs()), [](const auto& i) { return i.param; });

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

// The stage scoreboard runs where it can: the named units show lobefx_top's
// stages, so every stage of every vector is compared against the golden
// model; with another reference (or check_stages off) only the outputs are.
TEST_P(PerConfig, EveryStageIsScoreboardedAgainstTheGoldenModel) {
  auto h = make_harness(GetParam());
  EXPECT_TRUE(h->has_stage_probe());
  RunOptions o;
  o.stall = 0.2;
  o.gap = 0.1;
  const RunResult r = h->run(random_source(h->model(), 3, 5000), o);
  expect_clean(r, 5000, GetParam());
  EXPECT_TRUE(r.stages_checked);
  EXPECT_EQ(r.stage_mismatches, 0u);
  const UnitModel& m = h->model();
  const RunResult with_ref =
      h->run(random_source(m, 3, 500), [&m](const Vector& v) { return m.eval(v.in, v.material, v.n); }, o);
  EXPECT_TRUE(with_ref.ok());
  EXPECT_FALSE(with_ref.stages_checked);
  o.check_stages = false;
  EXPECT_FALSE(h->run(random_source(m, 3, 500), o).stages_checked);
}

// The watchdog counts only cycles in which out_ready is high: back-pressure
// on 99 % of the cycles is slow, not a hang.
TEST(CosimWatchdog, HeavyBackPressureIsNotAHang) {
  auto h = make_harness("narrow");
  RunOptions o;
  o.stall = 0.99;
  o.gap = 0.5;
  o.watchdog_cycles = 0;  // fires after latency cycles without progress
  const RunResult r = h->run(random_source(h->model(), 2, 300), o);
  EXPECT_FALSE(r.hang.has_value()) << r.hang->report();
  expect_clean(r, 300, "narrow, stall 0.99");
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

// A waveform path that cannot be created is an error before the run, not a
// run that writes nothing; a mismatch trace that was not needed is not left
// behind by the check.
TEST(CosimTrace, AnUncreatablePathIsAnErrorBeforeTheRun) {
  const std::string bad = "/nonexistent_lobefx_dir/run.fst";
  for (int which = 0; which < 2; ++which) {
    CosimOptions o;
    o.config = "narrow";
    o.vectors = 1000;
    (which == 0 ? o.trace_file : o.mismatch_trace) = bad;
    try {
      run_cosim(o);
      ADD_FAILURE() << "no error for an uncreatable " << (which == 0 ? "trace" : "mismatch trace");
    } catch (const std::runtime_error& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(bad), std::string::npos) << w;
      EXPECT_NE(w.find(which == 0 ? "the trace file" : "the mismatch trace file"), std::string::npos) << w;
    }
  }
  auto h = make_harness("narrow");
  RunOptions ro;
  ro.trace_file = bad;
  EXPECT_THROW(h->run(random_source(h->model(), 1, 10), ro), std::runtime_error);
  CosimOptions ok;
  ok.config = "narrow";
  ok.vectors = 1000;
  ok.mismatch_trace = tmp_path("unneeded_mismatch.fst");
  std::filesystem::remove(ok.mismatch_trace);
  EXPECT_TRUE(run_cosim(ok).ok());
  EXPECT_FALSE(std::filesystem::exists(ok.mismatch_trace));
}

// A run longer than the progress interval reports how far it is (vectors
// done of all, rate, ETA), from every job together; a shorter one does not.
TEST(CosimProgress, ALongRunReportsAShortOneStaysQuiet) {
  for (int jobs : {1, 2}) {
    std::vector<Progress> seen;
    CosimOptions o;
    o.config = "narrow";
    o.vectors = 400000;
    o.jobs = jobs;
    o.directed = true;
    o.progress_interval = 0.01;
    o.progress = [&seen](const Progress& p) { seen.push_back(p); };
    const CosimResult r = run_cosim(o);
    EXPECT_TRUE(r.ok());
    ASSERT_FALSE(seen.empty()) << jobs << " jobs";
    std::uint64_t last = 0;
    for (const Progress& p : seen) {
      EXPECT_EQ(p.total, r.vectors) << jobs << " jobs";  // the directed corners too
      EXPECT_LE(p.done, p.total);
      EXPECT_GE(p.done, last);
      last = p.done;
      EXPECT_GT(p.seconds, 0);
    }
    const std::string line = seen.back().line();
    EXPECT_NE(line.find(" / " + std::to_string(r.vectors) + " vectors ("), std::string::npos) << line;
    EXPECT_NE(line.find("vectors/s"), std::string::npos) << line;
    EXPECT_NE(line.find("ETA"), std::string::npos) << line;
  }
  std::vector<Progress> none;
  CosimOptions s;
  s.config = "narrow";
  s.vectors = 1000;  // far below the default 2 s
  s.progress = [&none](const Progress& p) { none.push_back(p); };
  EXPECT_TRUE(run_cosim(s).ok());
  EXPECT_TRUE(none.empty());
  // Harness::run reports on its own too (run's frame and samples use it).
  auto h = make_harness("narrow");
  RunOptions ro;
  ro.progress_interval = 0.01;
  ro.progress_total = 300000;
  ro.progress = [&none](const Progress& p) { none.push_back(p); };
  EXPECT_TRUE(h->run(random_source(h->model(), 4, 300000), ro).ok());
  ASSERT_FALSE(none.empty());
  EXPECT_EQ(none.back().total, 300000u);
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
