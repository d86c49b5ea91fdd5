// The hardware front of error against run time and the recommendation of a unit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "error_runtime.hpp"
#include "hardware_front.hpp"
#include "plan.hpp"
#include "scene.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

TEST(ParetoFront, KeepsExactlyTheUndominatedPoints) {
  // (cost, error): (3, 3) is beaten by (2, 3), (2, 4) by (2, 3); equal points both stay.
  const std::vector<std::pair<double, double>> p = {{1, 5}, {2, 3}, {3, 3}, {2, 4}, {4, 1}, {4, 1}, {5, 0.5}};
  const std::vector<bool> want = {true, true, false, false, true, true, true};
  EXPECT_EQ(pareto_front(p), want);
  EXPECT_TRUE(pareto_front({}).empty());
  EXPECT_EQ(pareto_front({{7, 7}}), std::vector<bool>{true});
}

ErrorRuntimeRow hw_row(const std::string& mat, const std::string& ev, double err, double area, double frame_ms) {
  ErrorRuntimeRow r;
  r.material = mat;
  r.evaluator = ev;
  r.max_err_blinn = err;
  r.cycles_per_eval = area > 0 ? 1 : 0;
  r.area_um2 = area;
  r.hw_frame_ms = frame_ms;
  return r;
}

TEST(HardwareFront, PerMaterialOverHardwareRowsOnly) {
  std::vector<ErrorRuntimeRow> rows = {
      hw_row("a", "blinn", 0, 0, 0),           // a CPU row: never on a hardware front
      hw_row("a", "small", 0.1, 100, 5),       // cheapest
      hw_row("a", "big", 0.001, 400, 5),       // most accurate
      hw_row("a", "waste", 0.01, 500, 6),      // dominated by big in both
      hw_row("a", "mid", 0.01, 200, 4),        // on both fronts (the fastest frame too)
      hw_row("b", "other", 0.0001, 50, 1),     // another material: dominates nothing of a
  };
  mark_hardware_front(rows);
  auto get = [&](const std::string& ev) {
    return *std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.evaluator == ev; });
  };
  EXPECT_FALSE(get("blinn").hw_pareto);
  EXPECT_FALSE(get("blinn").hw_pareto_frame);
  EXPECT_TRUE(get("small").hw_pareto);
  EXPECT_TRUE(get("big").hw_pareto);
  EXPECT_TRUE(get("mid").hw_pareto);
  EXPECT_FALSE(get("waste").hw_pareto);
  EXPECT_TRUE(get("other").hw_pareto);
  // Frame time: mid (4 ms, 0.01) and big (5 ms, 0.001) stay; small (5 ms, 0.1) is beaten by mid.
  EXPECT_TRUE(get("mid").hw_pareto_frame);
  EXPECT_TRUE(get("big").hw_pareto_frame);
  EXPECT_FALSE(get("small").hw_pareto_frame);
  EXPECT_FALSE(get("waste").hw_pareto_frame);
}

UnitCandidate cand(const std::string& unit, double area, double err) {
  UnitCandidate c;
  c.unit = unit;
  c.area_um2 = area;
  c.max_err_blinn = err;
  c.worst_material = "m";
  return c;
}

std::vector<UnitCandidate> three() {
  return {cand("mid", 2e5, 0.01), cand("cheap", 1e5, 0.05), cand("costly", 3e5, 0.001), cand("waste", 2.5e5, 0.02)};
}

TEST(Recommend, CheapestWithinTheBudget) {
  const Recommendation r = recommend(three(), 0.02);
  EXPECT_EQ(r.unit, "mid");  // waste (0.02) meets it too but costs more
  EXPECT_TRUE(r.meets);
  EXPECT_EQ(r.area_um2, 2e5);
  EXPECT_EQ(r.max_err_blinn, 0.01);
  EXPECT_NE(r.reason.find("cheapest"), std::string::npos) << r.reason;
  EXPECT_EQ(recommend(three(), 0.05).unit, "cheap");  // the budget is inclusive
  EXPECT_EQ(recommend(three(), 0.001).unit, "costly");
  const auto j = recommendation_json(r);
  for (const char* k : {"unit", "reason", "area_um2", "max_err_blinn", "meets"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["meets"], true);
  EXPECT_EQ(j["candidates"].size(), 4u);
}

TEST(Recommend, NoneMeetsNamesTheClosest) {
  const Recommendation r = recommend(three(), 1e-6);
  EXPECT_FALSE(r.meets);
  EXPECT_EQ(r.unit, "costly");
  EXPECT_EQ(r.max_err_blinn, 0.001);
  EXPECT_NE(r.reason.find("none of the 4 candidates meets"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("closest"), std::string::npos) << r.reason;
  for (const auto& c : r.candidates) EXPECT_FALSE(c.meets);
}

TEST(Recommend, WithoutABudgetTheFront) {
  const Recommendation r = recommend(three(), std::nullopt);
  EXPECT_EQ(r.front, (std::vector<std::string>{"cheap", "mid", "costly"}));  // cheapest first, waste off it
  EXPECT_EQ(r.unit, "cheap");
  EXPECT_FALSE(r.budget);
  const auto j = recommendation_json(r);
  EXPECT_TRUE(j["meets"].is_null());
  for (const auto& c : j["candidates"]) EXPECT_EQ(c["on_front"].get<bool>(), c["unit"] != "waste") << c["unit"];
  EXPECT_NE(r.reason.find("front"), std::string::npos);
  EXPECT_EQ(recommend({}, 0.1).unit, "");
}

TEST(PeerEstimate, GrowsWithItsTables) {
  const TargetModel& t = target_model("asic-osu018");
  const PeerEstimate a = estimate_peer_lut(256, 12, 16, 1, t);
  EXPECT_GT(a.area_um2, 0);
  EXPECT_GT(a.fmax_mhz, 0);
  EXPECT_GT(a.latency_cycles, 0);
  EXPECT_GT(estimate_peer_lut(4096, 12, 16, 1, t).area_um2, a.area_um2);
  EXPECT_GT(estimate_peer_lut(256, 16, 16, 1, t).area_um2, a.area_um2);
  EXPECT_GT(estimate_peer_lut(256, 12, 16, 4, t).area_um2, a.area_um2);  // a table per material
  EXPECT_GT(estimate_peer_lut(256, 12, 24, 1, t).area_um2, a.area_um2);  // wider dot product
}

// A scene file in a temporary directory.
fs::path scene_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("lobefx_front_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

const char* kTwo =
    "[frame]\nwidth = 64\nheight = 32\n"
    "[[material]]\nname = \"lacquer\"\nn = 300\nk = 3\nscale = \"minimax\"\n"
    "[[material]]\nname = \"satin\"\nn = 40\nk = 2\n";

TEST(SceneBudget, ParsedAndRefusedOutsideItsRange) {
  EXPECT_FALSE(parse_scene(kTwo).max_err_blinn);
  EXPECT_EQ(*parse_scene(std::string("[unit]\nmax_err_blinn = 0.01\n") + kTwo).max_err_blinn, 0.01);
  EXPECT_EQ(*parse_scene(std::string("[unit]\nmax_err_blinn = 1\n") + kTwo).max_err_blinn, 1.0);
  for (const char* bad : {"0", "-0.1", "1.5", "\"low\"", "nan"}) {
    try {
      parse_scene(std::string("[unit]\noutput_bits = 16\nmax_err_blinn = ") + bad + "\n" + kTwo, "s.toml");
      FAIL() << bad;
    } catch (const SceneError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.key(), "unit.max_err_blinn") << m;
      EXPECT_EQ(e.line(), 3) << m;
      EXPECT_NE(m.find("s.toml"), std::string::npos) << m;
      EXPECT_NE(m.find("(0, 1]"), std::string::npos) << m;
    }
  }
}

// On a real plan: the candidates' errors are error_runtime's rows' (the same
// samples through the same models), the plan's unit among them.
TEST(UnitCandidates, AgreeWithTheRowsOfErrorAgainstRunTime) {
  const Plan p = derive_plan(parse_scene(kTwo, "two.toml"), {300, 1});
  ErrorRuntimeOptions eo;
  eo.samples = 400;
  eo.timing_evals = 2000;
  eo.input_bits = {12};
  const auto rows = error_runtime(p, eo);
  CandidateOptions co;
  co.samples = eo.samples;
  const auto cands = unit_candidates(p, co);
  // paper, tuned (lacquer is tuned), the scene as a Blinn unit and at the
  // minimax scale (satin is not minimax), as a lut unit (the estimated table
  // peers are no candidates beside it)
  ASSERT_EQ(cands.size(), 5u);
  const std::string equal = std::to_string((p.cost.r_table_bits + p.cost.c_table_bits) / 12) + "x12";
  const std::string plan_variant = "plan chord B=" + std::to_string(p.cfg.input_bits);
  const Replanned bl = replan_kind(p, Lobe::blinn), mm = replan_minimax(p), lu = replan_kind(p, Lobe::lut);
  ASSERT_TRUE(bl.plan) << bl.why;
  ASSERT_TRUE(mm.plan) << mm.why;
  ASSERT_TRUE(lu.plan) << lu.why;
  EXPECT_TRUE(lu.plan->cfg.table_lobe());
  const std::string lut_variant = "plan " + std::string(name(lu.plan->cfg.mode)) +
                                  " B=" + std::to_string(lu.plan->cfg.input_bits) + " lut";
  EXPECT_TRUE(bl.plan->cfg.exp_stage());
  for (const auto& m : mm.plan->materials) EXPECT_EQ(m.scale_fit, "minimax") << m.name;
  const std::string blinn_variant = "plan chord B=" + std::to_string(bl.plan->cfg.input_bits) + " blinn";
  const std::string minimax_variant = "plan chord B=" + std::to_string(mm.plan->cfg.input_bits) + " minimax";
  auto row_err = [&](const std::string& mat, const std::string& ev, const std::string& variant) {
    for (const auto& r : rows)
      if (r.material == mat && r.evaluator == ev && r.variant == variant) return r.max_err_blinn;
    ADD_FAILURE() << mat << " " << ev << " " << variant;
    return -1.0;
  };
  for (const auto& c : cands) {
    ASSERT_EQ(c.max_err_blinn_by_material.size(), 2u) << c.unit;
    EXPECT_GT(c.area_um2, 0) << c.unit;
    EXPECT_GT(c.frame_ms, 0) << c.unit;
    EXPECT_EQ(c.max_err_blinn, std::max(c.max_err_blinn_by_material[0], c.max_err_blinn_by_material[1]));
    for (std::size_t mi = 0; mi < 2; ++mi) {
      const std::string& m = p.materials[mi].name;
      const double want = c.unit == "F(a) tuned"     ? row_err(m, "fixed", plan_variant)
                          : c.unit == "F_mod a=0.95" ? row_err(m, "fixed", plan_variant + " a=0.95")
                          : c.unit == "Blinn"        ? row_err(m, "fixed", blinn_variant)
                          : c.unit == "F(a) minimax" ? row_err(m, "fixed", minimax_variant)
                                                     : row_err(m, "fixed", lut_variant);
      EXPECT_EQ(c.max_err_blinn_by_material[mi], want) << c.unit << " " << m;
    }
  }
  EXPECT_TRUE(cands[1].plan_unit);
  EXPECT_EQ(cands[1].area_um2, p.timing.area_um2);
  // The re-planned units: the model's area and fmax of their own plans.
  EXPECT_EQ(cands[2].unit, "Blinn");
  EXPECT_EQ(cands[3].unit, "F(a) minimax");
  EXPECT_EQ(cands[4].unit, "lut unit");
  for (std::size_t i : {2u, 3u, 4u}) {
    const Plan& rp = *(i == 2 ? bl : i == 3 ? mm : lu).plan;
    EXPECT_FALSE(cands[i].plan_unit) << cands[i].unit;
    EXPECT_EQ(cands[i].area_from, "model") << cands[i].unit;
    EXPECT_EQ(cands[i].area_um2, rp.timing.area_um2) << cands[i].unit;
    EXPECT_EQ(cands[i].fmax_mhz, rp.timing.fmax_mhz) << cands[i].unit;
  }
  // The lut unit's frame: the scene's evaluations plus its own pipeline's fill.
  const double lut_clock = std::min(p.pipeline ? p.pipeline->clock_mhz : p.timing.fmax_mhz, lu.plan->timing.fmax_mhz);
  EXPECT_DOUBLE_EQ(cands[4].clock_mhz, lut_clock);
  EXPECT_DOUBLE_EQ(cands[4].frame_ms,
                   (static_cast<double>(p.scene.width) * p.scene.height * p.scene.lights + lu.plan->timing.latency_cycles) /
                       (lut_clock * 1e3));
  // A Blinn unit has no model error against Blinn: its datapath's only.
  EXPECT_LT(cands[2].max_err_blinn, 1e-3);
  // Every hardware row has an area and fmax; the plan's rows the plan's figures.
  for (const auto& r : rows) {
    if (r.cycles_per_eval == 0) {
      EXPECT_EQ(r.area_um2, 0) << r.evaluator;
      continue;
    }
    EXPECT_GT(r.area_um2, 0) << r.evaluator << " " << r.variant;
    EXPECT_GT(r.fmax_mhz, 0) << r.evaluator << " " << r.variant;
    EXPECT_EQ(r.area_from, r.evaluator == "lut" ? "table-bits" : "model") << r.variant;
    if (r.variant == plan_variant) {
      EXPECT_EQ(r.area_um2, p.timing.area_um2);
    }
    if (r.variant == blinn_variant || r.variant == minimax_variant || r.variant == lut_variant) {
      const Plan& rp = *(r.variant == blinn_variant ? bl : r.variant == minimax_variant ? mm : lu).plan;
      EXPECT_EQ(r.area_um2, rp.timing.area_um2) << r.variant;
      EXPECT_EQ(r.fmax_mhz, rp.timing.fmax_mhz) << r.variant;
    }
  }
  // The estimated table peers keep their rows.
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [&](const auto& r) { return r.variant == equal + " by N.H"; }), 2);
  for (const std::string& v : {blinn_variant, minimax_variant, lut_variant})
    EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [&](const auto& r) { return r.variant == v; }), 2) << v;
  // Each material has at least one row on its area front.
  for (const auto& m : p.materials)
    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.material == m.name && r.hw_pareto; }));
}

// A clock the unit cannot reach: error_runtime's rows at other input widths
// are other units, each pipelined to the clock on its own (the plan's
// pipeline slices operands of the plan's width), so every row is built and
// has the model's figures; the candidates at that clock too.
TEST(ErrorRuntime, AClockOutOfReachPipelinesEveryVariantOnItsOwn) {
  Scene s = load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossy.toml");
  s.clock_mhz = 2000;
  const Plan p = derive_plan(s, {300, 1});
  ASSERT_TRUE(p.pipeline);
  EXPECT_FALSE(p.pipeline->met);
  ErrorRuntimeOptions eo;
  eo.samples = 200;
  eo.timing_evals = 1000;
  eo.input_bits = {12, 24};
  std::vector<ErrorRuntimeRow> rows;
  ASSERT_NO_THROW(rows = error_runtime(p, eo));
  int variants = 0;
  for (const auto& r : rows)
    if (r.evaluator == "fixed" && r.variant.rfind("plan", 0) != 0) {
      ++variants;
      EXPECT_GT(r.area_um2, 0) << r.variant;
      EXPECT_GT(r.fmax_mhz, 0) << r.variant;
    }
  EXPECT_EQ(variants, 4);  // chord and dot at 12 and 24 bits
  CandidateOptions co;
  co.samples = 200;
  co.clock_mhz = 2000;
  for (const auto& c : unit_candidates(p, co)) EXPECT_EQ(c.clock_mhz, std::min(2000.0, c.fmax_mhz)) << c.unit;
}

// Where the run's flow measured the plan's unit, its rows and its candidate
// carry the flow's figures; every other unit stays the model's.
TEST(UnitCandidates, TheFlowsFiguresForThePlansUnitOnly) {
  const Plan p = derive_plan(parse_scene(kTwo, "two.toml"), {300, 1});
  ErrorRuntimeOptions eo;
  eo.samples = 200;
  eo.timing_evals = 1000;
  eo.input_bits = {12};
  eo.flow_area_um2 = 1234.5;
  eo.flow_fmax_mhz = 55.5;
  const std::string plan_variant = "plan chord B=" + std::to_string(p.cfg.input_bits);
  int flow = 0;
  for (const auto& r : error_runtime(p, eo)) {
    if (r.cycles_per_eval == 0) continue;
    const bool mine = r.variant == plan_variant;
    EXPECT_EQ(r.area_from, mine ? "flow" : r.evaluator == "lut" ? "table-bits" : "model") << r.variant;
    if (mine) {
      ++flow;
      EXPECT_EQ(r.area_um2, 1234.5);
      EXPECT_EQ(r.fmax_mhz, 55.5);
    }
  }
  EXPECT_EQ(flow, 2);  // one per material
  CandidateOptions co;
  co.samples = 200;
  co.flow_area_um2 = eo.flow_area_um2;
  co.flow_fmax_mhz = eo.flow_fmax_mhz;
  co.clock_mhz = 100;
  for (const auto& c : unit_candidates(p, co)) {
    EXPECT_EQ(c.area_from == "flow", c.plan_unit) << c.unit;
    // At the plan's clock, or the unit's own fmax where that is lower.
    EXPECT_EQ(c.clock_mhz, std::min(100.0, c.fmax_mhz)) << c.unit;
  }
}

// A gloss-mapped n: the table peer (one fixed n per table) is no whole unit for it.
TEST(UnitCandidates, NoTablePeerForAPerPixelN) {
  const Plan p = derive_plan(
      parse_scene("[[material]]\nname = \"gloss\"\nn = { per_pixel = [8, 512] }\nk = 2\n", "g.toml"), {300, 1});
  std::vector<std::string> refused;
  CandidateOptions co;
  co.samples = 300;
  const auto cands = unit_candidates(p, co, &refused);
  ASSERT_EQ(cands.size(), 3u);
  EXPECT_EQ(cands[0].unit, "F_mod a=0.95");
  EXPECT_EQ(cands[1].unit, "Blinn");  // the per-pixel n through the Blinn unit's n input
  EXPECT_EQ(cands[2].unit, "F(a) minimax");
  // the lut unit (the planner refuses a per-pixel n) and the two estimated peers
  ASSERT_EQ(refused.size(), 3u);
  EXPECT_EQ(refused[0].rfind("lut unit: material 'gloss'", 0), 0u) << refused[0];
  for (const auto& x : refused) EXPECT_NE(x.find("per-pixel"), std::string::npos) << x;
}

// The shipped gloss-mapped scene: no lut unit, with the planner's reason.
TEST(UnitCandidates, NoLutUnitForTheGlossMap) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap.toml"), {300, 1});
  const Replanned lu = replan_kind(p, Lobe::lut);
  EXPECT_FALSE(lu.plan);
  EXPECT_NE(lu.why.find("worn-paint"), std::string::npos) << lu.why;
  EXPECT_NE(lu.why.find("per-pixel"), std::string::npos) << lu.why;
  std::vector<std::string> refused;
  CandidateOptions co;
  co.samples = 200;
  for (const auto& c : unit_candidates(p, co, &refused)) EXPECT_EQ(c.unit.rfind("lut", 0), std::string::npos) << c.unit;
  EXPECT_TRUE(std::any_of(refused.begin(), refused.end(), [&](const std::string& x) { return x == "lut unit: " + lu.why; }));
}

// A lut scene's own unit is the lut candidate; no F_mod variant rescales its
// config (it has no scale), and the Blinn re-plan is still offered.
TEST(UnitCandidates, ALutScenesUnitIsTheLutCandidate) {
  const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/lut.toml"), {300, 1});
  ASSERT_TRUE(p.cfg.table_lobe());
  CandidateOptions co;
  co.samples = 200;
  std::vector<std::string> names;
  for (const auto& c : unit_candidates(p, co)) {
    names.push_back(c.unit);
    EXPECT_EQ(c.unit.rfind("F", 0), std::string::npos) << c.unit;
    if (c.unit == "lut unit") {
      EXPECT_TRUE(c.plan_unit);
    }
  }
  EXPECT_NE(std::find(names.begin(), names.end(), "lut unit"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "Blinn"), names.end());
}

// Two hand-made whole units: a budget only the Blinn unit meets picks it, a
// loose one the cheaper F_mod unit.
TEST(Recommend, BlinnOnlyWhereTheBudgetNeedsIt) {
  UnitCandidate fm, bl;
  fm.unit = "F_mod a=0.95", fm.area_um2 = 8e5, fm.max_err_blinn = 0.09;
  bl.unit = "Blinn", bl.area_um2 = 9e5, bl.max_err_blinn = 3e-5;
  EXPECT_EQ(recommend({fm, bl}, 1e-3).unit, "Blinn");
  EXPECT_EQ(recommend({fm, bl}, 0.1).unit, "F_mod a=0.95");
}

// The built-in scene and mixed.toml: with a max_err_blinn only the most
// accurate unit meets the recommendation is it (the lut unit on the
// built-in scene, whose table is closer to cos^n than the Blinn unit's
// exp2/log2 datapath; the Blinn unit on mixed.toml, where the lut planner
// finds no width); with a loose one the cheapest unit within it, an F_mod
// unit where one is cheaper than the Blinn unit.
TEST(Recommend, TheScenesBlinnUnitUnderATightBudget) {
  for (const std::string name : {"built-in", "mixed.toml"}) {
    const Scene s = name == "built-in" ? default_scene() : load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + name);
    const Plan p = derive_plan(s, {300, 1});
    CandidateOptions co;
    co.samples = 1000;
    std::vector<std::string> refused;
    const auto cands = unit_candidates(p, co, &refused);
    const bool lut_unit = std::any_of(cands.begin(), cands.end(), [](const auto& c) { return c.unit == "lut unit"; });
    EXPECT_EQ(lut_unit, name == "built-in");
    // Only the estimated table peers, the lut unit standing for them; or the
    // lut unit, with the planner's reason.
    for (const auto& x : refused)
      if (lut_unit)
        EXPECT_NE(x.find("an estimate of the table peer only"), std::string::npos) << name << ": " << x;
      else
        EXPECT_TRUE(x.rfind("lut unit: ", 0) == 0 && x.find(name) != std::string::npos) << name << ": " << x;
    EXPECT_EQ(refused.size(), lut_unit ? 2u : 1u) << name;
    const auto bl = std::find_if(cands.begin(), cands.end(), [](const auto& c) { return c.unit == "Blinn"; });
    ASSERT_NE(bl, cands.end()) << name;
    EXPECT_TRUE(std::any_of(cands.begin(), cands.end(), [](const auto& c) { return c.unit == "F(a) minimax"; }))
        << name;
    const std::string most = lut_unit ? "lut unit" : "Blinn";
    const auto best = std::find_if(cands.begin(), cands.end(), [&](const auto& c) { return c.unit == most; });
    double others = 1;  // the least error of every other candidate
    for (const auto& c : cands)
      if (c.unit != most) others = std::min(others, c.max_err_blinn);
    ASSERT_LT(best->max_err_blinn, others) << name;
    const double tight = std::sqrt(best->max_err_blinn * others);  // between its error and the rest's
    const Recommendation r = recommend(cands, tight);
    EXPECT_EQ(r.unit, most) << name << ": " << r.reason;
    EXPECT_TRUE(r.meets) << name;
    EXPECT_NE(r.reason.find("the cheapest of the 1 of"), std::string::npos) << r.reason;
    // Loose: every candidate meets it; the cheapest wins, not the Blinn unit
    // where some unit (an F_mod one, a table peer) is cheaper.
    double cheapest = bl->area_um2;
    bool fmod_cheaper = false;
    for (const auto& c : cands) {
      cheapest = std::min(cheapest, c.area_um2);
      fmod_cheaper |= (c.unit.rfind("F", 0) == 0 || c.unit == "lut unit") && c.area_um2 < bl->area_um2;
    }
    const Recommendation loose = recommend(cands, 1.0);
    EXPECT_EQ(loose.area_um2, cheapest) << name << ": " << loose.reason;
    if (cheapest < bl->area_um2) {
      EXPECT_NE(loose.unit, "Blinn") << name;
    }
    // Among the model's units alone (no estimated table peer): an F_mod or
    // the lut unit within the budget where it is cheaper than the Blinn
    // unit, else the Blinn unit.
    std::vector<UnitCandidate> units;
    for (const auto& c : cands)
      if (c.area_from != "table-bits") units.push_back(c);
    const Recommendation lu = recommend(units, 1.0);
    EXPECT_EQ(lu.unit != "Blinn", fmod_cheaper) << name << ": " << lu.reason;
    RecordProperty(name + " blinn area", std::to_string(bl->area_um2));
  }
}

TEST(CliPlan, RecommendationOnScreenAndInJson) {
  const fs::path none = scene_file("none", std::string("[unit]\nmax_err_blinn = 1e-9\n") + kTwo);
  const auto j = testing_cli::run({"plan", none.string(), "--json", "--samples", "300"});
  ASSERT_EQ(j.code, 0) << j.err;
  const auto rec = nlohmann::json::parse(j.out)["recommendation"];
  EXPECT_EQ(rec["meets"], false);
  EXPECT_NE(rec["reason"].get<std::string>().find("none of the"), std::string::npos) << rec["reason"];
  EXPECT_NE(rec["reason"].get<std::string>().find("closest"), std::string::npos) << rec["reason"];
  double least = 1;
  for (const auto& c : rec["candidates"]) least = std::min(least, c["max_err_blinn"].get<double>());
  EXPECT_EQ(rec["max_err_blinn"].get<double>(), least);  // the closest
  const fs::path easy = scene_file("easy", std::string("[unit]\nmax_err_blinn = 1\n") + kTwo);
  const auto t = testing_cli::run({"plan", easy.string(), "--samples", "300"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("Recommendation"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("cheapest"), std::string::npos) << t.out;
  const fs::path bad = scene_file("bad", std::string("[unit]\nmax_err_blinn = 2\n") + kTwo);
  const auto b = testing_cli::run({"plan", bad.string()});
  EXPECT_NE(b.code, 0);
  EXPECT_NE(b.err.find("unit.max_err_blinn"), std::string::npos) << b.err;
  for (const auto& f : {none, easy, bad}) fs::remove(f);
}

// On an FPGA target area is LUTs and DSPs, not um^2 (every unit's 0 there):
// candidates are compared by their share of an iCE40UP5K.
TEST(Recommend, OnTheIce40TheSmallerShareOfAUp5k) {
  auto on_ice40 = [](const std::string& unit, double lut4, long long mac16, double err) {
    UnitCandidate c = cand(unit, 0, err);
    c.ice40 = Ice40Resources{mac16, lut4, 0};
    return c;
  };
  // dsp: 6 of 8 SB_MAC16 (0.75); luts: 2640 of 5280 LUT4 (0.5), the same error.
  const Recommendation r = recommend({on_ice40("dsp", 500, 6, 0.01), on_ice40("luts", 2640, 1, 0.01)}, 0.02);
  EXPECT_EQ(r.unit, "luts") << r.reason;
  EXPECT_NE(r.reason.find("2640 LUT4, 1 SB_MAC16: 0.50 of a UP5K"), std::string::npos) << r.reason;
  EXPECT_EQ(recommendation_json(r)["compared_by"], "up5k_share");
  EXPECT_EQ(recommendation_json(recommend(three(), 0.02))["compared_by"], "area_um2");
}

TEST(CliPlan, OnTheIce40AreaIsLutsAndDsps) {
  const fs::path f = scene_file("ice40", "[unit]\ntarget = \"ice40-up5k\"\n[[material]]\nname = \"a\"\nn = 60\nk = 2\n");
  const auto t = testing_cli::run({"plan", f.string(), "--samples", "300"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(t.out.find("um2"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("mm2"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find(" SB_MAC16, "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("of an iCE40UP5K"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("LUT4  MAC16  of UP5K"), std::string::npos) << t.out;
  const auto j = testing_cli::run({"plan", f.string(), "--json", "--samples", "300"});
  ASSERT_EQ(j.code, 0) << j.err;
  const auto plan = nlohmann::json::parse(j.out);
  const auto& ice = plan["timing"]["ice40"];
  ASSERT_TRUE(ice.is_object()) << plan["timing"];
  EXPECT_GT(ice["lut4"].get<double>(), 0);
  EXPECT_GT(ice["mac16"].get<int>(), 0);
  const auto& rec = plan["recommendation"];
  EXPECT_EQ(rec["compared_by"], "up5k_share");
  // The choice is the cheapest on the front by that share, every candidate
  // with LUTs and DSPs of its own.
  double least = 1e9;
  std::vector<double> shares;
  for (const auto& c : rec["candidates"]) {
    ASSERT_TRUE(c["ice40"].is_object()) << c["unit"];
    shares.push_back(c["ice40"]["up5k_share"].get<double>());
    if (c["on_front"].get<bool>()) least = std::min(least, shares.back());
  }
  EXPECT_GT(*std::max_element(shares.begin(), shares.end()), *std::min_element(shares.begin(), shares.end()));
  EXPECT_EQ(rec["ice40"]["up5k_share"].get<double>(), least) << rec["reason"];
  fs::remove(f);
}

}  // namespace
}  // namespace lobefx
