// lobefx import on the command line: the scene it writes (whole, where
// --out says, and one the parser takes), --json, and exit code 1 with the
// file and the reason for an asset that cannot be read or has no lobe,
// nothing written.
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
const std::string kModels = "/usr/share/assimp/models";
const std::string kClearCoat = kModels + "/glTF2/ClearCoat-glTF/ClearCoatTest.gltf";

TEST(CliImport, WritesASceneThatParses) {
  const fs::path d = testing_files::fresh_dir("cli_import_out");
  const auto r = testing_cli::run({"import", kClearCoat, "--out", (d / "cc.toml").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("24 material lobes, 1 left out"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: " + kClearCoat), std::string::npos) << r.err;  // the clamped ones
  const Scene s = load_scene((d / "cc.toml").string());
  EXPECT_EQ(s.asset, kClearCoat);
  EXPECT_EQ(s.materials.size(), 24u);
  // No temporary file left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  // Without --out the scene goes to standard output, the same text.
  const auto o = testing_cli::run({"import", kClearCoat});
  ASSERT_EQ(o.code, 0);
  EXPECT_EQ(o.out, testing_files::file_text(d / "cc.toml"));
  fs::remove_all(d);
}

TEST(CliImport, Json) {
  const auto r = testing_cli::run({"import", kClearCoat, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], kClearCoat);
  EXPECT_EQ(j["materials"].size(), 24u);
  EXPECT_EQ(j["left_out"].size(), 1u);
  EXPECT_EQ(j["left_out"][0]["name"], "LabelMaterial");
  EXPECT_NE(j["left_out"][0]["reason"].get<std::string>().find("below the scene's minimum"), std::string::npos);
  std::size_t clamped = 0, per_pixel = 0;
  for (const auto& m : j["materials"]) {
    clamped += m["clamped"].get<bool>();
    per_pixel += !m["per_pixel"].is_null();
    EXPECT_TRUE(m["source"]["index"].is_number());
  }
  EXPECT_EQ(clamped, 10u);
  EXPECT_EQ(per_pixel, 2u);
  EXPECT_EQ(j["warnings"].size(), clamped + 1);  // and the clear coat's weight texture not applied
}

TEST(CliImport, BadOrLobelessAssetsExitOneWritingNothing) {
  const fs::path d = testing_files::fresh_dir("cli_import_bad");
  for (const auto& [asset, piece] : std::vector<std::pair<std::string, std::string>>{
           {kModels + "/invalid/empty.obj", "Assimp cannot read it: OBJ-file is too small"},
           {kModels + "/glTF2/MissingBin/BoxTextured.gltf", "could not open referenced file"},
           {kModels + "/OBJ/spider.obj", "no material has a specular lobe"},
           {kModels + "/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", "below the scene's minimum"},
           {(d / "none.gltf").string(), "no such file"}}) {
    SCOPED_TRACE(asset);
    const auto r = testing_cli::run({"import", asset, "--out", (d / "s.toml").string()});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("lobefx import: " + asset + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(piece), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "s.toml"));
  }
  // A folder that cannot be written: exit 1, nothing left.
  const auto r = testing_cli::run({"import", kClearCoat, "--out", (d / "no" / "such" / "s.toml").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "no"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace lobefx
