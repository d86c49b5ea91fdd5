// Campaigns: the seeded random vectors made in blocks (random_vectors.hpp),
// the campaign cut into blocks and shards (cosim.hpp run_cosim), and the
// replay of a mismatch by its block.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <vector>

#include "cosim.hpp"
#include "plan.hpp"
#include "random_vectors.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cosim {
namespace {

struct Soa {
  explicit Soa(std::size_t n) : mat(n), nn(n) {
    for (auto& a : c) a.resize(n);
  }
  std::vector<std::int32_t> c[6];
  std::vector<std::uint16_t> mat;
  std::vector<std::uint32_t> nn;
  VectorsSoA view() {
    return {{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data()}, mat.data(), nn.data()};
  }
  Vector at(std::size_t i) const {
    Vector v;
    for (int j = 0; j < 6; ++j) v.in[j] = c[j][i];
    v.material = mat[i];
    v.n = nn[i];
    return v;
  }
};

bool same(const Vector& a, const Vector& b) { return a.in == b.in && a.material == b.material && a.n == b.n; }

// The named configurations and a unit with per-pixel materials.
std::vector<std::pair<std::string, std::shared_ptr<const UnitModel>>> units() {
  std::vector<std::pair<std::string, std::shared_ptr<const UnitModel>>> u;
  for (const auto& c : configs()) u.emplace_back(c, golden_model(c));
  u.emplace_back("glossmap-mixed", std::make_shared<const UnitModel>(
                                       derive_plan(load_scene(std::string(LOBEFX_SCENE_DIR) + "/glossmap-mixed.toml")).cfg));
  return u;
}

// The AVX-512 path, the AVX2 one and the scalar one give the same bits;
// vector i is the same whichever block it is made in, and alone
// (random_vector).
TEST(RandomVectors, EveryPathGivesTheSameVectors) {
  using Path = RandomVectors::Path;
  for (const auto& [name, m] : units()) {
    const RandomVectors gen(*m, 42);
    const std::size_t n = 5003;  // not a multiple of the chunk or of 8
    Soa a(n), b(n), c(n - 77);
    gen.fill(0, n, a.view());
    gen.fill_scalar(0, n, b.view());
    gen.fill(77, n - 77, c.view());
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(same(a.at(i), b.at(i))) << name << " vector " << i;
      if (i >= 77) {
        ASSERT_TRUE(same(a.at(i), c.at(i - 77))) << name << " vector " << i;
      }
    }
    for (const Path p : {Path::avx2, Path::avx512}) {
      if (!gen.supports(p)) continue;
      Soa d(n);
      gen.fill(0, n, d.view(), p);
      for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same(d.at(i), b.at(i))) << name << " path " << int(p) << " vector " << i;
    }
    for (std::size_t i : {0u, 1u, 63u, 64u, 65u, 4999u}) {
      EXPECT_TRUE(same(a.at(i), random_vector(*m, 42, i))) << name << " vector " << i;
      EXPECT_TRUE(same(a.at(i), gen.at(i))) << name << " vector " << i;
    }
    EXPECT_FALSE(same(a.at(10), random_vector(*m, 43, 10))) << name;
    // Not only the codes: the doubles they are rounded from, bit for bit.
    const std::vector<double> tb = gen.scaled_components(0, n, Path::scalar);
    for (const Path p : {Path::avx2, Path::avx512}) {
      if (!gen.supports(p)) continue;
      const std::vector<double> ta = gen.scaled_components(0, n, p);
      for (std::size_t i = 0; i < ta.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(ta[i]), std::bit_cast<std::uint64_t>(tb[i]))
            << name << " path " << int(p) << " value " << i;
    }
  }
}

// What the vectors are: every code in range, every material drawn, a
// per-pixel n in its material's range; a tenth raw codes, the rest unit
// vectors (as unit as their codes allow) with most angles within 1.25 times
// the material's cutoff.
TEST(RandomVectors, Distribution) {
  for (const auto& [name, m] : units()) {
    const RandomVectors gen(*m, 7);
    const std::size_t n = 40000;
    std::vector<Vector> vs(n);
    gen.fill(0, n, vs.data());
    const fx::Format f = m->config().input_fmt();
    std::set<std::uint32_t> mats;
    std::size_t unit = 0, in_lobe = 0;
    const double ulp = std::ldexp(1.0, -f.frac);
    for (const Vector& v : vs) {
      for (auto c : v.in) {
        ASSERT_GE(c, f.min_raw()) << name;
        ASSERT_LE(c, f.max_raw()) << name;
      }
      ASSERT_LT(v.material, m->materials().size()) << name;
      mats.insert(v.material);
      const MaterialConsts& mc = m->materials()[v.material];
      if (mc.per_pixel) {
        EXPECT_GE(v.n, m->quantize_n(mc.n_lo)) << name;
        EXPECT_LE(v.n, m->quantize_n(mc.n)) << name;
      } else {
        EXPECT_EQ(v.n, 0u) << name;
      }
      const Vec3 N = m->component_values(v.in, false), H = m->component_values(v.in, true);
      // Saturation at 1 - ulp costs up to one ulp on an axis.
      if (std::abs(norm(N) - 1) < 4 * ulp && std::abs(norm(H) - 1) < 4 * ulp) {
        ++unit;
        const double np = mc.per_pixel ? m->n_value(v.n) : mc.n;
        const double g = (M_PI / 2) / std::sqrt(0.95 * np / mc.k);
        if (angle_between(N, H) <= 1.25 * g + 8 * ulp) ++in_lobe;
      }
    }
    EXPECT_EQ(mats.size(), m->materials().size()) << name;
    // 90 % unit vectors (raw codes are almost never unit where codes are
    // fine enough to tell: not in narrow, B = 4), 75 % of all in the lobe.
    if (f.width >= 12) {
      EXPECT_NEAR(static_cast<double>(unit) / n, 0.90, 0.01) << name;
    }
    EXPECT_GT(static_cast<double>(in_lobe) / n, 0.73) << name;
  }
}

CosimOptions campaign(const std::string& config) {
  CosimOptions o;
  o.config = config;
  o.vectors = 3 * kBlockVectors + 12345;  // four blocks, the last short
  o.seed = 3;
  o.stall = 0.1;
  o.gap = 0.05;
  o.directed = true;
  return o;
}

// Four shards add up to the whole run, count by count; the whole run's
// counts do not depend on its number of jobs.
TEST(CosimCampaign, ShardsAddUpToTheWholeRun) {
  CosimOptions o = campaign("narrow");
  o.jobs = 2;
  const CosimResult whole = run_cosim(o);
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole.blocks, 4u);
  EXPECT_EQ(whole.vectors, o.vectors + whole.directed_vectors);
  EXPECT_GT(whole.directed_vectors, 0u);
  CosimResult sum;
  bool first = true;
  std::set<std::uint64_t> blocks;
  for (std::uint64_t i = 0; i < 4; ++i) {
    CosimOptions s = campaign("narrow");
    s.shard_index = i;
    s.shard_count = 4;
    const CosimResult r = run_cosim(s);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.directed_vectors, i == 0 ? whole.directed_vectors : 0u);
    for (std::uint64_t b = r.first_block; b < r.end_block; ++b) EXPECT_TRUE(blocks.insert(b).second) << b;
    sum.vectors += r.vectors;
    sum.cycles += r.cycles;
    sum.busy_cycles += r.busy_cycles;
    sum.blocked_cycles += r.blocked_cycles;
    if (first || r.latency_cycles < sum.latency_cycles) sum.latency_cycles = r.latency_cycles;
    first = false;
  }
  EXPECT_EQ(blocks.size(), 4u);
  EXPECT_EQ(sum.vectors, whole.vectors);
  EXPECT_EQ(sum.cycles, whole.cycles);
  EXPECT_EQ(sum.busy_cycles, whole.busy_cycles);
  EXPECT_EQ(sum.blocked_cycles, whole.blocked_cycles);
  EXPECT_EQ(sum.latency_cycles, whole.latency_cycles);
  // More shards than blocks: the extra shards are empty, the rest still cover it.
  std::uint64_t v = 0;
  for (std::uint64_t i = 0; i < 6; ++i) {
    CosimOptions s = campaign("narrow");
    s.vectors = kBlockVectors + 5;  // two blocks
    s.shard_index = i;
    s.shard_count = 6;
    v += run_cosim(s).vectors;
  }
  EXPECT_EQ(v, kBlockVectors + 5 + whole.directed_vectors);
  CosimOptions bad = campaign("narrow");
  bad.shard_index = 4;
  bad.shard_count = 4;
  EXPECT_THROW(run_cosim(bad), std::invalid_argument);
}

// A mismatch in the third block is reported with its number in the whole
// campaign and its block, and the shard that is that block alone finds it
// again, the same vector; the other shards do not.
TEST(CosimCampaign, AMismatchIsReplayedByItsBlock) {
  const CosimOptions o = campaign("minimal");
  auto m = golden_model("minimal");
  const std::uint64_t target = 2 * kBlockVectors + 777;  // a random vector's number
  const Vector tv = random_vector(*m, o.seed, target);
  const Reference wrong_once = [&](const Vector& v) {
    UnitOutput u = m->eval(v.in, v.material, v.n);
    if (same(v, tv)) u.y ^= 1;
    return u;
  };
  CosimOptions w = o;
  w.mismatch_trace = (std::filesystem::temp_directory_path() / "lobefx_test_campaign_mismatch.fst").string();
  const CosimResult r = run_cosim(w, &wrong_once);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_GE(r.mismatches, 1u);
  EXPECT_EQ(r.first->block, 2u);
  EXPECT_EQ(r.first->index, r.directed_vectors + target);
  EXPECT_TRUE(same(r.first->v, tv));
  EXPECT_EQ(r.first->trace_file, w.mismatch_trace);
  EXPECT_TRUE(std::filesystem::exists(w.mismatch_trace));
  std::filesystem::remove(w.mismatch_trace);
  CosimOptions replay = w;
  replay.shard_index = r.first->block;
  replay.shard_count = r.blocks;
  const CosimResult again = run_cosim(replay, &wrong_once);
  ASSERT_TRUE(again.first.has_value());
  EXPECT_EQ(again.first->index, r.first->index);
  EXPECT_EQ(again.first->cycle, r.first->cycle);
  EXPECT_EQ(again.vectors, kBlockVectors);
  CosimOptions other = w;
  other.shard_index = 1;
  other.shard_count = r.blocks;
  EXPECT_TRUE(run_cosim(other, &wrong_once).ok());
  std::filesystem::remove(w.mismatch_trace);
}

// The golden model run in batch a chunk ahead of the RTL (no per-vector
// reference): a golden model deliberately wrong on a few vectors (one
// material's angle scale moved by a part in 10^6) is caught at the first
// vector where it differs from the right one, numbered in the campaign, with
// one mismatch per vector where the two differ, as the per-vector reference
// path finds them; the replay of its block finds it again.
TEST(CosimCampaign, TheBatchedModelFindsAMismatchWhereItIs) {
  auto unit = named_unit("minimal");
  const std::shared_ptr<const UnitModel> right = unit->model();
  UnitConfig c = right->config();
  c.materials.back().scale *= 1 + 1e-6;
  const auto wrong = std::make_shared<const UnitModel>(c);
  CosimOptions o = campaign("minimal");
  o.vectors = 2 * kBlockVectors + 999;  // three blocks
  o.directed = false;  // (the corners are searched on the model)
  o.jobs = 2;
  // Where the two models differ, vector by vector.
  std::uint64_t first = ~std::uint64_t{0}, differ = 0;
  for (std::uint64_t i = 0; i < o.vectors; ++i) {
    const Vector v = random_vector(*right, o.seed, i);
    const UnitOutput a = right->eval(v.in, v.material, v.n), b = wrong->eval(v.in, v.material, v.n);
    if (a.y != b.y || a.out != b.out) {
      if (differ++ == 0) first = i;
    }
  }
  ASSERT_GT(differ, 0u);
  EXPECT_GT(first, 1000u) << "not past the first chunks: make the change smaller";
  std::cout << "the models differ on " << differ << " of " << o.vectors << " vectors, first " << first << "\n";

  CosimOptions batched = o;
  batched.model = wrong;
  batched.make_harness = [unit, wrong] { return unit->make_harness(wrong); };
  batched.mismatch_trace = (std::filesystem::temp_directory_path() / "lobefx_test_batched_mismatch.fst").string();
  // With every stage compared, the wrong s2 shows in w on (nearly) every
  // vector of that material, well before the outputs differ; y and out
  // differ exactly where the two models' outputs do.
  const CosimResult all = run_cosim(batched);
  EXPECT_EQ(all.output_mismatches, differ);
  EXPECT_GT(all.stage_mismatches, 10 * differ);
  ASSERT_TRUE(all.first.has_value());
  EXPECT_LT(all.first->index, first);
  EXPECT_EQ(all.first->boundary, 2) << all.first->report();  // w3: stage 3's output
  EXPECT_EQ(all.first->v.material, right->materials().size() - 1);
  // The outputs alone: the first vector where they differ.
  batched.check_stages = false;
  const CosimResult r = run_cosim(batched);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.mismatches, differ);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.first->index, first);
  EXPECT_EQ(r.first->block, first / kBlockVectors);
  EXPECT_TRUE(same(r.first->v, random_vector(*right, o.seed, first)));
  EXPECT_EQ(r.first->model.y, wrong->eval(r.first->v.in, r.first->v.material, r.first->v.n).y);
  EXPECT_EQ(r.first->rtl.y, right->eval(r.first->v.in, r.first->v.material, r.first->v.n).y);

  // The per-vector reference path: the same mismatches.
  const Reference ref = [&](const Vector& v) { return wrong->eval(v.in, v.material, v.n); };
  CosimOptions per_vector = o;
  per_vector.mismatch_trace = batched.mismatch_trace;
  const CosimResult p = run_cosim(per_vector, &ref);
  ASSERT_TRUE(p.first.has_value());
  EXPECT_EQ(p.mismatches, r.mismatches);
  EXPECT_EQ(p.first->index, r.first->index);
  EXPECT_EQ(p.first->cycle, r.first->cycle);

  // Its block alone finds it again.
  CosimOptions replay = batched;
  replay.shard_index = r.first->block;
  replay.shard_count = r.blocks;
  const CosimResult again = run_cosim(replay);
  ASSERT_TRUE(again.first.has_value());
  EXPECT_EQ(again.first->index, r.first->index);
  EXPECT_EQ(again.first->cycle, r.first->cycle);
  std::filesystem::remove(batched.mismatch_trace);

  // A golden model that does not drive the unit's pins is refused.
  UnitConfig other = c;
  other.input_bits -= 1;
  EXPECT_THROW(unit->make_harness(std::make_shared<const UnitModel>(other)), std::invalid_argument);
}

}  // namespace
}  // namespace lobefx::cosim
