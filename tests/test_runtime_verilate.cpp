// Units verilated at run time (sim/verilator/runtime_verilate.hpp): a scene's
// plan co-simulates bit for bit, the build is cached, a failing tool is named;
// and the cost model's cycles equal the cycles Verilator counts, for scene
// plans and for the configurations verilated at build time.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "cosim.hpp"
#include "cost_model.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim {
namespace {

std::shared_ptr<VerilatedUnit> unit_of(const std::string& scene) {
  static std::map<std::string, std::shared_ptr<VerilatedUnit>> built;
  auto& u = built[scene];
  if (!u) {
    const Plan p = derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + scene + ".toml"), {300, 1});
    u = verilate_unit(std::make_shared<const UnitModel>(p.cfg));
  }
  return u;
}

TEST(RuntimeVerilate, ScenePlansCoSimulateBitExact) {
  for (const char* scene : {"glossy", "mixed"}) {
    CosimOptions o = cosim_options_for(unit_of(scene));
    o.vectors = 20000;
    o.stall = 0.2;
    o.gap = 0.1;
    o.directed = true;
    const CosimResult r = run_cosim(o);
    EXPECT_TRUE(r.ok()) << scene << ": " << (r.first ? r.first->report() : "lost/extra");
    EXPECT_GT(r.vectors, 20000u) << scene;  // the directed corners came first
    EXPECT_EQ(r.latency_cycles, static_cast<std::uint64_t>(o.model->shape().latency)) << scene;
  }
}

TEST(RuntimeVerilate, SecondBuildComesFromTheCache) {
  const auto first = unit_of("glossy");
  const auto again = verilate_unit(first->model());
  EXPECT_TRUE(again->from_cache());
  EXPECT_EQ(again->dir(), first->dir());
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(again->dir()) / "rtl" / "lobefx_cfg_pkg.sv"));
  EXPECT_NE(unit_of("mixed")->dir(), first->dir());  // another plan, another entry
}

TEST(RuntimeVerilate, AWrongReferenceIsCaught) {
  const auto u = unit_of("mixed");
  auto h = u->make_harness();
  const auto& m = *u->model();
  const Reference wrong = [&m](const Vector& v) {
    UnitOutput o = m.eval(v.in, v.material);
    if (v.in[0] == 7) o.y ^= 1;  // vector 17 below carries this code
    return o;
  };
  std::vector<Vector> vs(40);
  for (std::size_t i = 0; i < vs.size(); ++i) vs[i] = random_vector(m, 5, i + 1000), vs[i].in[0] = 100;
  vs[17].in[0] = 7;
  RunOptions ro;
  const RunResult r = h->run(list_source(vs), wrong, ro);
  EXPECT_EQ(r.mismatches, 1u);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->index, 17u);
}

TEST(RuntimeVerilate, AFailingToolIsNamedWithItsCommandAndLog) {
  VerilateOptions o;
  o.verilator = "/nonexistent/verilator";
  const auto dir = std::filesystem::temp_directory_path() / "lobefx_test_broken_tool";
  std::filesystem::remove_all(dir);
  o.cache_dir = dir.string();  // an empty cache: never found built; the failed build's logs stay there
  try {
    verilate_unit(unit_of("glossy")->model(), o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("verilator failed"), std::string::npos) << w;
    EXPECT_NE(w.find("/nonexistent/verilator"), std::string::npos) << w;
    EXPECT_NE(w.find("log: " + dir.string()), std::string::npos) << w;
  }
  std::filesystem::remove_all(dir);
}

// Cycles from the first input to the last result, as Verilator counts them,
// against UnitCost::cycles_for: back to back, and with back-pressure (each
// refused result costs one cycle).
void expect_cycles_match(Harness& h, const UnitCost& cost, const std::string& what) {
  for (std::uint64_t n : {1u, 2u, 13u, 5000u}) {
    for (double stall : {0.0, 0.25}) {
      RunOptions ro;
      ro.stall = stall;
      ro.seed = n;
      const RunResult r = h.run(random_source(h.model(), 3, n), ro);
      ASSERT_TRUE(r.ok()) << what;
      EXPECT_EQ(r.outputs, n) << what;
      if (stall == 0) {
        EXPECT_EQ(r.blocked_cycles, 0u) << what;
      }
      EXPECT_EQ(static_cast<long long>(r.busy_cycles()),
                cost.cycles_for(static_cast<long long>(n), static_cast<long long>(r.blocked_cycles)))
          << what << " n=" << n << " stall=" << stall;
    }
  }
}

TEST(CostModel, EstimatedCyclesEqualVerilatorCycles) {
  for (const char* scene : {"glossy", "mixed"}) {
    const auto u = unit_of(scene);
    auto h = u->make_harness();
    expect_cycles_match(*h, unit_cost(u->model()->config(), u->model()->materials().size()), scene);
  }
  for (const auto& name : configs()) {
    auto h = make_harness(name);
    expect_cycles_match(*h, unit_cost(h->model().config(), h->model().materials().size()), name);
  }
}

}  // namespace
}  // namespace lobefx::cosim
