// lobefx run on an asset's frame: the example asset scene at a small frame
// (its unit is the one cosim_scene_asset-clearcoat verilates), the frame's
// own evaluations on the RTL, the picture and its figures in summary.json;
// a broken asset failing as run's report rules say; and (slow: a unit of
// its own to verilate) `lobefx run ASSET`. A sphere scene's frame and image:
// test_run.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "file_text.hpp"
#include "scene.hpp"
#include "test_files_write.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using testing_files::file_text;

// A scene's text with its frame's size changed (the same plan: the frame is no part of it).
fs::path with_frame(const fs::path& from, const fs::path& dir, int w, int h) {
  std::string t = file_text(from);
  auto set = [&t](const std::string& key, int v) {
    const auto at = t.find(key + " = ");
    ASSERT_NE(at, std::string::npos) << key;
    t.replace(at, t.find('\n', at) - at, key + " = " + std::to_string(v));
  };
  set("width", w);
  set("height", h);
  const fs::path p = dir / from.filename();
  std::ofstream(p) << t;
  return p;
}

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return std::string(sig + 1, 3) == "PNG";
}

TEST(RunAsset, TheFrameIsTheAssetsPixels) {
  const fs::path d = testing_files::fresh_dir("run_asset_example");
  const fs::path scene = with_frame(fs::path(LOBEFX_SCENE_DIR) / "asset-clearcoat.toml", d, 240, 135);
  const auto r = testing_cli::run({"run", scene.string(), "--out", (d / "rep").string(), "--no-synth",
                                   "--cosim-vectors", "500", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& f = j["frame"];
  EXPECT_EQ(f["source"], "asset");
  EXPECT_EQ(f["width"], 240);
  EXPECT_EQ(f["height"], 135);
  EXPECT_EQ(f["lights"], 1);
  EXPECT_GT(f["pixels_hit"].get<long long>(), 1000);
  const long long evals = f["evaluations"];
  EXPECT_GT(evals, 100);
  // The RTL ran the frame's own evaluations, cycles as estimated.
  EXPECT_EQ(j["cost"]["evaluations_per_frame"], evals);
  for (const auto& run : j["cost"]["frame_on_rtl"]) {
    EXPECT_EQ(run["evaluations"], evals);
    EXPECT_EQ(run["cycles_estimated"], run["cycles_verilator"]);
    EXPECT_EQ(run["mismatches"], 0);
  }
  EXPECT_TRUE(j["cost"]["frame_cycles_match"].get<bool>());
  // The quantization error on the frame's pairs, per material and over all.
  const auto& q = f["quant"];
  ASSERT_EQ(q.size(), j["materials"].size() + 1);
  EXPECT_EQ(q.back()["material"], "(all)");
  EXPECT_EQ(q.back()["evaluations"], evals);
  for (const auto& m : q) EXPECT_LE(m["p999_ulp"].get<double>(), m["max_ulp"].get<double>());
  // Step 6 judged the materials of one n whose lobe the frame shows on the
  // frame's pairs; the coat (n = 1e6: no pixel centre within it) on the
  // samples; the textured one (its rows at its upper n, 5.8e5) on whichever
  // the frame's size gives, said with its count of frame pairs.
  ASSERT_EQ(f["judged_on"].size(), j["materials"].size());
  for (std::size_t i = 0; i < f["judged_on"].size(); ++i) {
    const std::string on = f["judged_on"][i]["on"];
    const std::string name = j["materials"][i]["name"];
    if (name == "RoughVariations_Coating") {
      const std::string pairs = std::to_string(q[i]["evaluations"].get<long long>());
      EXPECT_TRUE(on.rfind("frame (", 0) == 0 || on == "sampled (none of its " + pairs + " frame pairs within its lobe)")
          << on;
    } else {
      EXPECT_EQ(on.rfind(name == "Simple_Coated (clearcoat)" ? "sampled (none of its" : "frame (", 0), 0u) << on;
    }
  }
  // The picture: the unit within one 8-bit step of its own lobe in double.
  EXPECT_EQ(j["image"]["picture"], "frame.png");
  EXPECT_LE(j["image"]["vs_lobe_double"]["max_lsb"].get<int>(), 1);
  EXPECT_GT(j["image"]["vs_blinn"]["max_lsb"].get<int>(), 0);  // F(a) is not cos^n
  EXPECT_TRUE(is_png(d / "rep" / "frame.png"));
  const std::string csv = file_text(d / "rep" / "frame_quant.csv");
  EXPECT_EQ(csv.rfind("material,evaluations,max_ulp,p999_ulp,mean_ulp\n", 0), 0u);
  EXPECT_NE(r.err.find("and on the frame of /usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf"),
            std::string::npos);
  fs::remove_all(d);
}

// A broken asset: `run ASSET` stops before writing anything; a scene whose
// asset or texture is broken fails in step 2, its reports in DIR.failed,
// DIR untouched.
TEST(RunAsset, BrokenAssetsFailAsRunsDo) {
  const fs::path d = testing_files::fresh_dir("run_asset_broken");
  {
    std::ifstream in("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(d / "cut.glb", std::ios::binary) << b.substr(0, b.size() / 3);
  }
  const auto r0 = testing_cli::run({"run", (d / "cut.glb").string(), "--out", (d / "rep").string(), "--no-synth"});
  EXPECT_EQ(r0.code, 1);
  EXPECT_NE(r0.err.find((d / "cut.glb").string() + ": Assimp cannot read it"), std::string::npos) << r0.err;
  EXPECT_FALSE(fs::exists(d / "rep"));
  EXPECT_FALSE(fs::exists(d / "rep.failed"));

  std::ofstream(d / "s.toml") << "[frame]\nasset = \"cut.glb\"\nwidth = 32\nheight = 32\n"
                                 "[[material]]\nname = \"Texture\"\nn = 50\nk = 2\n";
  const auto r1 = testing_cli::run({"run", (d / "s.toml").string(), "--out", (d / "rep").string(), "--no-synth",
                                    "--samples", "300"});
  EXPECT_EQ(r1.code, 1);
  EXPECT_NE(r1.err.find("step 2 (quantization error): " + (d / "cut.glb").string()), std::string::npos) << r1.err;
  EXPECT_FALSE(fs::exists(d / "rep"));
  EXPECT_NE(file_text(d / "rep.failed" / "error.txt").find("Assimp cannot read it"), std::string::npos);

  // A scene's per-pixel material whose texture does not decode: step 2 names it.
  fs::remove_all(d / "rep.failed");
  std::ofstream(d / "m.obj") << "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                                "usemtl m\nf 1/1/1 2/2/1 3/3/1\n";
  std::ofstream(d / "t.mtl") << "newmtl m\nKs 1 1 1\nNs 50\n";
  std::ofstream(d / "junk.png") << "this is not a PNG";
  std::ofstream(d / "t.toml") << "[frame]\nasset = \"m.obj\"\nwidth = 32\nheight = 32\n"
                                 "[[material]]\nname = \"m\"\nn = { per_pixel = [10, 100] }\ntexture = \"junk.png\"\n"
                                 "channel = \"g\"\ntexel = \"ns\"\ntexel_factor = 100\nk = 3\n";
  const auto r2 = testing_cli::run({"run", (d / "t.toml").string(), "--out", (d / "rep").string(), "--no-synth",
                                    "--samples", "300"});
  EXPECT_EQ(r2.code, 1);
  EXPECT_NE(r2.err.find("step 2 (quantization error): " + (d / "junk.png").string() + ": texture does not decode"),
            std::string::npos)
      << r2.err;
  EXPECT_FALSE(fs::exists(d / "rep"));
  EXPECT_TRUE(fs::exists(d / "rep.failed" / "error.txt"));
  fs::remove_all(d);
}

// lobefx run ASSET: the import, not written, run whole; the default 1920 x 1080 frame.
TEST(RunAssetSlow, AnAssetDirectly) {
  const fs::path d = testing_files::fresh_dir("run_asset_direct");
  const std::string cube = "/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
  const auto r = testing_cli::run({"run", cube, "--out", (d / "rep").string(), "--no-synth", "--samples", "300",
                                   "--cosim-vectors", "500", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scene"], cube);
  EXPECT_EQ(j["frame"]["source"], "asset");
  EXPECT_EQ(j["frame"]["width"], 1920);
  EXPECT_EQ(j["materials"].size(), 1u);
  EXPECT_EQ(j["materials"][0]["n"], 30);
  EXPECT_TRUE(j["cost"]["frame_cycles_match"].get<bool>());
  EXPECT_TRUE(is_png(d / "rep" / "frame.png"));
  // Nothing but the reports: no scene file written beside the asset or the reports.
  for (const auto& e : fs::directory_iterator(d / "rep")) EXPECT_NE(e.path().extension(), ".toml") << e.path();
  fs::remove_all(d);
}

}  // namespace
}  // namespace lobefx
