// The plan's unit on an asset's frame: the batch path's y against the scalar
// model, the doubles against the reference, the frame's quantization error
// figures (max, 99.9th percentile, mean) and samples, and frame.png: its
// pixels from the shading formula of frame_picture.hpp, its 8-bit figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "asset_load.hpp"
#include "frame_build.hpp"
#include "frame_eval.hpp"
#include "frame_picture.hpp"
#include "models.hpp"
#include "plan.hpp"
#include "scene.hpp"
#include "sphere_render.hpp"

namespace lobefx {
namespace {

// A UV sphere of our own (an OBJ with vertex normals): a highlight under the default light.
std::string sphere_obj() {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / "lobefx_frame_eval";
  std::filesystem::create_directories(d);
  std::ofstream(d / "s.mtl") << "newmtl shiny\nKs 1 1 1\nNs 50\n";
  std::ofstream o(d / "s.obj");
  o << "mtllib s.mtl\nusemtl shiny\n";
  const int nu = 64, nv = 32;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      const double x = std::sin(th) * std::cos(ph), y = std::cos(th), z = std::sin(th) * std::sin(ph);
      o << "v " << x << ' ' << y << ' ' << z << "\nvn " << x << ' ' << y << ' ' << z << "\n";
    }
  auto id = [&](int i, int j) { return j * (nu + 1) + i + 1; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), e = id(i, j + 1);
      o << "f " << a << "//" << a << ' ' << c << "//" << c << ' ' << b << "//" << b << "\n";
      o << "f " << a << "//" << a << ' ' << e << "//" << e << ' ' << c << "//" << c << "\n";
    }
  return (d / "s.obj").string();
}

struct Fixture {
  std::string file = sphere_obj();
  Scene scene = parse_scene("[frame]\nasset = \"" + file +
                                "\"\nwidth = 96\nheight = 96\n[[material]]\nname = \"shiny\"\nn = 50\nk = 2\n",
                            "/tmp/frame_eval.toml");
  LoadedAsset asset = load_asset(file);
  Plan plan = derive_plan(scene, {300, 1});
  UnitModel unit{plan.cfg};
  Frame frame = build_frame(scene, asset);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(FrameEval, BatchEqualsTheScalarModelAndTheReference) {
  const Fixture& f = fixture();
  ASSERT_GT(f.frame.evals.size(), 1500u);
  const FrameValues v = evaluate_frame(f.plan, f.unit, f.frame);
  ASSERT_EQ(v.y.size(), f.frame.evals.size());
  const PlannedMaterial& m = f.plan.materials[0];
  for (std::size_t i = 0; i < v.y.size(); ++i) {
    const FrameEval& e = f.frame.evals[i];
    EXPECT_EQ(v.y[i], f.unit.eval(f.unit.quantize(e.N, e.H), 0).y) << i;
    const double x = angle_between(e.N, e.H);
    EXPECT_EQ(v.blinn[i], blinn(x, 50));
    EXPECT_EQ(v.lobe[i], angle_based(x, 50, m.k, m.scale));
  }
}

TEST(FrameEval, QuantFiguresOverTheFramesPairs) {
  const Fixture& f = fixture();
  const FrameValues v = evaluate_frame(f.plan, f.unit, f.frame);
  const auto q = frame_quant(f.plan, f.frame, v);
  ASSERT_EQ(q.size(), 2u);  // the material, then (all)
  EXPECT_EQ(q[1].material, "(all)");
  std::vector<double> e;
  for (std::size_t i = 0; i < v.y.size(); ++i)
    e.push_back(std::abs(f.unit.y_value(v.y[i]) - v.lobe[i]) / std::ldexp(1.0, -f.plan.cfg.y_frac));
  std::sort(e.begin(), e.end());
  double sum = 0;
  for (double x : e) sum += x;
  for (const FrameQuant& x : q) {
    EXPECT_EQ(x.evaluations, e.size());
    EXPECT_DOUBLE_EQ(x.max_ulp, e.back());
    EXPECT_NEAR(x.mean_ulp, sum / static_cast<double>(e.size()), 1e-12);
    // The 99.9th percentile: at or above 99.9 % of the errors, the least such.
    const std::size_t below = static_cast<std::size_t>(std::count_if(e.begin(), e.end(), [&](double d) { return d <= x.p999_ulp; }));
    EXPECT_GE(static_cast<double>(below), 0.999 * static_cast<double>(e.size()));
    EXPECT_TRUE(std::find(e.begin(), e.end(), x.p999_ulp) != e.end());
    EXPECT_LT(static_cast<double>(std::count_if(e.begin(), e.end(), [&](double d) { return d < x.p999_ulp; })),
              0.999 * static_cast<double>(e.size()));
  }
}

TEST(FrameEval, SamplesAreTheLobesPairsSpreadOverTheAngle) {
  const Fixture& f = fixture();
  std::vector<std::size_t> count;
  const auto s = frame_samples(f.plan, f.frame, 50, &count);
  ASSERT_EQ(s.size(), 1u);
  const PlannedMaterial& m = f.plan.materials[0];
  const double cut = 1.05 * gran(m.n, m.k, m.scale);
  std::size_t in_lobe = 0;
  double lo = 10, hi = 0;
  for (const FrameEval& e : f.frame.evals) {
    const double x = angle_between(e.N, e.H);
    if (x < cut) ++in_lobe, lo = std::min(lo, x), hi = std::max(hi, x);
  }
  ASSERT_GT(in_lobe, 50u);
  EXPECT_EQ(count, std::vector<std::size_t>{in_lobe});
  ASSERT_EQ(s[0].size(), 50u);
  double prev = -1;
  for (const VectorPair& p : s[0]) {
    const double x = angle_between(p.N, p.H);
    EXPECT_LT(x, cut);
    EXPECT_GE(x, prev);  // in order of the angle
    prev = x;
  }
  EXPECT_EQ(angle_between(s[0].front().N, s[0].front().H), lo);
  EXPECT_EQ(angle_between(s[0].back().N, s[0].back().H), hi);
}

TEST(FramePicture, PixelsFollowTheShadingAndTheFiguresTheirValues) {
  EXPECT_EQ(srgb8(0), 0);
  EXPECT_EQ(srgb8(1), 255);
  EXPECT_EQ(srgb8(0.5), 188);        // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
  EXPECT_EQ(srgb8(0.002), 7);        // the linear toe: 12.92 * 0.002 * 255 = 6.6
  const ImageDiff d = image_diff({10, 20, 30, 40}, {10, 22, 30, 39});
  EXPECT_EQ(d.max_lsb, 2);
  EXPECT_DOUBLE_EQ(d.pixels_differing_pct, 50);
  ASSERT_TRUE(d.psnr_db.has_value());
  EXPECT_DOUBLE_EQ(*d.psnr_db, 10 * std::log10(255.0 * 255 / (5.0 / 4)));
  EXPECT_FALSE(image_diff({1, 2}, {1, 2}).psnr_db.has_value());

  const Fixture& f = fixture();
  const FrameValues v = evaluate_frame(f.plan, f.unit, f.frame);
  const FramePicture p = frame_picture(f.frame, v, f.plan.cfg.y_frac, "F(a) (double)");
  EXPECT_EQ(p.pixels, f.frame.pixels_hit);
  // The Blinn panel at each lit pixel: 0.15 D + 0.85 S in sRGB; find the panel by its first lit pixel.
  std::vector<double> spec(f.frame.diffuse.size(), 0), unit(f.frame.diffuse.size(), 0);
  for (std::size_t i = 0; i < f.frame.evals.size(); ++i) {
    spec[f.frame.evals[i].pixel] += f.frame.evals[i].n_dot_l * v.blinn[i];
    unit[f.frame.evals[i].pixel] += f.frame.evals[i].n_dot_l * f.unit.y_value(v.y[i]);
  }
  std::vector<std::uint8_t> gb, gu;
  for (std::size_t px = 0; px < spec.size(); ++px)
    if (f.frame.diffuse[px] >= 0) {
      gb.push_back(srgb8(kFrameDiffuse * f.frame.diffuse[px] + kFrameSpecular * spec[px]));
      gu.push_back(srgb8(kFrameDiffuse * f.frame.diffuse[px] + kFrameSpecular * unit[px]));
    }
  const ImageDiff vb = image_diff(gu, gb);
  EXPECT_EQ(p.vs_blinn.max_lsb, vb.max_lsb);
  EXPECT_EQ(p.vs_blinn.pixels_differing_pct, vb.pixels_differing_pct);
  // The unit's own lobe in double: within one 8-bit step.
  EXPECT_LE(p.vs_lobe_double.max_lsb, 1);
  // The image: two panels across and down, the frame's size each; the
  // Blinn panel's pixels where gb says, off-asset pixels the background.
  EXPECT_GT(p.image.width(), 2 * f.frame.width);
  EXPECT_GT(p.image.height(), 2 * f.frame.height);
  int x0 = -1, y0 = -1;
  for (int y = 0; y < p.image.height() && x0 < 0; ++y)
    for (int x = 0; x < p.image.width(); ++x)
      if (p.image.at(x, y) == kFrameBackground) {
        x0 = x, y0 = y;
        break;
      }
  ASSERT_GE(x0, 0);
  std::size_t k = 0;
  for (std::size_t px = 0; px < spec.size(); ++px) {
    const Rgb c = p.image.at(x0 + static_cast<int>(px % 96), y0 + static_cast<int>(px / 96));
    if (f.frame.diffuse[px] < 0) {
      EXPECT_EQ(c, kFrameBackground);
    } else {
      EXPECT_EQ(c, (Rgb{gb[k], gb[k], gb[k]}));
      ++k;
    }
  }
}

}  // namespace
}  // namespace lobefx
