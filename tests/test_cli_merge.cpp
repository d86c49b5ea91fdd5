// Campaigns beyond one process: `cosim --shard I/N` and `quant --grid --shard
// I/N` write JSON that `lobefx merge` adds up into the whole run's, key by key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using lobefx::testing_cli::Result;
using lobefx::testing_cli::run;
using J = nlohmann::json;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lobefx_test_merge_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

// 5 blocks of 2^18 vectors (the last one short): 4 shards do not divide it evenly.
const std::vector<std::string> kCampaign = {"cosim",  "--config", "minimal", "--vectors", "1060921", "--seed",
                                            "77",     "--directed", "--stall", "0.1",     "--gap",   "0.05",
                                            "--json"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// Keys that are measured, not counted: the wall clock, and how many threads ran.
bool timing_key(const std::string& k) { return k == "seconds" || k == "vectors_per_second" || k == "jobs"; }

TEST(CliMerge, FourCosimShardsEqualTheWholeRun) {
  const fs::path d = temp_dir("cosim");
  const Result whole = run(with(kCampaign, {"--jobs", "2"}));
  ASSERT_EQ(whole.code, 0) << whole.err;
  const J w = J::parse(whole.out);
  ASSERT_EQ(w["blocks"], 5);
  std::vector<std::string> files;
  std::uint64_t shard_vectors = 0;
  for (int i = 0; i < 4; ++i) {
    const Result s = run(with(kCampaign, {"--shard", std::to_string(i) + "/4"}));
    ASSERT_EQ(s.code, 0) << s.err;
    const J j = J::parse(s.out);
    EXPECT_EQ(j["shard"]["index"], i);
    EXPECT_EQ(j["shard"]["count"], 4);
    shard_vectors += j["vectors"].get<std::uint64_t>();
    EXPECT_LT(j["vectors"].get<std::uint64_t>(), w["vectors"].get<std::uint64_t>()) << "a shard runs a part";
    files.push_back(write(d / ("shard" + std::to_string(i) + ".json"), s.out));
  }
  EXPECT_EQ(shard_vectors, w["vectors"].get<std::uint64_t>());
  // In any order.
  for (const auto& order : {files, std::vector<std::string>{files[2], files[0], files[3], files[1]}}) {
    const Result m = run(with({"merge"}, order));
    ASSERT_EQ(m.code, 0) << m.err;
    const J merged = J::parse(m.out);
    for (const auto& [k, v] : w.items()) {
      if (timing_key(k)) continue;
      ASSERT_TRUE(merged.contains(k)) << k;
      EXPECT_EQ(merged[k], v) << "key " << k;
    }
    EXPECT_EQ(merged["merged_files"], 4);
    EXPECT_GT(merged["seconds"].get<double>(), 0);
  }
}

TEST(CliMerge, ShardsThatAreNotOneCampaignAreRefused) {
  const fs::path d = temp_dir("bad");
  const std::vector<std::string> small = {"cosim", "--config", "minimal", "--vectors", "600000", "--json"};
  std::vector<std::string> f;
  for (int i = 0; i < 3; ++i) {
    const Result s = run(with(small, {"--shard", std::to_string(i) + "/3"}));
    ASSERT_EQ(s.code, 0) << s.err;
    f.push_back(write(d / ("s" + std::to_string(i) + ".json"), s.out));
  }
  // One missing: the blocks it holds are named.
  const Result missing = run({"merge", f[0], f[2]});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("lobefx merge: blocks 1..1 are in no file: a shard is missing (of 3 blocks)"),
            std::string::npos)
      << missing.err;
  EXPECT_TRUE(missing.out.empty());
  // The same shard twice.
  const Result twice = run({"merge", f[0], f[1], f[1], f[2]});
  EXPECT_EQ(twice.code, 1);
  EXPECT_NE(twice.err.find("blocks 1..1 are in " + f[1] + " too"), std::string::npos) << twice.err;
  // Another seed: another campaign.
  const Result other = run(with(small, {"--shard", "1/3", "--seed", "2"}));
  ASSERT_EQ(other.code, 0) << other.err;
  const std::string fo = write(d / "other.json", other.out);
  const Result mixed = run({"merge", f[0], fo, f[2]});
  EXPECT_EQ(mixed.code, 1);
  EXPECT_NE(mixed.err.find(fo + ": \"seed\" = 2, but " + f[0] + " has 1: not shards of one campaign"),
            std::string::npos)
      << mixed.err;
  // Not JSON, not there.
  const std::string junk = write(d / "junk.json", "{ nope");
  const Result bad = run({"merge", junk});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find(junk + ": not JSON"), std::string::npos) << bad.err;
  const Result absent = run({"merge", (d / "absent.json").string()});
  EXPECT_EQ(absent.code, 1);
  EXPECT_NE(absent.err.find("absent.json: cannot be read"), std::string::npos) << absent.err;
  // A cosim and a quant grid.
  const Result q = run({"quant", "--grid", "--samples", "100", "--json", "--shard", "0/2"});
  ASSERT_EQ(q.code, 0) << q.err;
  const Result kinds = run({"merge", write(d / "q.json", q.out), f[0]});
  EXPECT_EQ(kinds.code, 1);
  EXPECT_NE(kinds.err.find("not a quant --grid --json array"), std::string::npos) << kinds.err;
}

TEST(CliMerge, BadShardFlags) {
  for (const char* bad : {"4/4", "1/0", "x/2", "3", "1/1000001"}) {
    const Result r = run({"cosim", "--config", "minimal", "--vectors", "10", "--shard", bad});
    EXPECT_NE(r.code, 0) << bad;
    EXPECT_NE(r.err.find(std::string("lobefx cosim: --shard = ") + bad), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("allowed: I/N, whole numbers with N in [1, 1000000] and I in [0, N-1]"), std::string::npos)
        << r.err;
  }
  // A campaign larger than one process may run: split it.
  const Result big = run({"cosim", "--config", "minimal", "--vectors", "2000000000"});
  EXPECT_NE(big.code, 0);
  EXPECT_NE(big.err.find("allowed: at most 1000000000 in one process (split the campaign with more shards)"),
            std::string::npos)
      << big.err;
  // quant: --shard needs --grid, and no more shards than grid points.
  EXPECT_NE(run({"quant", "--n", "20", "--k", "2", "--shard", "0/2"}).code, 0);
  const Result many = run({"quant", "--grid", "--shard", "0/1000"});
  EXPECT_NE(many.code, 0);
  EXPECT_NE(many.err.find("lobefx quant: --shard = 0/1000 is out of range; allowed: N <= "), std::string::npos)
      << many.err;
}

TEST(CliMerge, FourQuantGridShardsEqualTheWholeGrid) {
  const fs::path d = temp_dir("quant");
  const std::vector<std::string> grid = {"quant", "--grid", "--samples", "3000", "--seed", "5", "--json"};
  const Result whole = run(grid);
  ASSERT_EQ(whole.code, 0) << whole.err;
  const J w = J::parse(whole.out);
  ASSERT_TRUE(w.is_array());
  std::vector<std::string> files;
  std::size_t points = 0;
  for (int i = 3; i >= 0; --i) {  // (any order)
    const Result s = run(with(grid, {"--shard", std::to_string(i) + "/4"}));
    ASSERT_EQ(s.code, 0) << s.err;
    points += J::parse(s.out).size();
    files.push_back(write(d / ("q" + std::to_string(i) + ".json"), s.out));
  }
  EXPECT_EQ(points, w.size());
  const Result m = run(with({"merge"}, files));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(J::parse(m.out), w);
  const Result missing = run({"merge", files[0], files[1]});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("are in no file: a shard is missing"), std::string::npos) << missing.err;
}

}  // namespace
