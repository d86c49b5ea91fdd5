// lobefx import's mapping on real assets (Debian's assimp-testmodels): the
// expected n of every material comes from the formulas of material_map.hpp
// applied to values read out of the files here (the glTF JSON with
// nlohmann, the MTL text, the PNG texels with libpng), not from the importer.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "asset_load.hpp"
#include "domain.hpp"
#include "import_scene.hpp"
#include "material_map.hpp"
#include "scene.hpp"
#include "test_files_write.hpp"
#include "texture_image.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
using testing_files::write_png_grey;
const std::string kModels = "/usr/share/assimp/models";

nlohmann::json gltf_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

double expected_n(double r) { return 2 / std::pow(r, 4) - 2; }

// The least and greatest of one channel of a PNG (libpng, RGBA 8-bit).
std::pair<double, double> png_range(const std::string& path, int channel, int* w = nullptr, int* h = nullptr) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&img, path.c_str())) << path;
  img.format = PNG_FORMAT_RGBA;
  std::vector<png_byte> buf(PNG_IMAGE_SIZE(img));
  EXPECT_TRUE(png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr)) << path;
  if (w) *w = static_cast<int>(img.width);
  if (h) *h = static_cast<int>(img.height);
  int lo = 255, hi = 0;
  for (std::size_t i = static_cast<std::size_t>(channel); i < buf.size(); i += 4) lo = std::min<int>(lo, buf[i]), hi = std::max<int>(hi, buf[i]);
  return {lo / 255.0, hi / 255.0};
}

const ImportedMaterial* find(const MaterialMapping& m, const std::string& name) {
  for (const auto& x : m.materials)
    if (x.name == name) return &x;
  return nullptr;
}
const LeftOutMaterial* find_left(const MaterialMapping& m, const std::string& name) {
  for (const auto& x : m.left_out)
    if (x.name == name) return &x;
  return nullptr;
}
bool warned(const MaterialMapping& m, const std::vector<std::string>& parts) {
  for (const auto& w : m.warnings) {
    bool all = true;
    for (const auto& p : parts) all = all && w.find(p) != std::string::npos;
    if (all) return true;
  }
  return false;
}

// The brief's figures: roughness 0.44 -> 51.4, 0.6 -> 13.4, 0.841 -> 2.
TEST(AssetImport, RoughnessToN) {
  EXPECT_NEAR(n_of_roughness(0.44), 51.4, 0.05);
  EXPECT_NEAR(n_of_roughness(0.6), 13.4, 0.05);
  EXPECT_NEAR(n_of_roughness(0.841), 2.0, 0.01);
  EXPECT_EQ(n_of_roughness(1), 0);
  EXPECT_TRUE(std::isinf(n_of_roughness(0)));
  EXPECT_DOUBLE_EQ(n_of_texel("glossiness", 1, 0.4), n_of_roughness(0.6));
  EXPECT_DOUBLE_EQ(n_of_texel("ns", 80, 0.5), 40);
}

// Every material of the clear-coat asset: its roughnessFactor (or its
// texture's G range), its clear coat where clearcoatFactor > 0, left out
// below n = 1.5, clamped above 1e6 with a warning naming both n.
TEST(AssetImport, ClearCoatMaterialsFollowTheFormulas) {
  const std::string dir = kModels + "/glTF2/ClearCoat-glTF/";
  const auto j = gltf_json(dir + "ClearCoatTest.gltf");
  const LoadedAsset a = load_asset(dir + "ClearCoatTest.gltf");
  const MaterialMapping m = map_materials(a);
  ASSERT_EQ(j["materials"].size() + 1, a.materials.size());  // and Assimp's default
  int fixed = 0, per_pixel = 0, clamped = 0, left = 0, coats = 0;
  for (std::size_t i = 0; i < j["materials"].size(); ++i) {
    const auto& jm = j["materials"][i];
    const std::string name = jm["name"];
    SCOPED_TRACE(name);
    const auto& pbr = jm["pbrMetallicRoughness"];
    const double r = pbr.value("roughnessFactor", 1.0);
    double lo = expected_n(r), hi = lo;
    if (pbr.contains("metallicRoughnessTexture")) {
      const int tex = pbr["metallicRoughnessTexture"]["index"];
      const std::string img = j["images"][j["textures"][tex]["source"].get<int>()]["uri"];
      const auto [tlo, thi] = png_range(dir + img, 1);
      lo = expected_n(r * thi), hi = expected_n(r * tlo);
    }
    if (hi < SceneLimits::kNMin) {
      const LeftOutMaterial* l = find_left(m, name);
      ASSERT_NE(l, nullptr);
      EXPECT_NE(l->reason.find("below the scene's minimum"), std::string::npos) << l->reason;
      EXPECT_NE(l->reason.find(format_double(hi)), std::string::npos) << l->reason;
      EXPECT_EQ(l->source_index, i);
      ++left;
    } else {
      const ImportedMaterial* im = find(m, name);
      ASSERT_NE(im, nullptr);
      EXPECT_EQ(im->source_index, i);
      EXPECT_EQ(im->source_name, name);
      EXPECT_FALSE(im->clearcoat);
      EXPECT_NEAR(im->n, std::min(hi, SceneLimits::kNMax), 1e-9 * hi);
      if (lo != hi) {
        ASSERT_TRUE(im->texture.has_value());
        EXPECT_NEAR(im->n_lo, lo, 1e-9 * lo);
        EXPECT_EQ(im->texture->channel, 'g');
        ++per_pixel;
      } else {
        EXPECT_FALSE(im->texture.has_value());
        EXPECT_DOUBLE_EQ(im->value, static_cast<double>(static_cast<float>(r)));
        ++fixed;
      }
      if (hi > SceneLimits::kNMax) {
        EXPECT_TRUE(im->clamped);
        EXPECT_TRUE(warned(m, {name, format_double(hi), "clamped to n = " + format_double(SceneLimits::kNMax)}));
        ++clamped;
      }
    }
    const auto ext = jm.find("extensions");
    if (ext != jm.end() && ext->contains("KHR_materials_clearcoat")) {
      const auto& cc = (*ext)["KHR_materials_clearcoat"];
      if (cc.value("clearcoatFactor", 0.0) <= 0) continue;
      const double cr = cc.value("clearcoatRoughnessFactor", 0.0);
      const ImportedMaterial* c = find(m, name + " (clearcoat)");
      ASSERT_NE(c, nullptr);
      EXPECT_TRUE(c->clearcoat);
      EXPECT_EQ(c->source_index, i);
      if (cc.contains("clearcoatRoughnessTexture")) {
        const int tex = cc["clearcoatRoughnessTexture"]["index"];
        const std::string img = j["images"][j["textures"][tex]["source"].get<int>()]["uri"];
        const auto [tlo, thi] = png_range(dir + img, 1);
        ASSERT_TRUE(c->texture.has_value());
        EXPECT_NEAR(c->n_lo, expected_n(cr * thi), 1e-9 * c->n_lo);
        EXPECT_NEAR(c->n, std::min(SceneLimits::kNMax, expected_n(cr * tlo)), 1e-9 * c->n);
      } else {
        EXPECT_NEAR(c->n, std::min(SceneLimits::kNMax, expected_n(cr)), 1e-6 * c->n);
      }
      ++coats;
    }
  }
  EXPECT_GT(fixed, 0);
  EXPECT_EQ(per_pixel, 1);  // RoughVariations_Coating's metallicRoughnessTexture
  EXPECT_GT(clamped, 0);
  EXPECT_EQ(left, 1);       // LabelMaterial, roughness 0.9: n = 1.05
  EXPECT_EQ(coats, 6);
  EXPECT_EQ(m.materials.size() + m.left_out.size(), j["materials"].size() + coats);
}

TEST(AssetImport, SpecularGlossinessIsOneMinusGlossiness) {
  const std::string f = kModels + "/glTF2/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf";
  const auto j = gltf_json(f);
  const double g = j["materials"][0]["extensions"]["KHR_materials_pbrSpecularGlossiness"]["glossinessFactor"];
  const MaterialMapping m = map_materials(load_asset(f));
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].field, "glossinessFactor");
  EXPECT_EQ(m.materials[0].value, g);
  const double n = expected_n(1 - g);  // glossiness 1: roughness 0, n infinite
  EXPECT_EQ(m.materials[0].n, std::min(n, SceneLimits::kNMax));
  EXPECT_EQ(m.materials[0].clamped, n > SceneLimits::kNMax);
  EXPECT_TRUE(warned(m, {"Texture", format_double(n), "clamped"}));
}

TEST(AssetImport, AnimatedMorphCube) {
  const std::string f = kModels + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
  const auto j = gltf_json(f);
  const double r = j["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"];
  const MaterialMapping m = map_materials(load_asset(f));
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].name, j["materials"][0]["name"]);
  EXPECT_DOUBLE_EQ(m.materials[0].n, expected_n(r));  // 30
  EXPECT_EQ(m.materials[0].k, 0);                     // k = "auto" meets the budget at n = 30
  EXPECT_TRUE(m.left_out.empty());
}

// The same box as .gltf with a .bin, as .glb and as .gltf with embedded
// buffers: the same geometry; roughness 1 (the default) gives n = 0: no lobe.
TEST(AssetImport, BoxTexturedVariantsAgree) {
  std::vector<LoadedAsset> v;
  for (const char* f : {"/glTF2/BoxTextured-glTF/BoxTextured.gltf", "/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
                        "/glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"})
    v.push_back(load_asset(kModels + f));
  const auto j = gltf_json(kModels + "/glTF2/BoxTextured-glTF/BoxTextured.gltf");
  EXPECT_FALSE(j["materials"][0]["pbrMetallicRoughness"].contains("roughnessFactor"));
  for (const LoadedAsset& a : v) {
    SCOPED_TRACE(a.file);
    EXPECT_EQ(a.format, "gltf");
    EXPECT_EQ(a.triangles(), v[0].triangles());
    EXPECT_EQ(a.meshes[0].position, v[0].meshes[0].position);
    const MaterialMapping m = map_materials(a);
    EXPECT_TRUE(m.materials.empty());
    ASSERT_EQ(m.left_out.size(), 1u);
    EXPECT_EQ(m.left_out[0].name, j["materials"][0]["name"]);
    EXPECT_NE(m.left_out[0].reason.find("roughnessFactor = 1 gives n = 0"), std::string::npos) << m.left_out[0].reason;
    EXPECT_THROW(import_toml(a, m, ""), std::invalid_argument);  // nothing to write
  }
  // The .glb's embedded image decodes to the image the .gltf names beside it.
  int w = 0, h = 0;
  png_range(kModels + "/glTF2/BoxTextured-glTF/CesiumLogoFlat.png", 0, &w, &h);
  ASSERT_EQ(v[1].textures.size(), 1u);
  const TextureImage t = TextureImage::load("*0", &v[1]);
  EXPECT_EQ(t.width(), w);
  EXPECT_EQ(t.height(), h);
  const TextureImage file = TextureImage::load(kModels + "/glTF2/BoxTextured-glTF/CesiumLogoFlat.png", nullptr);
  for (int y = 0; y < h; y += 17)
    for (int x = 0; x < w; x += 13) EXPECT_EQ(t.texel(x, y, 1), file.texel(x, y, 1));
}

// The engine's camera: its node's matrix places it (glTF: -Z forward), the
// vertical field of view as the file gives it.
TEST(AssetImport, CamerasAsTheFileHasThem) {
  const std::string f = kModels + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  std::ifstream in(f, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::uint32_t len = static_cast<unsigned char>(b[12]) | static_cast<unsigned char>(b[13]) << 8 |
                            static_cast<unsigned char>(b[14]) << 16 | static_cast<unsigned>(static_cast<unsigned char>(b[15])) << 24;
  const auto j = nlohmann::json::parse(b.substr(20, len));
  const LoadedAsset a = load_asset(f);
  ASSERT_EQ(a.cameras.size(), 1u);
  EXPECT_NEAR(a.cameras[0].yfov, j["cameras"][0]["perspective"]["yfov"].get<double>(), 1e-6);
  for (const auto& node : j["nodes"])
    if (node.contains("camera")) {
      const auto& mx = node["matrix"];  // column-major: translation in 12..14, -Z is -column 2
      EXPECT_NEAR(a.cameras[0].position.x, mx[12].get<double>(), 1e-3);
      EXPECT_NEAR(a.cameras[0].position.y, mx[13].get<double>(), 1e-3);
      EXPECT_NEAR(a.cameras[0].position.z, mx[14].get<double>(), 1e-3);
      EXPECT_NEAR(a.cameras[0].forward.x, -mx[8].get<double>(), 1e-5);
      EXPECT_NEAR(a.cameras[0].forward.y, -mx[9].get<double>(), 1e-5);
      EXPECT_NEAR(a.cameras[0].forward.z, -mx[10].get<double>(), 1e-5);
    }
  // Every material has roughness 1: all left out, under names unique and valid for a scene.
  const MaterialMapping m = map_materials(a);
  EXPECT_TRUE(m.materials.empty());
  std::set<std::string> names;
  for (const auto& l : m.left_out) {
    EXPECT_TRUE(names.insert(l.name).second) << l.name;
    EXPECT_TRUE(std::regex_match(l.name, std::regex("[A-Za-z0-9 _.+()-]{1,64}"))) << l.name;
  }
  EXPECT_EQ(names.size(), j["materials"].size());
  // A TRS node's translation places its camera once (Assimp 5.2 also puts it in mPosition).
  const auto jc = gltf_json(kModels + "/glTF2/cameras/Cameras.gltf");
  const LoadedAsset c = load_asset(kModels + "/glTF2/cameras/Cameras.gltf");
  ASSERT_EQ(c.cameras.size(), 2u);
  EXPECT_NEAR(c.cameras[0].position.z, jc["nodes"][1]["translation"][2].get<double>(), 1e-6);
  EXPECT_NEAR(c.cameras[0].yfov, jc["cameras"][0]["perspective"]["yfov"].get<double>(), 1e-6);
  EXPECT_TRUE(c.cameras[1].orthographic);
  EXPECT_NEAR(c.cameras[1].half_height, jc["cameras"][1]["orthographic"]["ymag"].get<double>(), 1e-6);
}

TEST(AssetImport, TextureTransformAssetHasNoLobe) {
  const std::string f = kModels + "/glTF2/textureTransform/TextureTransformTest.gltf";
  const auto j = gltf_json(f);
  const MaterialMapping m = map_materials(load_asset(f));
  EXPECT_TRUE(m.materials.empty());
  // None gives a roughnessFactor or a metallicRoughnessTexture: glTF's
  // default roughness 1, n = 2/1 - 2 = 0, every one left out as that.
  ASSERT_EQ(m.left_out.size(), j["materials"].size());
  for (std::size_t i = 0; i < m.left_out.size(); ++i) {
    const auto& pbr = j["materials"][i]["pbrMetallicRoughness"];
    EXPECT_FALSE(pbr.contains("roughnessFactor") || pbr.contains("metallicRoughnessTexture"));
    const LeftOutMaterial* l = find_left(m, j["materials"][i]["name"]);
    ASSERT_NE(l, nullptr) << j["materials"][i]["name"];
    EXPECT_EQ(l->source_index, i);
    EXPECT_NE(l->reason.find("roughnessFactor = 1 gives n = 0"), std::string::npos) << l->reason;
  }
}

// The MTL's Ks and Ns: every material of the spider has Ks 0 0 0 and the
// concave polygon's Ns 400 has Ks 0 too: no lobe, named as zero specular.
TEST(AssetImport, ObjZeroSpecularIsLeftOut) {
  for (const char* base : {"spider", "concave_polygon"}) {
    SCOPED_TRACE(base);
    std::ifstream mtl(kModels + "/OBJ/" + base + ".mtl");
    std::map<std::string, std::string> ks;
    std::string line, cur;
    while (std::getline(mtl, line)) {
      std::istringstream s(line);
      std::string key;
      s >> key;
      if (key == "newmtl") s >> cur;
      if (key == "Ks") ks[cur] = line;
    }
    const MaterialMapping m = map_materials(load_asset(kModels + "/OBJ/" + base + ".obj"));
    EXPECT_TRUE(m.materials.empty());
    std::size_t zero = 0;
    for (const auto& l : m.left_out) {
      ASSERT_TRUE(ks.count(l.name)) << l.name;
      std::istringstream s(ks[l.name]);
      std::string key;
      double r = 1, g = 1, b = 1;
      s >> key >> r >> g >> b;
      if (l.reason.find("no mesh uses it") != std::string::npos) continue;
      EXPECT_EQ(r + g + b, 0);
      EXPECT_NE(l.reason.find("Ks = 0 0 0"), std::string::npos) << l.reason;
      ++zero;
    }
    EXPECT_GT(zero, 0u);
  }
}

// An OBJ/MTL of our own: n = Ns, map_Ns making it per pixel (Ns times the
// texel), Ns below the minimum, above the maximum, Ks 0, a name the scene
// format does not allow, and a mesh without normals.
TEST(AssetImport, ObjShininessIsN) {
  const fs::path d = testing_files::fresh_dir("asset_obj");
  std::vector<std::uint8_t> px{64, 96, 128, 192};
  write_png_grey(d / "gloss.png", 2, 2, px);
  std::ofstream(d / "m.mtl") << "newmtl shiny\nKs 0.5 0.5 0.5\nNs 80\n"
                                "newmtl dull\nKs 0.5 0.5 0.5\nNs 1\n"
                                "newmtl mirror\nKs 1 1 1\nNs 5000000\n"
                                "newmtl black\nKs 0 0 0\nNs 50\n"
                                "newmtl mapped\nKs 0.5 0.5 0.5\nNs 100\nmap_Ns gloss.png\n"
                                "newmtl bad,name\"x\nKs 0.5 0.5 0.5\nNs 20\n";
  std::ofstream o(d / "m.obj");
  o << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
  for (const char* m : {"shiny", "dull", "mirror", "black", "mapped", "bad,name\"x"})
    o << "usemtl " << m << "\nf 1/1 2/2 3/3\n";
  o.close();
  const LoadedAsset a = load_asset((d / "m.obj").string());
  EXPECT_TRUE(std::any_of(a.warnings.begin(), a.warnings.end(),
                          [](const std::string& w) { return w.find("GenSmoothNormals") != std::string::npos; }));
  for (const auto& mesh : a.meshes)
    for (std::size_t v = 0; v < mesh.vertices(); ++v)
      EXPECT_NEAR(std::hypot(mesh.normal[3 * v], mesh.normal[3 * v + 1], mesh.normal[3 * v + 2]), 1, 1e-6);
  const MaterialMapping m = map_materials(a);
  ASSERT_NE(find(m, "shiny"), nullptr);
  EXPECT_EQ(find(m, "shiny")->n, 80);
  EXPECT_EQ(find(m, "shiny")->field, "Ns");
  ASSERT_NE(find_left(m, "dull"), nullptr);
  EXPECT_NE(find_left(m, "dull")->reason.find("Ns = 1 gives n = 1"), std::string::npos) << find_left(m, "dull")->reason;
  ASSERT_NE(find(m, "mirror"), nullptr);
  EXPECT_EQ(find(m, "mirror")->n, SceneLimits::kNMax);
  EXPECT_TRUE(warned(m, {"mirror", "Ns = " + format_double(5e6), "n = " + format_double(5e6),
                         "clamped to n = " + format_double(SceneLimits::kNMax)}));
  ASSERT_NE(find_left(m, "black"), nullptr);
  const ImportedMaterial* mp = find(m, "mapped");
  ASSERT_NE(mp, nullptr);
  ASSERT_TRUE(mp->texture.has_value());
  EXPECT_NEAR(mp->n_lo, 100 * 64 / 255.0, 1e-9);
  EXPECT_NEAR(mp->n, 100 * 192 / 255.0, 1e-9);
  ASSERT_NE(find(m, "bad_name_x"), nullptr);
  EXPECT_EQ(find(m, "bad_name_x")->source_name, "bad,name\"x");
  // The scene it writes parses (its texture relative to the scene's folder) and keeps every n.
  const std::string toml = import_toml(a, m, d.string());
  EXPECT_NE(toml.find("texture = \"gloss.png\""), std::string::npos) << toml;
  const Scene s = parse_scene(toml, (d / "scene.toml").string());
  ASSERT_EQ(s.materials.size(), m.materials.size());
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    EXPECT_EQ(s.materials[i].name, m.materials[i].name);
    EXPECT_DOUBLE_EQ(s.materials[i].n, m.materials[i].n);
  }
  EXPECT_EQ(s.asset, (d / "m.obj").string());
  const auto& sm = *std::find_if(s.materials.begin(), s.materials.end(),
                                 [](const SceneMaterial& x) { return x.name == "mapped"; });
  ASSERT_TRUE(sm.texture.has_value());
  EXPECT_EQ(sm.texture->path, (d / "gloss.png").string());
  EXPECT_EQ(sm.texture->texel, "ns");
  EXPECT_EQ(sm.texture->factor, 100);
  const auto j = import_json(a, m);
  EXPECT_EQ(j["materials"][2]["per_pixel"]["texture"], (d / "gloss.png").string());
  EXPECT_EQ(j["materials"][0]["source"]["field"], "Ns");
  EXPECT_EQ(j["materials"][0]["source"]["value"], 80);
  EXPECT_TRUE(j["materials"][0]["per_pixel"].is_null());
  EXPECT_EQ(j["left_out"].size(), 2u);
  fs::remove_all(d);
}

// KHR_materials_specular (which Assimp 5.2 does not read): factor 0 or a
// black colour is no lobe; another factor keeps it.
TEST(AssetImport, KhrMaterialsSpecularZero) {
  const std::string src = kModels + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/";
  const fs::path d = testing_files::fresh_dir("asset_specular");
  fs::copy_file(src + "AnimatedMorphCube.bin", d / "AnimatedMorphCube.bin");
  for (const auto& [tag, ext] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"factor0", {{"specularFactor", 0}}},
           {"black", {{"specularColorFactor", {0, 0, 0}}}},
           {"half", {{"specularFactor", 0.5}}}}) {
    SCOPED_TRACE(tag);
    auto j = gltf_json(src + "AnimatedMorphCube.gltf");
    j["materials"][0]["extensions"]["KHR_materials_specular"] = ext;
    j["extensionsUsed"] = {"KHR_materials_specular"};
    const fs::path f = d / (tag + ".gltf");
    std::ofstream(f) << j.dump();
    const MaterialMapping m = map_materials(load_asset(f.string()));
    if (tag == "half") {
      ASSERT_EQ(m.materials.size(), 1u);
      EXPECT_EQ(m.materials[0].n, 30);
    } else {
      EXPECT_TRUE(m.materials.empty());
      ASSERT_EQ(m.left_out.size(), 1u);
      EXPECT_NE(m.left_out[0].reason.find("KHR_materials_specular"), std::string::npos) << m.left_out[0].reason;
    }
  }
  fs::remove_all(d);
}

// Assimp numbers a glTF's materials in the order it reads them (the
// texture-transform asset's "Rotation", materials[3], is its 6th): the
// file's KHR_materials_specular and index go to the material they belong to.
TEST(AssetImport, GltfMaterialsKeepTheFilesIndex) {
  const std::string src = kModels + "/glTF2/textureTransform/";
  const fs::path d = testing_files::fresh_dir("asset_order");
  for (const char* f : {"TextureTransformTest.bin", "Arrow.png", "Correct.png", "Error.png", "NotSupported.png", "UV.png"})
    fs::copy_file(src + f, d / f);
  auto j = gltf_json(src + "TextureTransformTest.gltf");
  ASSERT_EQ(j["materials"][3]["name"], "Rotation");
  for (auto& m : j["materials"]) m["pbrMetallicRoughness"]["roughnessFactor"] = 0.5;  // n = 30
  j["materials"][3]["extensions"]["KHR_materials_specular"] = {{"specularFactor", 0}};
  j["extensionsUsed"] = {"KHR_materials_specular"};
  std::ofstream(d / "t.gltf") << j.dump();
  const LoadedAsset a = load_asset((d / "t.gltf").string());
  ASSERT_EQ(a.materials.size(), j["materials"].size() + 1);
  EXPECT_NE(a.materials[3].source_index, 3u);  // Assimp's order is not the file's
  const MaterialMapping m = map_materials(a);
  ASSERT_EQ(m.left_out.size(), 1u);
  EXPECT_EQ(m.left_out[0].name, "Rotation");
  EXPECT_EQ(m.left_out[0].source_index, 3u);
  EXPECT_NE(m.left_out[0].reason.find("KHR_materials_specular"), std::string::npos) << m.left_out[0].reason;
  ASSERT_EQ(m.materials.size(), j["materials"].size() - 1);
  for (const ImportedMaterial& im : m.materials) {
    EXPECT_EQ(j["materials"][im.source_index]["name"], im.name);
    EXPECT_DOUBLE_EQ(im.n, 30);
  }
  // The import's provenance names the file's index.
  const std::string toml = import_toml(a, m, "");
  EXPECT_NE(toml.find("# source: material 6 \"Correct\""), std::string::npos) << toml;
  fs::remove_all(d);
}

// The clear-coat import is an ordinary scene: it parses, paths resolved
// against the scene's folder, [frame] asset naming the asset.
TEST(AssetImport, TheSceneWrittenParses) {
  const std::string f = kModels + "/glTF2/ClearCoat-glTF/ClearCoatTest.gltf";
  const LoadedAsset a = load_asset(f);
  const MaterialMapping m = map_materials(a);
  const Scene s = parse_scene(import_toml(a, m, ""), "/tmp/anywhere/import.toml");
  EXPECT_EQ(s.asset, f);
  ASSERT_EQ(s.materials.size(), m.materials.size());
  std::size_t textured = 0;
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    EXPECT_EQ(s.materials[i].name, m.materials[i].name);
    EXPECT_EQ(s.materials[i].per_pixel, m.materials[i].texture.has_value());
    textured += s.materials[i].texture.has_value();
  }
  EXPECT_EQ(textured, 2u);
  const auto j = import_json(a, m);
  EXPECT_EQ(j["source"], f);
  for (const char* k : {"name", "n", "per_pixel", "source", "clamped"}) EXPECT_TRUE(j["materials"][0].contains(k)) << k;
  for (const char* k : {"index", "field", "value"}) EXPECT_TRUE(j["materials"][0]["source"].contains(k)) << k;
  for (const char* k : {"lo", "hi", "texture", "channel"})
    EXPECT_TRUE(j["materials"][11]["per_pixel"].contains(k)) << j["materials"][11].dump();
  EXPECT_EQ(j["left_out"][0]["name"], "LabelMaterial");
  EXPECT_FALSE(j["warnings"].empty());
}

// Assimp's own invalid models and its glTF failure cases: an AssetError
// naming the file, with what is wrong (Assimp's message where it refused).
TEST(AssetImport, BadAssetsAreErrorsNamingTheFile) {
  std::vector<std::pair<std::string, std::string>> cases;
  for (const auto& e : fs::directory_iterator(kModels + "/invalid")) cases.push_back({e.path().string(), ""});
  const std::string g = kModels + "/glTF2/";
  for (const auto& [file, what] : std::vector<std::pair<std::string, std::string>>{
           {"MissingBin/BoxTextured.gltf", "could not open referenced file"},
           {"IndexOutOfRange/IndexOutOfRange.gltf", "indices out of range"},
           {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "no faces"},
           {"SchemaFailures/sceneWrongType.gltf", "was not of type"},
           {"RecursiveNodes/RecursiveNodes.gltf", "recursive"},
           {"TestNoRootNode/NoScene.gltf", "No scene"},
           {"TestNoRootNode/SceneWithoutNodes.gltf", "no triangle meshes"},
           {"wrongTypes/badArray.gltf", "not of type"},
           {"wrongTypes/badNumber.gltf", "not of type"},
           {"issue_3269/texcoord_crash.gltf", "TEXCOORD"},
           {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "is not finite"}})
    cases.push_back({g + file, what});
  for (const auto& [file, what] : cases) {
    SCOPED_TRACE(file);
    try {
      const LoadedAsset a = load_asset(file);
      // malformed2.obj names a material that does not exist: Assimp makes one, said in a warning.
      ASSERT_NE(file.find("malformed2.obj"), std::string::npos) << "loaded";
      EXPECT_FALSE(a.warnings.empty());
    } catch (const AssetError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
      if (file.find("OutOfMemory") != std::string::npos) {
        EXPECT_NE(msg.find("memory"), std::string::npos) << msg;
      }
    }
  }
}

// Broken files of our own: a truncated .glb, a .gltf whose .bin is missing,
// NaN and infinite positions, face indices out of range, a texture that
// does not decode, no file, a directory.
TEST(AssetImport, OwnBrokenAssets) {
  const fs::path d = testing_files::fresh_dir("asset_broken");
  {
    std::ifstream in(kModels + "/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(d / "cut.glb", std::ios::binary) << b.substr(0, b.size() / 2);
  }
  fs::copy_file(kModels + "/glTF2/BoxTextured-glTF/BoxTextured.gltf", d / "nobin.gltf");
  std::ofstream(d / "nan.obj") << "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(d / "inf.obj") << "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(d / "range.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  std::ofstream(d / "junk.png") << "this is not a PNG";
  std::ofstream(d / "t.mtl") << "newmtl m\nKs 1 1 1\nNs 50\nmap_Ns junk.png\n";
  std::ofstream(d / "tex.obj") << "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n";
  for (const auto& [file, what] : std::vector<std::pair<std::string, std::string>>{
           {"cut.glb", "Assimp cannot read it"},
           {"nobin.gltf", "could not open referenced file"},
           {"nan.obj", "is not finite"},
           {"inf.obj", "is not finite"},
           {"range.obj", "Assimp cannot read it"},
           {"tex.obj", "texture does not decode"},
           {"none.gltf", "no such file"},
           {".", "not a regular file"}}) {
    SCOPED_TRACE(file);
    const std::string p = (d / file).string();
    try {
      map_materials(load_asset(p));
      ADD_FAILURE() << "no error";
    } catch (const AssetError& e) {
      EXPECT_NE(std::string(e.what()).find(file == "tex.obj" ? (d / "junk.png").string() : p), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  fs::remove_all(d);
}

// Normals of zero length are replaced, with a warning.
TEST(AssetImport, BadNormalsAreReplacedWithAWarning) {
  const LoadedAsset a = load_asset(kModels + "/glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb");
  EXPECT_TRUE(std::any_of(a.warnings.begin(), a.warnings.end(),
                          [](const std::string& w) { return w.find("face normals") != std::string::npos; }));
  for (const auto& m : a.meshes)
    for (std::size_t v = 0; v < m.vertices(); ++v)
      EXPECT_NEAR(std::hypot(m.normal[3 * v], m.normal[3 * v + 1], m.normal[3 * v + 2]), 1, 1e-6);
}

// Sampling: bilinear between texel centres, each wrap mode.
TEST(AssetImport, TextureSampling) {
  const TextureImage t(4, 1, 1, {0, 100, 200, 255}, 255, "row");
  const auto c = TextureWrap::clamp, r = TextureWrap::repeat, m = TextureWrap::mirror;
  EXPECT_DOUBLE_EQ(t.sample(0.125, 0.5, 0, c, c), 0);          // texel 0's centre
  EXPECT_DOUBLE_EQ(t.sample(0.25, 0.5, 0, c, c), 50 / 255.0);  // halfway to texel 1
  EXPECT_DOUBLE_EQ(t.sample(0.0, 0.5, 0, c, c), 0);            // clamped at the edge
  EXPECT_DOUBLE_EQ(t.sample(0.0, 0.5, 0, r, r), 127.5 / 255.0);  // repeat: between texel 3 and 0
  EXPECT_DOUBLE_EQ(t.sample(1.125, 0.5, 0, r, r), 0);
  EXPECT_DOUBLE_EQ(t.sample(1.125, 0.5, 0, m, m), 255 / 255.0);  // mirrored: texel 3 again
  EXPECT_DOUBLE_EQ(t.sample(-0.125, 0.5, 0, m, m), 0);
  EXPECT_DOUBLE_EQ(t.sample(1e12 + 0.125, 0.5, 0, r, r), 0);
  EXPECT_EQ(t.range(0), std::make_pair(0.0, 1.0));
  EXPECT_EQ(t.texel(2, 0, 3), 1);  // no alpha: 1
}

}  // namespace
}  // namespace lobefx
