// The scene keys of an asset's frame: [frame] asset and a per-pixel
// material's texture, channel, texel, texel_factor, wrap; paths resolved
// against the scene file's folder; every bad value named with its line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scene.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;

struct Files {
  fs::path dir = fs::temp_directory_path() / "lobefx_scene_asset";
  Files() {
    fs::remove_all(dir);
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "sub" / "a.gltf") << "{}";
    std::ofstream(dir / "sub" / "r.png") << "png";
  }
  ~Files() { fs::remove_all(dir); }
  std::string scene(const std::string& material_keys, const std::string& frame = "asset = \"sub/a.gltf\"\n") const {
    return "[frame]\n" + frame + "\n[[material]]\nname = \"m\"\nn = { per_pixel = [4, 400] }\nk = 1\n" + material_keys;
  }
  std::string file() const { return (dir / "s.toml").string(); }
};

TEST(SceneAsset, PathsBesideTheScene) {
  const Files f;
  const Scene s = parse_scene(f.scene("texture = \"sub/r.png\"\nchannel = \"b\"\ntexel = \"ns\"\ntexel_factor = 400\n"
                                      "wrap = [\"clamp\", \"mirror\"]\n"),
                              f.file());
  EXPECT_EQ(s.asset_given, "sub/a.gltf");
  EXPECT_EQ(s.asset, (f.dir / "sub" / "a.gltf").string());
  ASSERT_TRUE(s.materials[0].texture.has_value());
  const SceneTexture& t = *s.materials[0].texture;
  EXPECT_EQ(t.path, (f.dir / "sub" / "r.png").string());
  EXPECT_EQ(t.channel, 'b');
  EXPECT_EQ(t.texel, "ns");
  EXPECT_EQ(t.factor, 400);
  EXPECT_EQ(t.wrap_u, "clamp");
  EXPECT_EQ(t.wrap_v, "mirror");
  // Defaults: G, roughness, factor 1, repeat; "*N" names the asset's embedded texture.
  const Scene d = parse_scene(f.scene("texture = \"*3\"\n"), f.file());
  EXPECT_EQ(d.materials[0].texture->path, "*3");
  EXPECT_EQ(d.materials[0].texture->channel, 'g');
  EXPECT_EQ(d.materials[0].texture->texel, "roughness");
  EXPECT_EQ(d.materials[0].texture->wrap_u, "repeat");
  // No asset: the sphere's frame, as before.
  EXPECT_TRUE(parse_scene("[[material]]\nname = \"m\"\nn = 40\nk = 2\n").asset.empty());
}

TEST(SceneAsset, BadValuesAreNamed) {
  const Files f;
  struct Case {
    std::string text;
    int line;
    std::string key, piece;
  };
  const std::vector<Case> cases{
      {f.scene("", "asset = \"sub/none.gltf\"\n"), 2, "frame.asset", "does not exist"},
      {f.scene("", "asset = \"sub\"\n"), 2, "frame.asset", "not a regular file"},
      {f.scene("", "asset = \"\"\n"), 2, "frame.asset", "a 3D asset file"},
      {f.scene("texture = \"sub/none.png\"\n"), 8, "material[1].texture", "does not exist"},
      {f.scene("texture = \"*x\"\n"), 8, "material[1].texture", "embedded texture N"},
      {f.scene("texture = \"sub/r.png\"\nchannel = \"x\"\n"), 9, "material[1].channel", "\"r\", \"g\", \"b\" or \"a\""},
      {f.scene("texture = \"sub/r.png\"\ntexel = \"shiny\"\n"), 9, "material[1].texel", "roughness"},
      {f.scene("texture = \"sub/r.png\"\ntexel_factor = 0\n"), 9, "material[1].texel_factor", "(0, 1e+06]"},
      {f.scene("texture = \"sub/r.png\"\nwrap = \"tile\"\n"), 9, "material[1].wrap", "repeat"},
      {f.scene("texture = \"sub/r.png\"\nwrap = [\"clamp\"]\n"), 9, "material[1].wrap", "[u, v]"},
      {f.scene("channel = \"g\"\n"), 8, "material[1].channel", "only with texture"},
      {f.scene("texture = \"sub/r.png\"\n", "width = 64\n"), 8, "material[1].texture", "[frame] asset only"},
      {"[frame]\nasset = \"sub/a.gltf\"\n[[material]]\nname = \"m\"\nn = 40\nk = 2\ntexture = \"sub/r.png\"\n", 7,
       "material[1].texture", "per_pixel"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      parse_scene(c.text, f.file());
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.piece), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(f.file() + ":", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace lobefx
