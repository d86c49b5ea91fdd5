// The directed vectors at the datapath's edges (core/fixed/edge_vectors.hpp):
// every label is what the model computes on the vector (each rounding's
// dropped bits re-derived here from the fields of the configuration, as
// unit_model.hpp describes them), every rounding of every material context is
// aimed at from both sides, exactly where any input reaches the half (all q
// codes tried on narrow), every table interval has its two ends, every
// saturation and clamp is met from both sides; and the stages of a q code
// agree with the model's trace.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "edge_vectors.hpp"
#include "plan.hpp"
#include "q_codes.hpp"
#include "rtl_emit.hpp"
#include "scene.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace {

using namespace lobefx;
using fx::i128;

struct Unit {
  std::string name;
  std::shared_ptr<const UnitModel> m;
};

const std::vector<Unit>& units() {
  static const std::vector<Unit> u = [] {
    std::vector<Unit> v;
    for (const std::string& n : rtl_config_names()) v.push_back({n, std::make_shared<const UnitModel>(rtl_config(n))});
    for (const std::string s : {"glossy", "glossmap", "blinn", "lut", "../mutation/dot"}) {
      const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + s + ".toml"), {300, 1});
      v.push_back({s, std::make_shared<const UnitModel>(p.cfg)});
    }
    return v;
  }();
  return u;
}

// v mod 2^s in [0, 2^s) (floor, as an arithmetic shift drops them).
std::int64_t low(i128 v, int s) {
  const i128 m = i128{1} << s;
  return static_cast<std::int64_t>(((v % m) + m) % m);
}

// The dropped bits of a rounding and their width (0: none), from the
// configuration's fields as unit_model.hpp's datapath description names them.
std::pair<std::int64_t, int> dropped(const UnitModel& m, const StageTrace& t, EdgePoint p, int j) {
  const UnitConfig& c = m.config();
  const int F = c.input_bits - 1, QF = c.q_frac, RA = c.r_addr_bits, RF = c.r_frac, TF = c.theta2_frac;
  const int SF = c.s2_frac, WF = c.w_frac, CA = c.c_addr_bits, CF = c.c_frac, YF = c.y_frac;
  const int rs = QF + 1 - c.r_range_bits - RA, cs = WF + (c.exp_stage() ? 0 : 2) - CA;
  const int ps = c.n_frac_bits + c.n_int_bits;
  const MaterialConsts& mc = m.materials()[t.material];
  auto d = [&](i128 v, int s) { return s > 0 ? std::pair{low(v, s), s} : std::pair<std::int64_t, int>{0, 0}; };
  switch (p) {
    case EdgePoint::q_round: return d(t.q_full, 2 * F - QF);
    case EdgePoint::r_interp: return d(i128{t.r1 - t.r0} * t.f_r, rs);
    case EdgePoint::theta2_round: return d(i128{t.q} * t.r, QF + RF - TF);
    case EdgePoint::w_round: return d(i128{t.s2} * t.theta2, SF + TF - WF);
    case EdgePoint::c_interp: return d(i128{t.c1 - t.c0} * t.f_c, cs);
    case EdgePoint::power_round: return d(i128{t.p[j - 2]} * t.c, CF);
    case EdgePoint::y_round:
      if (c.table_lobe()) return d(t.r, RF - YF);
      if (c.exp_stage()) return d(t.c, CF - YF + static_cast<int>(t.e));
      return d(t.p[c.k_max - 1], CF - YF);
    case EdgePoint::out_round: return d(i128{t.coef} * t.y, c.coef_frac + YF - c.out_frac);
    case EdgePoint::s2_round: return d(i128{t.n_code} * mc.s2_slope, ps);
    case EdgePoint::coef_round: return d(i128{t.n_code} * mc.coef_slope, ps);
    default: return {0, 0};
  }
}

bool is_rounding(EdgeKind k) {
  return k == EdgeKind::rounding_half || k == EdgeKind::rounding_below_half ||
         k == EdgeKind::rounding_nearest_above || k == EdgeKind::rounding_nearest_below;
}

TEST(EdgeVectors, EveryRoundingLabelIsWhatTheModelDrops) {
  for (const Unit& u : units()) {
    std::size_t n = 0;
    for (const EdgeVector& e : edge_vectors(*u.m)) {
      if (!is_rounding(e.kind)) continue;
      ++n;
      const StageTrace t = u.m->trace(e.in, e.material, e.n);
      const auto [bits, s] = dropped(*u.m, t, e.point, e.j);
      ASSERT_GT(s, 0) << u.name << " " << name(e.point);
      const std::int64_t half = std::int64_t{1} << (s - 1);
      const std::string what = u.name + " " + name(e.point) + " j " + std::to_string(e.j) + " " + name(e.kind);
      EXPECT_FALSE(t.t_le0 || t.q_hi) << what;
      switch (e.kind) {
        case EdgeKind::rounding_half: EXPECT_EQ(bits, half) << what; break;
        case EdgeKind::rounding_below_half: EXPECT_EQ(bits, half - 1) << what; break;
        case EdgeKind::rounding_nearest_above: EXPECT_GT(bits, half) << what; break;
        default: EXPECT_LT(bits, half - 1) << what; break;
      }
    }
    EXPECT_GT(n, 0u) << u.name;
  }
}

// Each rounding of each context from both sides, wherever an independent
// scan over the context's q codes finds that side at all (a rounding whose
// operand always has zero low bits, as s2 = 2^24 m against w's shift of 24,
// has no side above); stage 1's at exactly the half and r's interpolation
// (its fraction free) exactly at both, in the wide units.
TEST(EdgeVectors, EveryRoundingOfEveryContextFromBothSides) {
  for (const Unit& u : units()) {
    const UnitModel& m = *u.m;
    const UnitConfig& c = m.config();
    std::map<std::tuple<std::uint32_t, std::uint32_t, EdgePoint, int>, std::set<EdgeKind>> seen;
    for (const EdgeVector& e : edge_vectors(m))
      if (is_rounding(e.kind)) seen[{e.material, e.n, e.point, e.j}].insert(e.kind);
    const bool wide = c.input_bits >= 16;
    for (const EdgeContext& cx : edge_contexts(m)) {
      const MaterialConsts px = m.pixel_consts(m.materials()[cx.material], cx.n);
      std::vector<std::pair<EdgePoint, int>> points = {{EdgePoint::r_interp, 0}, {EdgePoint::y_round, 0}};
      if (!c.table_lobe()) {
        for (EdgePoint p : {EdgePoint::theta2_round, EdgePoint::w_round, EdgePoint::c_interp}) points.push_back({p, 0});
        if (c.lobe == Lobe::fmod)
          for (int j = 2; j <= px.k; ++j) points.push_back({EdgePoint::power_round, j});
      }
      if (c.normalise) points.push_back({EdgePoint::out_round, 0});
      const std::string at = u.name + " material " + std::to_string(cx.material) + " n " + std::to_string(cx.n);
      if (2 * (c.input_bits - 1) > c.q_frac) {
        const auto& k = seen[{cx.material, cx.n, EdgePoint::q_round, 0}];
        EXPECT_TRUE(k.count(wide ? EdgeKind::rounding_half : EdgeKind::rounding_nearest_above) ||
                    k.count(EdgeKind::rounding_half)) << at << " q_round";
        EXPECT_TRUE(k.count(EdgeKind::rounding_below_half) || k.count(EdgeKind::rounding_nearest_below)) << at;
      }
      // The scan: 4096 q codes spread over the R table's range.
      const std::int64_t q_lim = m.shape().q_lim, step = std::max<std::int64_t>(1, q_lim / 4096);
      for (const auto& [p, j] : points) {
        bool above = false, below = false;
        for (std::int64_t q = 0; q <= q_lim; q += step) {
          StageTrace t = stages_of_q(m, px, q);
          t.material = cx.material;
          t.n_code = cx.n;
          const auto [bits, s] = dropped(m, t, p, j);
          if (s == 0) continue;
          (bits >= (std::int64_t{1} << (s - 1)) ? above : below) = true;
        }
        const auto& k = seen[{cx.material, cx.n, p, j}];
        const std::string what = at + " " + name(p) + " j " + std::to_string(j);
        if (above) {
          EXPECT_TRUE(k.count(EdgeKind::rounding_half) || k.count(EdgeKind::rounding_nearest_above)) << what;
        }
        if (below) {
          EXPECT_TRUE(k.count(EdgeKind::rounding_below_half) || k.count(EdgeKind::rounding_nearest_below)) << what;
        }
        if (wide && p == EdgePoint::r_interp && above && below) {
          EXPECT_TRUE(k.count(EdgeKind::rounding_half)) << what << ": not exactly at the half";
          EXPECT_TRUE(k.count(EdgeKind::rounding_below_half)) << what << ": not exactly one below";
        }
      }
    }
  }
}

// Narrow has few q codes: the generator tries every one, so a rounding it
// meets only nearly has no input that meets it exactly (checked here over
// every reachable q code, from the model's trace).
TEST(EdgeVectors, NarrowExactWhereverAnyInputIs) {
  const UnitModel m(rtl_config("narrow"));
  std::vector<StageTrace> reachable;
  for (std::int64_t q = 0; q <= m.shape().q_lim; ++q)
    if (const auto in = codes_for_q(m, q)) reachable.push_back(m.trace(*in, 0));
  ASSERT_GT(reachable.size(), 20u);
  const auto vs = edge_vectors(m);
  for (const EdgeVector& e : vs) {
    if (e.kind != EdgeKind::rounding_nearest_above && e.kind != EdgeKind::rounding_nearest_below) continue;
    if (e.point == EdgePoint::s2_round || e.point == EdgePoint::coef_round) continue;
    const std::int64_t want_off = e.kind == EdgeKind::rounding_nearest_above ? 0 : -1;
    for (const StageTrace& r : reachable) {
      const StageTrace t = m.trace(r.in, e.material, e.n);
      const auto [bits, s] = dropped(m, t, e.point, e.j);
      if (s > 0) {
        EXPECT_NE(bits, (std::int64_t{1} << (s - 1)) + want_off) << name(e.point) << " " << name(e.kind);
      }
    }
  }
}

// Every table interval's two ends: R (L/q, the lut's) for every context, and
// C (Blinn: 2^-f at e = 0, and the steps of e) up to the cut.
TEST(EdgeVectors, EveryTableIntervalHasBothEnds) {
  for (const Unit& u : units()) {
    const UnitModel& m = *u.m;
    const DatapathShape& K = m.shape();
    std::map<std::tuple<std::uint32_t, std::uint32_t, EdgePoint, EdgeKind>, std::set<std::int64_t>> ends;
    for (const EdgeVector& e : edge_vectors(m)) {
      if (e.kind != EdgeKind::interval_start && e.kind != EdgeKind::interval_end) continue;
      const StageTrace t = m.trace(e.in, e.material, e.n);
      const std::string what = u.name + " " + name(e.point) + " " + std::to_string(e.index);
      if (e.point == EdgePoint::r_table) {
        EXPECT_EQ(t.i_r, e.index) << what;
      } else if (e.point == EdgePoint::exp_shift) {
        EXPECT_EQ(t.e, e.index) << what;
      } else {
        EXPECT_EQ(t.i_c, e.index) << what;
      }
      ends[{e.material, e.n, e.point, e.kind}].insert(e.index);
    }
    const std::int64_t r_intervals = std::int64_t{1} << m.config().r_addr_bits;
    for (const EdgeContext& cx : edge_contexts(m)) {
      for (EdgeKind k : {EdgeKind::interval_start, EdgeKind::interval_end}) {
        // The wide units reach every R interval (narrow's q codes are sparse).
        if (m.config().input_bits >= 16) {
          EXPECT_EQ(static_cast<std::int64_t>(ends[{cx.material, cx.n, EdgePoint::r_table, k}].size()), r_intervals)
              << u.name << " " << name(k);
        }
        if (K.table_lobe) continue;
        // C: every interval below the cut that some q lands in (w rises with q
        // in steps far below an interval in the wide units).
        const auto& cs = ends[{cx.material, cx.n, EdgePoint::c_table, k}];
        const std::int64_t span = std::int64_t{1} << K.cs;
        const std::int64_t top = K.exp_stage ? std::min(K.w_cut, std::int64_t{1} << K.wf) : K.w_cut;
        if (m.config().input_bits >= 16 && cx.n == 0 && !m.materials()[cx.material].per_pixel) {
          EXPECT_EQ(static_cast<std::int64_t>(cs.size()), (top + span - 1) / span) << u.name << " " << name(k);
        }
        EXPECT_FALSE(cs.empty()) << u.name;
      }
    }
  }
}

// Every saturation and clamp from both sides, judged from the trace.
TEST(EdgeVectors, EveryClampFromBothSides) {
  for (const Unit& u : units()) {
    const UnitModel& m = *u.m;
    const UnitConfig& c = m.config();
    const DatapathShape& K = m.shape();
    const int qs = 2 * (c.input_bits - 1) - c.q_frac;
    auto rnd = [&](i128 v, int s) { return fx::shift_round(v, s, c.rounding); };
    std::map<EdgePoint, std::set<EdgeKind>> seen;
    for (const EdgeVector& e : edge_vectors(m)) {
      if (e.kind != EdgeKind::clamp_inside && e.kind != EdgeKind::clamp_outside) continue;
      const bool out = e.kind == EdgeKind::clamp_outside;
      const StageTrace t = m.trace(e.in, e.material, e.n);
      const MaterialConsts& mc = m.materials()[e.material];
      const std::string what = u.name + " " + name(e.point) + " " + name(e.kind);
      seen[e.point].insert(e.kind);
      const bool live = !t.t_le0 && !t.q_hi && !t.cut;
      const int ps = c.n_frac_bits + c.n_int_bits;
      switch (e.point) {
        case EdgePoint::q_sat:
          EXPECT_FALSE(t.t_le0) << what;
          EXPECT_EQ(rnd(t.q_full, qs), c.q_fmt().max_raw() + (out ? 1 : 0)) << what;
          break;
        case EdgePoint::t_le0: EXPECT_EQ(t.t_le0, out) << what; break;
        case EdgePoint::q_range:
          EXPECT_FALSE(t.t_le0) << what;
          EXPECT_EQ(t.q_hi, out) << what;
          break;
        case EdgePoint::theta2_sat:
          EXPECT_EQ(rnd(i128{t.q} * t.r, c.q_frac + c.r_frac - c.theta2_frac) > c.theta2_fmt().max_raw(), out) << what;
          break;
        case EdgePoint::w_cut:
          EXPECT_FALSE(t.t_le0 || t.q_hi) << what;
          EXPECT_EQ(t.cut, out) << what;
          break;
        case EdgePoint::c_low:
          EXPECT_TRUE(live) << what;
          EXPECT_EQ(t.c_i < 0, out) << what;
          break;
        case EdgePoint::c_high:
          EXPECT_TRUE(live) << what;
          EXPECT_EQ(t.c_i > K.one, out) << what;
          break;
        case EdgePoint::out_sat:
          EXPECT_EQ(rnd(i128{t.coef} * t.y, c.coef_frac + c.y_frac - c.out_frac) > c.out_fmt().max_raw(), out) << what;
          break;
        case EdgePoint::s2_sat: EXPECT_EQ(rnd(i128{t.n_code} * mc.s2_slope, ps) > c.s2_fmt().max_raw(), out) << what; break;
        case EdgePoint::coef_low:
          EXPECT_GT(t.y, 0) << what;
          EXPECT_EQ(rnd(i128{t.n_code} * mc.coef_slope, ps) + mc.coef_offset < 0, out) << what;
          break;
        case EdgePoint::coef_high:
          EXPECT_GT(t.y, 0) << what;
          EXPECT_EQ(rnd(i128{t.n_code} * mc.coef_slope, ps) + mc.coef_offset > c.coef_fmt().max_raw(), out) << what;
          break;
        case EdgePoint::q_full_zero:
          EXPECT_EQ(2 * (i128{t.d[0]} + t.d[1] + t.d[2]) > K.two, out) << what;
          break;
        default: ADD_FAILURE() << what;
      }
    }
    // Met from both sides wherever met at all; the cut and t <= 0 in every unit.
    for (const auto& [p, kinds] : seen) EXPECT_EQ(kinds.size(), 2u) << u.name << " " << name(p);
    if (!c.table_lobe()) {
      EXPECT_EQ(seen[EdgePoint::w_cut].size(), 2u) << u.name;
    }
    EXPECT_TRUE(seen[EdgePoint::t_le0].count(EdgeKind::clamp_inside)) << u.name;
  }
}

// The stages of a q code are the model's trace of inputs with that q.
TEST(EdgeVectors, StagesOfQAreTheTraces) {
  for (const Unit& u : units()) {
    const UnitModel& m = *u.m;
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::int64_t> code(0, m.shape().q_lim);
    const auto n_top = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
    int compared = 0;
    for (int i = 0; i < 2000; ++i) {
      const auto in = codes_for_q(m, code(rng));
      if (!in) continue;
      const auto mi = static_cast<std::uint32_t>(i % m.materials().size());
      const std::uint32_t n = m.materials()[mi].per_pixel ? static_cast<std::uint32_t>(rng() % (n_top + 1)) : 0;
      const StageTrace t = m.trace(*in, mi, n);
      if (t.t_le0 || t.q_hi) continue;
      const StageTrace s = stages_of_q(m, m.pixel_consts(m.materials()[mi], n), t.q);
      ++compared;
      const std::string what = u.name + " q " + std::to_string(t.q);
      EXPECT_EQ(s.r, t.r) << what;
      EXPECT_EQ(s.r0, t.r0) << what;
      EXPECT_EQ(s.r1, t.r1) << what;
      EXPECT_EQ(s.theta2, t.theta2) << what;
      EXPECT_EQ(s.w_r, t.w_r) << what;
      EXPECT_EQ(s.w, t.w) << what;
      EXPECT_EQ(s.cut, t.cut) << what;
      EXPECT_EQ(s.c_i, t.c_i) << what;
      EXPECT_EQ(s.c, t.c) << what;
      EXPECT_EQ(s.e, t.e) << what;
      EXPECT_EQ(s.p, t.p) << what;
      EXPECT_EQ(s.y, t.y) << what;
      EXPECT_EQ(s.out, t.out) << what;
    }
    EXPECT_GT(compared, 100) << u.name;
  }
}

}  // namespace
