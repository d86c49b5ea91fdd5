// The frame from an asset: which pixels its primary rays hit (against the
// asset's triangles projected here through the camera the glTF file gives),
// what every evaluation holds (N, H, N.L > 0, H the half-vector of L and the
// view direction of its pixel), the default framing and lights, the
// asset's own lights, per-pixel n from a texture (against texels and UVs
// worked out here), and a material's clear coat as a second lobe.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "asset_load.hpp"
#include "frame_build.hpp"
#include "frame_trace.hpp"
#include "frame_view.hpp"
#include "scene.hpp"
#include "test_files_write.hpp"

namespace lobefx {
namespace {

namespace fs = std::filesystem;
const std::string kModels = "/usr/share/assimp/models";

Scene asset_scene(const std::string& asset, int w, int h, const std::string& materials, int lights = 1) {
  return parse_scene("[frame]\nasset = \"" + asset + "\"\nwidth = " + std::to_string(w) + "\nheight = " +
                         std::to_string(h) + "\nlights = " + std::to_string(lights) + "\n" + materials,
                     "/tmp/frame_test.toml");
}

Vec3 unit(const Vec3& v) { return (1 / norm(v)) * v; }

// H is the half-vector of L and the direction back along its pixel's ray.
void check_eval(const FrameEval& e, const FrameView& view, int width) {
  EXPECT_NEAR(norm(e.N), 1, 1e-12);
  EXPECT_NEAR(norm(e.H), 1, 1e-12);
  Vec3 o, d;
  view.ray(static_cast<int>(e.pixel % width), static_cast<int>(e.pixel / width), o, d);
  const Vec3 V = -1 * d;
  // L from H and V: L = 2 (H.V) H - V.
  const Vec3 L = 2 * dot(e.H, V) * e.H - V;
  EXPECT_NEAR(norm(L), 1, 1e-5);
  EXPECT_NEAR(dot(e.N, L), e.n_dot_l, 1e-5);
  EXPECT_GT(e.n_dot_l, 0);
}

// The square of cameras/Cameras.gltf through its perspective camera: the
// pixels whose centres fall inside the projected triangles.
TEST(Frame, PixelsHitAreTheProjectedTriangles) {
  const std::string f = kModels + "/glTF2/cameras/Cameras.gltf";
  std::ifstream in(f);
  const auto j = nlohmann::json::parse(in);
  const LoadedAsset a = load_asset(f);
  const int W = 96, H = 96;  // the camera's aspect, 1
  const Scene s = asset_scene(f, W, H, "[[material]]\nname = \"material 0\"\nn = 50\nk = 2\n");
  const Frame fr = build_frame(s, a);
  // Project with the file's camera: at its node's translation, looking down -Z, yfov.
  const auto& t = j["nodes"][1]["translation"];
  const Vec3 eye{t[0], t[1], t[2]};
  const double tan_y = std::tan(j["cameras"][0]["perspective"]["yfov"].get<double>() / 2);
  auto project = [&](const Vec3& P, double& px, double& py) {
    const Vec3 d = P - eye;
    const double sx = d.x / -d.z / tan_y, sy = d.y / -d.z / tan_y;
    px = (sx + 1) / 2 * W;
    py = (1 - sy) / 2 * H;
  };
  std::size_t inside = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      bool hit = false;
      for (const auto& m : a.meshes)
        for (std::size_t tri = 0; tri < m.triangles() && !hit; ++tri) {
          double X[3], Y[3];
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.index[3 * tri + k];
            project({m.position[3 * v], m.position[3 * v + 1], m.position[3 * v + 2]}, X[k], Y[k]);
          }
          auto side = [&](int i, int k) { return (X[k] - X[i]) * (cy - Y[i]) - (Y[k] - Y[i]) * (cx - X[i]); };
          const double s0 = side(0, 1), s1 = side(1, 2), s2 = side(2, 0);
          hit = (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
        }
      inside += hit;
    }
  ASSERT_GT(inside, 500u);
  EXPECT_NEAR(static_cast<double>(fr.pixels_hit), static_cast<double>(inside), 2 + 0.002 * inside);
  EXPECT_NE(fr.view.find("the asset's camera"), std::string::npos) << fr.view;
  // One light, one lobe: an evaluation per lit pixel, each consistent.
  const FrameView view = frame_view(a, W, H);
  ASSERT_FALSE(fr.evals.empty());
  EXPECT_LE(fr.evals.size(), fr.pixels_hit);
  const Vec3 n0 = fr.evals[0].N;
  for (const FrameEval& e : fr.evals) {
    check_eval(e, view, W);
    EXPECT_EQ(e.material, 0);
    EXPECT_EQ(e.n, 50);
    EXPECT_NEAR(dot(e.N, n0), 1, 1e-9);  // a flat square: its face normal everywhere
  }
  EXPECT_EQ(fr.materials[0].evaluations, fr.evals.size());
  // The diffuse term of a lit pixel is its N.L.
  for (const FrameEval& e : fr.evals) EXPECT_NEAR(fr.diffuse[e.pixel], e.n_dot_l, 1e-6);
}

// Without a camera: the default framing holds the whole bounding box; the
// default lights are the sphere picture's (0.35, 0.45, 1) in the camera's frame.
TEST(Frame, DefaultFramingAndLights) {
  const LoadedAsset a = load_asset(kModels + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  ASSERT_TRUE(a.cameras.empty());
  const FrameView v = frame_view(a, 160, 90);
  EXPECT_NE(v.description.find("default framing"), std::string::npos);
  for (int c = 0; c < 8; ++c) {
    const Vec3 P{c & 1 ? a.hi.x : a.lo.x, c & 2 ? a.hi.y : a.lo.y, c & 4 ? a.hi.z : a.lo.z};
    const Vec3 d = P - v.eye;
    const double z = dot(d, v.forward);
    ASSERT_GT(z, 0);
    EXPECT_LT(std::abs(dot(d, v.right) / z / v.tan_half_y), 160.0 / 90);
    EXPECT_LT(std::abs(dot(d, v.up) / z / v.tan_half_y), 1.0);
  }
  const auto lights = frame_lights(a, v, 3);
  ASSERT_EQ(lights.size(), 3u);
  const Vec3 first = unit(0.35 * v.right + 0.45 * v.up + -1.0 * v.forward);
  EXPECT_NEAR(dot(lights[0].towards, first), 1, 1e-12);
  for (const auto& l : lights) {  // turned about the view axis: the same angle to it
    EXPECT_NEAR(dot(l.towards, -1 * v.forward), dot(first, -1 * v.forward), 1e-12);
  }
  const Scene s = asset_scene(a.file, 160, 90, "[[material]]\nname = \"Material\"\nn = 30\nk = 2\n", 3);
  const Frame f = build_frame(s, a);
  EXPECT_EQ(f.lights.size(), 3u);
  EXPECT_GT(f.pixels_hit, 0u);
  for (const FrameEval& e : f.evals) check_eval(e, v, 160);
}

// A unit quad in z = 0 with uv = (x, y), its n from a 4 x 1 map: each
// evaluation's n is Ns times the texel, bilinear between texel centres,
// wrapped, clamped into the scene's range; texels below n = 1.5 no lobe.
TEST(Frame, PerPixelNFromTheTexture) {
  const fs::path d = fs::temp_directory_path() / "lobefx_frame_tex";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::vector<std::uint8_t> texels{0, 85, 170, 255};
  testing_files::write_png_grey(d / "g.png", 4, 1, texels);
  std::ofstream(d / "q.mtl") << "newmtl gloss\nKs 1 1 1\nNs 200\nmap_Ns g.png\n";
  std::ofstream(d / "q.obj") << "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                "vn 0 0 1\nusemtl gloss\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  const LoadedAsset a = load_asset((d / "q.obj").string());
  for (const char* wrap : {"clamp", "repeat"}) {
    SCOPED_TRACE(wrap);
    const Scene s = asset_scene((d / "q.obj").string(), 120, 90,
                                std::string("[[material]]\nname = \"gloss\"\nn = { per_pixel = [2, 150] }\nk = 1\n"
                                            "texture = \"") +
                                    (d / "g.png").string() + "\"\nchannel = \"r\"\ntexel = \"ns\"\ntexel_factor = 200\n"
                                    "wrap = \"" + wrap + "\"\n");
    const Frame f = build_frame(s, a);
    const FrameView v = frame_view(a, 120, 90);
    ASSERT_GT(f.evals.size(), 100u);
    std::size_t clamped = 0;
    for (const FrameEval& e : f.evals) {
      Vec3 o, dir;
      v.ray(static_cast<int>(e.pixel % 120), static_cast<int>(e.pixel / 120), o, dir);
      const double t = -o.z / dir.z;
      const double u = o.x + t * dir.x;  // uv = (x, y) on the quad
      // Bilinear over the 4 texels, centres at (i + 0.5) / 4.
      const double x = u * 4 - 0.5;
      const int i0 = static_cast<int>(std::floor(x));
      const double w = x - i0;
      auto at = [&](int i) {
        const int k = std::string(wrap) == "clamp" ? std::clamp(i, 0, 3) : ((i % 4) + 4) % 4;
        return texels[static_cast<std::size_t>(k)] / 255.0;
      };
      const double n = 200 * ((1 - w) * at(i0) + w * at(i0 + 1));
      ASSERT_GE(n, SceneLimits::kNMin) << "a texel below the minimum has no lobe";
      const double expect = std::clamp(n, 2.0, 150.0);
      clamped += expect != n;
      EXPECT_NEAR(e.n, expect, 2e-4 * expect) << "u " << u;
      check_eval(e, v, 120);
    }
    EXPECT_GT(clamped, 0u);
    EXPECT_EQ(f.materials[0].clamped, clamped);
    if (std::string(wrap) == "clamp") {
      EXPECT_GT(f.materials[0].texel_below_min, 0u);
    }
  }
  fs::remove_all(d);
}

// A glTF of our own with a KHR_lights_punctual directional light, turned
// by its node: the frame's only light, towards minus its -Z.
TEST(Frame, TheAssetsOwnLight) {
  const fs::path d = fs::temp_directory_path() / "lobefx_frame_light";
  fs::remove_all(d);
  fs::create_directories(d);
  const float pos[] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
  const float nrm[] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  {
    std::ofstream b(d / "t.bin", std::ios::binary);
    b.write(reinterpret_cast<const char*>(pos), sizeof pos);
    b.write(reinterpret_cast<const char*>(nrm), sizeof nrm);
  }
  const double q[4] = {-0.3826834323650898, 0, 0, 0.9238795325112867};  // -45 degrees about X
  nlohmann::json j = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_lights_punctual"}},
      {"extensions", {{"KHR_lights_punctual", {{"lights", {{{"type", "directional"}, {"name", "sun"}}}}}}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"nodes",
       {{{"mesh", 0}},
        {{"rotation", {q[0], q[1], q[2], q[3]}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}}}},
      {"materials", {{{"name", "m"}, {"pbrMetallicRoughness", {{"roughnessFactor", 0.5}}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"material", 0}}}}}}},
      {"buffers", {{{"uri", "t.bin"}, {"byteLength", sizeof pos + sizeof nrm}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof pos}},
                       {{"buffer", 0}, {"byteOffset", sizeof pos}, {"byteLength", sizeof nrm}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                      {"min", {-1, -1, 0}}, {"max", {1, 1, 0}}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}}};
  std::ofstream(d / "t.gltf") << j.dump();
  const LoadedAsset a = load_asset((d / "t.gltf").string());
  ASSERT_EQ(a.lights.size(), 1u);
  // R(q) (0, 0, -1) for a rotation about X by -45 degrees: (0, -sin 45, -cos 45).
  const Vec3 dir{0, -std::sqrt(0.5), -std::sqrt(0.5)};
  EXPECT_NEAR(dot(a.lights[0].direction, dir), 1, 1e-6);
  const Scene s = asset_scene(a.file, 64, 64, "[[material]]\nname = \"m\"\nn = 30\nk = 2\n", 5);
  const Frame f = build_frame(s, a);
  ASSERT_EQ(f.lights.size(), 1u);  // the asset's light, not the scene's five
  EXPECT_NE(f.lights[0].find("the asset's directional light"), std::string::npos) << f.lights[0];
  ASSERT_FALSE(f.evals.empty());
  const FrameView v = frame_view(a, 64, 64);
  for (const FrameEval& e : f.evals) {
    check_eval(e, v, 64);
    EXPECT_NEAR(e.n_dot_l, dot(e.N, -1 * dir), 1e-6);
  }
  fs::remove_all(d);
}

// A coated material's pixels carry both lobes, the same N and H; a scene
// material the asset has no lobe of is named.
TEST(Frame, ClearCoatIsASecondLobe) {
  const std::string f = kModels + "/glTF2/ClearCoat-glTF/ClearCoatTest.gltf";
  const LoadedAsset a = load_asset(f);
  const Scene s = asset_scene(f, 160, 90,
                              "[[material]]\nname = \"Simple_Coated\"\nn = 51.36\nk = 2\n"
                              "[[material]]\nname = \"Simple_Coated (clearcoat)\"\nn = 1e6\nk = 2\n"
                              "[[material]]\nname = \"not in the asset\"\nn = 10\nk = 2\n");
  const Frame fr = build_frame(s, a);
  ASSERT_GT(fr.materials[0].evaluations, 0u);
  EXPECT_EQ(fr.materials[0].evaluations, fr.materials[1].evaluations);
  EXPECT_EQ(fr.materials[2].evaluations, 0u);
  EXPECT_FALSE(fr.materials[2].in_asset);
  EXPECT_TRUE(std::any_of(fr.warnings.begin(), fr.warnings.end(),
                          [](const std::string& w) { return w.find("'not in the asset'") != std::string::npos; }));
  for (std::size_t i = 0; i + 1 < fr.evals.size(); i += 2) {
    EXPECT_EQ(fr.evals[i].material, 0);
    EXPECT_EQ(fr.evals[i + 1].material, 1);
    EXPECT_EQ(fr.evals[i].pixel, fr.evals[i + 1].pixel);
    EXPECT_EQ(dot(fr.evals[i].H, fr.evals[i + 1].H), dot(fr.evals[i].H, fr.evals[i].H));
  }
  // Packets of 16 and single rays hit the same pixels and triangles.
  const FrameTracer tracer(a);
  const FrameView v = frame_view(a, 160, 90);
  const auto p = tracer.trace(v), one = tracer.trace(v, FrameTracer::Rays::single);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].mesh, one[i].mesh);
    EXPECT_EQ(p[i].triangle, one[i].triangle);
  }
}

// A frame past FrameLimits is refused, naming the scene, before any ray.
TEST(Frame, AFramePastTheLimitIsRefused) {
  const std::string f = kModels + "/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
  const LoadedAsset a = load_asset(f);
  const Scene s = asset_scene(f, 16384, 16384, "[[material]]\nname = \"Material\"\nn = 30\nk = 2\n");
  try {
    build_frame(s, a);
    ADD_FAILURE() << "built";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/frame_test.toml: [frame] width x height = 16384 x 16384"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(FrameLimits::kPixelsMax)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lobefx
