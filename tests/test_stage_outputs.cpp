// The stage outputs of a batch (core/fixed/stage_outputs.hpp) are the
// model's trace, sample by sample (what the co-simulation's stage scoreboard
// compares the RTL's pipeline registers with), on every named configuration
// and example plan, random codes and the directed vectors, with y and out
// and without; a bad code is named as eval names it.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "domain.hpp"
#include "edge_vectors.hpp"
#include "plan.hpp"
#include "rtl_emit.hpp"
#include "scene.hpp"
#include "stage_outputs.hpp"

#ifndef LOBEFX_SCENE_DIR
#error "LOBEFX_SCENE_DIR must name sim/scenes"
#endif

namespace {

using namespace lobefx;

void expect_traced(const UnitModel& m, const std::vector<EdgeVector>& vs, const std::string& what) {
  const std::size_t n = vs.size();
  std::vector<std::int32_t> c[6];
  for (auto& a : c) a.resize(n);
  std::vector<std::uint16_t> mat(n);
  std::vector<std::uint32_t> nn(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < 6; ++j) c[j][i] = static_cast<std::int32_t>(vs[i].in[j]);
    mat[i] = static_cast<std::uint16_t>(vs[i].material);
    nn[i] = vs[i].n;
  }
  std::vector<std::int64_t> q(n), t2(n), w(n), cc(n), y(n), out(n);
  std::vector<std::uint8_t> z1(n), z3(n);
  const InputBatch b{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(), mat.data(), n,
                     nn.data()};
  stage_outputs_batch(m, b, {q.data(), z1.data(), t2.data(), w.data(), z3.data(), cc.data(), y.data(), out.data()});
  // Without y and out (the co-simulation takes them from eval_batch): the same stages.
  std::vector<std::int64_t> q2(n), t22(n), w2(n), cc2(n);
  std::vector<std::uint8_t> z12(n), z32(n);
  stage_outputs_batch(m, b, {q2.data(), z12.data(), t22.data(), w2.data(), z32.data(), cc2.data(), nullptr, nullptr});
  EXPECT_EQ(q2, q) << what;
  EXPECT_EQ(z12, z1) << what;
  EXPECT_EQ(t22, t2) << what;
  EXPECT_EQ(w2, w) << what;
  EXPECT_EQ(z32, z3) << what;
  EXPECT_EQ(cc2, cc) << what;
  for (std::size_t i = 0; i < n; ++i) {
    const StageTrace t = m.trace(vs[i].in, vs[i].material, vs[i].n);
    const bool zero1 = t.t_le0 || t.q_hi;
    ASSERT_EQ(q[i], t.q) << what << " " << i;
    ASSERT_EQ(z1[i], zero1) << what << " " << i;
    ASSERT_EQ(t2[i], t.theta2) << what << " " << i;
    ASSERT_EQ(w[i], t.w) << what << " " << i;
    ASSERT_EQ(z3[i], t.lut ? false : zero1 || t.cut) << what << " " << i;
    ASSERT_EQ(cc[i], t.c) << what << " " << i;
    ASSERT_EQ(y[i], t.y) << what << " " << i;
    ASSERT_EQ(out[i], t.out) << what << " " << i;
  }
}

std::vector<EdgeVector> random_vectors(const UnitModel& m, std::size_t n) {
  const fx::Format f = m.config().input_fmt();
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int64_t> code(f.min_raw(), f.max_raw());
  std::vector<EdgeVector> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& x : v[i].in) x = code(rng);
    v[i].material = static_cast<std::uint32_t>(i % m.materials().size());
    v[i].n = m.materials()[v[i].material].per_pixel ? static_cast<std::uint32_t>(rng() % 1024) : 0;
  }
  return v;
}

TEST(StageOutputs, AreTheTracesOnEveryUnit) {
  std::vector<std::pair<std::string, UnitConfig>> units;
  for (const std::string& n : rtl_config_names()) units.push_back({n, rtl_config(n)});
  for (const std::string s : {"glossy", "glossmap", "blinn", "lut"})
    units.push_back({s, derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/" + s + ".toml"), {300, 1}).cfg});
  for (const auto& [name, cfg] : units) {
    const UnitModel m(cfg);
    expect_traced(m, random_vectors(m, 3000), name + " random");
    expect_traced(m, directed_edge_vectors(m), name + " directed");
  }
}

TEST(StageOutputs, ABadCodeIsNamed) {
  const UnitModel m(rtl_config("narrow"));
  std::int32_t c[6] = {0, 0, 0, 0, 0, 99};
  std::uint16_t mat = 0;
  std::int64_t o[8];
  std::uint8_t z[2];
  const InputBatch b{c, c + 1, c + 2, c + 3, c + 4, c + 5, &mat, 1, nullptr};
  try {
    stage_outputs_batch(m, b, {o, z, o + 1, o + 2, z + 1, o + 3, o + 4, o + 5});
    ADD_FAILURE() << "no error for a code of 99 in s4.3";
  } catch (const DomainError& e) {
    EXPECT_EQ(e.field(), "hz code");
  }
}

}  // namespace
