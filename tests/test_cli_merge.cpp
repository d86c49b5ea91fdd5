// Campaigns beyond one process: `cosim --shard I/N` and `quant --grid --shard
// I/N` write JSON that `lobefx merge` adds up into the whole run's, key by key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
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
  const Result dir = run({"merge", d.string()});
  EXPECT_EQ(dir.code, 1);
  EXPECT_NE(dir.err.find(d.string() + ": is a directory, not a shard's JSON file"), std::string::npos) << dir.err;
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

// Shards as a hostile user edits them: each case below changes one thing in
// a campaign's true shards, and merge must refuse it (exit 1) with a message
// naming the file and the field. The campaign: minimal, 2 blocks (block 0
// with the directed corners, block 1 of 1000 vectors), in 2 shards; the
// quant grid in 2 shards.
using OJ = nlohmann::ordered_json;

struct Hostile {
  std::string name;
  bool quant;                                          // the quant grid's shards, else cosim's
  std::function<void(std::vector<OJ>&)> edit;          // on the shards' JSON
  std::function<void(std::vector<std::string>&)> text;  // or on their text
  int code;
  std::string message;  // on stderr; {0}, {1}: the shards' file names; {D}: the directed
                        // vectors (the datapath's edges), {B0}: block 0's vectors (262144 + D)
};

std::vector<std::string> true_shards(bool quant) {
  std::vector<std::string> texts;
  for (int i = 0; i < 2; ++i) {
    const std::string shard = std::to_string(i) + "/2";
    const Result r = quant ? run({"quant", "--grid", "--samples", "200", "--seed", "5", "--json", "--shard", shard})
                           : run({"cosim", "--config", "minimal", "--vectors", "263144", "--seed", "9", "--directed",
                                  "--gap", "0.05", "--json", "--shard", shard});
    EXPECT_EQ(r.code, 0) << r.err;
    texts.push_back(r.out);
  }
  return texts;
}

std::string replace_once(const std::string& s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return s;
  std::ostringstream o;
  o << s.substr(0, at) << to << s.substr(at + from.size());
  return o.str();
}

constexpr std::uint64_t kMax64 = ~std::uint64_t{0};

const std::vector<Hostile>& hostile_cases() {
  auto set = [](std::size_t file, const std::string& key, OJ v) {
    return [=](std::vector<OJ>& j) { j[file][OJ::json_pointer(key)] = v; };
  };
  auto set_all = [](const std::string& key, OJ v) {
    return [=](std::vector<OJ>& j) {
      for (auto& shard : j) shard[key] = v;
    };
  };
  static const std::vector<Hostile> cases = {
      {"TrueShards", false, [](std::vector<OJ>&) {}, {}, 0, ""},
      {"VectorsOne", false, set(0, "/vectors", 1), {}, 1,
       "{0}: \"vectors\" = 1 does not add up: blocks 0..0 of the campaign hold {B0} (262144 random, {D} directed)"},
      {"VectorsOneTooMany", false, set(1, "/vectors", 1001), {}, 1,
       "{1}: \"vectors\" = 1001 does not add up: blocks 1..1 of the campaign hold 1000 (1000 random, 0 directed)"},
      {"VectorsMax", false, set(0, "/vectors", kMax64), {}, 1,
       "{0}: \"vectors\" = 18446744073709551615 does not add up"},
      {"CyclesOne", false, set(1, "/cycles", 1), {}, 1,
       "{1}: \"cycles\" = 1 is out of range; allowed: >= "},
      {"LatencyZero", false, set(1, "/latency_cycles", 0), {}, 1,
       "{1}: \"latency_cycles\" = 0 is out of range; allowed: >= 5 (\"unit_latency\": no result comes out sooner "
       "than the pipeline's depth)"},
      {"ShardIndexChanged", false, set(1, "/shard/index", 0), {}, 1,
       "{1}: \"shard.index\" = 0 and \"shard.count\" = 2 give blocks [0, 1) of the campaign's 2, but "
       "\"shard.first_block\", \"shard.end_block\" are [1, 2): does not add up"},
      {"ShardCountZero", false, set(1, "/shard/count", 0), {}, 1,
       "{1}: \"shard.count\" = 0 is out of range; allowed: 1..1000000"},
      {"DuplicateKey", false, {},
       [](std::vector<std::string>& t) { t[0] = replace_once(t[0], "\"seed\": 9,", "\"seed\": 9, \"seed\": 10,"); }, 1,
       "{0}: the key \"seed\" appears twice in one object"},
      {"DuplicateNestedKey", false, {},
       [](std::vector<std::string>& t) { t[1] = replace_once(t[1], "\"index\": 1,", "\"index\": 1, \"index\": 0,"); },
       1, "{1}: the key \"shard.index\" appears twice in one object"},
      {"OtherUnit", false, set(1, "/unit_hash", "0000000000000000"), {}, 1,
       "{1}: \"unit_hash\" = \"0000000000000000\", but {0} has "},
      {"OtherRtl", false, set(1, "/rtl_hash", "0000000000000000"), {}, 1,
       "{1}: \"rtl_hash\" = \"0000000000000000\", but {0} has "},
      {"NoUnitHash", false, [](std::vector<OJ>& j) { j[1].erase("unit_hash"); }, {}, 1,
       "{1}: no key \"unit_hash\" (lobefx cosim --json of this version writes it)"},
      {"BlocksWrong", false, set_all("blocks", 3), {}, 1, "{0}: \"blocks\" = 3 does not add up: \"random_vectors\" = 263144 make 2 blocks of 262144"},
      {"BlockVectorsWrong", false, set_all("block_vectors", 1000), {}, 1, "{0}: \"block_vectors\" = 1000 is out of range; allowed: 262144 (the blocks of this version of lobefx)"},
      {"DirectedVectorsWrong", false, set(0, "/directed_vectors", 5), {}, 1,
       "{0}: \"directed_vectors\" = 5 does not add up: blocks 0..0 hold {D} of the campaign's {D} directed corners"},
      {"VectorsPerBlockWrong", false, set(1, "/shard/vectors_per_block/0/vectors", 999), {}, 1,
       "{1}: \"shard.vectors_per_block\" = [{\"blocks\":1,\"vectors\":999}] does not add up: blocks 1..1 hold "
       "[{\"blocks\":1,\"vectors\":1000}]"},
      {"MismatchesAboveVectors", false, set(1, "/mismatches", 1001), {}, 1,
       "{1}: \"mismatches\" = 1001 is out of range; allowed: 0..1000"},
      {"ThroughputWrong", false, set(1, "/throughput", 1.47), {}, 1,
       "{1}: \"throughput\" = 1.47 does not add up: \"vectors\" / \"cycles\" = "},
      {"SecondsNegative", false, set(1, "/seconds", -1.0), {}, 1,
       "{1}: \"seconds\" = -1.0 is out of range; allowed: >= 0"},
      {"JobsZero", false, set(1, "/jobs", 0), {}, 1, "{1}: \"jobs\" = 0 is out of range; allowed: 1..256"},
      {"CyclesSumWraps", false,
       [](std::vector<OJ>& j) {
         for (auto& s : j) {
           s["cycles"] = std::uint64_t{1} << 63;
           s["throughput"] = s["vectors"].get<double>() / static_cast<double>(std::uint64_t{1} << 63);
         }
       },
       {}, 1, "{1}: \"cycles\" = 9223372036854775808 takes the files' sum past 2^64 - 1 = 18446744073709551615"},
      {"FirstMismatchElsewhere", false,
       [](std::vector<OJ>& j) {
         j[1]["mismatches"] = 1;
         j[1]["first_mismatch"] = {{"vector", 5}, {"block", 0}};
       },
       {}, 1, "{1}: \"first_mismatch.block\" = 0 is out of range; allowed: 1 (the file's blocks 1..1)"},
      {"QuantTrueShards", true, [](std::vector<OJ>&) {}, {}, 0, ""},
      {"QuantE2eNegative", true, set(1, "/0/e2e_max_ulp", -1.0), {}, 1,
       "{1}: \"[0].e2e_max_ulp\" = -1.0 is out of range; allowed: >= 0 (an error in ulps)"},
      {"QuantRmsAboveMax", true, set(0, "/2/arith_rms_ulp", 99.0), {}, 1,
       "{0}: \"[2].arith_rms_ulp\" = 99.0 is out of range; allowed: 0.."},
      {"QuantPointMoved", true, set(1, "/0/n", 7.0), {}, 1, "{1}: \"[0].n\" = 7.0 and \"[0].k\" = "},
      {"QuantGridPointsWrong", true,
       [](std::vector<OJ>& j) {
         for (auto& s : j)
           for (auto& p : s) p["grid_points"] = 70;
       },
       {}, 1, "{0}: \"[0].grid_points\" = 70 is out of range; allowed: "},
      {"QuantSamplesZero", true, set(0, "/1/samples", 0), {}, 1,
       "{0}: \"[1].samples\" = 0 is out of range; allowed: 1..10000000 (quant --samples)"},
      {"QuantWorstNotTheMax", true, set(1, "/0/worst/ulp", 1e6), {}, 1,
       "{1}: \"[0].worst.ulp\" = 1000000.0 does not add up: the worst input's error is the maximum, "
       "\"[0].e2e_max_ulp\" = "},
      {"QuantOtherUnit", true, set(1, "/0/unit_hash", "0000000000000000"), {}, 1,
       "{1}: \"unit_hash\" = \"0000000000000000\", but {0} has "},
      {"QuantDuplicateKey", true, {},
       [](std::vector<std::string>& t) { t[1] = replace_once(t[1], "\"seed\": 5,", "\"seed\": 5, \"seed\": 6,"); }, 1,
       "{1}: the key \"[0].seed\" appears twice in one object"},
  };
  return cases;
}

void PrintTo(const Hostile& h, std::ostream* os) { *os << h.name; }

class CliMergeHostile : public ::testing::TestWithParam<Hostile> {};

TEST_P(CliMergeHostile, ExitCodeAndMessage) {
  const Hostile& h = GetParam();
  const fs::path d = temp_dir("hostile_" + h.name);
  std::vector<std::string> texts = true_shards(h.quant);
  std::string want = h.message;
  if (!h.quant) {
    const std::uint64_t d_all = OJ::parse(texts[0])["directed_corners"].get<std::uint64_t>();
    while (want.find("{D}") != std::string::npos) want = replace_once(want, "{D}", std::to_string(d_all));
    while (want.find("{B0}") != std::string::npos) want = replace_once(want, "{B0}", std::to_string(262144 + d_all));
  }
  if (h.edit) {
    std::vector<OJ> j;
    for (const auto& t : texts) j.push_back(OJ::parse(t));
    h.edit(j);
    for (std::size_t i = 0; i < j.size(); ++i) texts[i] = j[i].dump(2);
  }
  if (h.text) h.text(texts);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < texts.size(); ++i)
    files.push_back(write(d / ("s" + std::to_string(i) + ".json"), texts[i]));
  const std::string marks[2] = {"{0}", "{1}"};
  for (std::size_t i = 0; i < 2; ++i)
    while (want.find(marks[i]) != std::string::npos) want = replace_once(want, marks[i], files[i]);
  const Result m = run(with({"merge"}, files));
  EXPECT_EQ(m.code, h.code) << m.err;
  if (h.code != 0) {
    EXPECT_NE(m.err.find(want), std::string::npos) << "expected: " << want << "\ngot: " << m.err;
    EXPECT_TRUE(m.out.empty()) << m.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Shard, CliMergeHostile, ::testing::ValuesIn(hostile_cases()),
                         [](const ::testing::TestParamInfo<Hostile>& i) { return i.param.name; });

// A unit is its hashes, not the path of its scene: a scene edited between
// two shards (k = 3, then 2: latency 7, then 6) is two units, and one scene
// at two paths is one. (Slow: each unit is verilated on first use.)
std::string scene_copy(const fs::path& dir, int k) {
  std::ifstream in(std::string(LOBEFX_SCENE_DIR) + "/glossy.toml");
  std::stringstream text;
  text << in.rdbuf();
  fs::create_directories(dir);
  return write(dir / "glossy.toml", replace_once(text.str(), "k = 3", "k = " + std::to_string(k)));
}

const std::vector<std::string> kSceneCampaign = {"cosim", "--vectors", "262145", "--json"};

TEST(CliMerge, SceneEditedBetweenShardsIsRefusedSlow) {
  const fs::path d = temp_dir("scene_edited");
  const std::string scene = scene_copy(d / "scene", 3);
  const Result s0 = run(with(kSceneCampaign, {"--scene", scene, "--shard", "0/2"}));
  ASSERT_EQ(s0.code, 0) << s0.err;
  scene_copy(d / "scene", 2);
  const Result s1 = run(with(kSceneCampaign, {"--scene", scene, "--shard", "1/2"}));
  ASSERT_EQ(s1.code, 0) << s1.err;
  EXPECT_EQ(J::parse(s0.out)["latency_cycles"], 7);
  EXPECT_EQ(J::parse(s1.out)["latency_cycles"], 6);
  const std::string f0 = write(d / "s0.json", s0.out), f1 = write(d / "s1.json", s1.out);
  const Result m = run({"merge", f0, f1});
  EXPECT_EQ(m.code, 1);
  EXPECT_NE(m.err.find(f1 + ": \"unit_hash\" = \"" + J::parse(s1.out)["unit_hash"].get<std::string>() + "\", but " +
                       f0 + " has \"" + J::parse(s0.out)["unit_hash"].get<std::string>() +
                       "\": not shards of one campaign"),
            std::string::npos)
      << m.err;
}

TEST(CliMerge, SameSceneAtAnotherPathMergesSlow) {
  const fs::path d = temp_dir("scene_moved");
  const std::string a = scene_copy(d / "a", 3), b = scene_copy(d / "b", 3);
  const Result whole = run(with(kSceneCampaign, {"--scene", a}));
  ASSERT_EQ(whole.code, 0) << whole.err;
  const Result s0 = run(with(kSceneCampaign, {"--scene", a, "--shard", "0/2"}));
  const Result s1 = run(with(kSceneCampaign, {"--scene", b, "--shard", "1/2"}));
  ASSERT_EQ(s0.code, 0) << s0.err;
  ASSERT_EQ(s1.code, 0) << s1.err;
  const Result m = run({"merge", write(d / "s0.json", s0.out), write(d / "s1.json", s1.out)});
  ASSERT_EQ(m.code, 0) << m.err;
  const J merged = J::parse(m.out), w = J::parse(whole.out);
  for (const auto& [k, v] : w.items()) {
    if (timing_key(k)) continue;
    EXPECT_EQ(merged[k], v) << "key " << k;
  }
}

}  // namespace
