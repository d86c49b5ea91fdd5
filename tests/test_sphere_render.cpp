// The sphere picture (core/report/sphere_render.hpp): layout, background, the highlight
// pixel, every panel pixel against an independent evaluation of the geometry
// the header documents, the unit's error on the built-in scene's plan, and the
// PNG on disk read back with libpng.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "models.hpp"
#include "plan.hpp"
#include "scene.hpp"
#include "sphere_render.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

constexpr int kSize = 96;
const Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0};

// A fast fixture: the default configuration's unit (24-bit inputs) with its
// example materials (20,1) (100,2) (1000,3) (10000,5), rendered once.
class SphereRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<UnitModel>(default_config());
    mats_.clear();
    const char* names[] = {"wide", "medium", "narrow", "needle"};
    for (std::uint32_t i = 0; i < model_->materials().size(); ++i)
      mats_.push_back({names[i % 4], model_->materials()[i].n, model_->materials()[i].k, i});
    SphereRenderOptions o;
    o.size = kSize;
    pic_ = std::make_unique<RenderedSpheres>(render_spheres(*model_, mats_, o));
  }
  static void TearDownTestSuite() {
    pic_.reset();
    model_.reset();
  }
  static int rows() { return static_cast<int>(mats_.size()); }
  static std::unique_ptr<UnitModel> model_;
  static std::vector<SphereMaterial> mats_;
  static std::unique_ptr<RenderedSpheres> pic_;
};
std::unique_ptr<UnitModel> SphereRender::model_;
std::vector<SphereMaterial> SphereRender::mats_;
std::unique_ptr<RenderedSpheres> SphereRender::pic_;

// Pixel centre and normal exactly as sphere_render.hpp documents them.
bool normal_at(int i, int j, int size, Vec3& N) {
  const double u = (2.0 * i + 1 - size) / size, v = (size - 2.0 * j - 1) / size;
  const double r2 = u * u + v * v;
  if (!(r2 < 1)) return false;
  N = {u, v, std::sqrt(1 - r2)};
  return true;
}

Rgb grey(double v) {
  const std::uint8_t g = lobe_grey(v);
  return {g, g, g};
}

// Checks every pixel of every panel against the geometry sphere_render.hpp
// documents, evaluated here independently, and the statistics from the same
// numbers.
void expect_pixels_match(const UnitModel& model, const std::vector<SphereMaterial>& mats,
                         const RenderedSpheres& r, const SphereRenderOptions& o) {
  const int size = r.size;
  const double ulp = std::ldexp(1.0, -model.config().y_frac);
  EXPECT_EQ(r.ulp, ulp);
  ASSERT_EQ(r.stats.size(), mats.size());
  for (std::size_t row = 0; row < mats.size(); ++row) {
    const SphereMaterial& m = mats[row];
    const int rw = static_cast<int>(row);
    double max_e = 0, max_me = 0, sum = 0;
    std::size_t on = 0, lobe = 0;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        Vec3 N;
        if (!normal_at(i, j, size, N)) continue;
        ++on;
        const double x = angle_between(N, r.half);
        const double fb = blinn(x, m.n), fm = f_mod(x, m.n, m.k);
        const double y = model.y_value(model.eval(model.quantize(N, r.half), m.index).y);
        const double e = std::abs(y - fm) / ulp, me = std::abs(fm - fb) / ulp;
        max_e = std::max(max_e, e);
        max_me = std::max(max_me, me);
        if (fm > 0 || y > 0) ++lobe, sum += e;
        ASSERT_EQ(r.pixel(rw, kPanelBlinn, i, j), grey(fb)) << m.name << " " << i << "," << j;
        ASSERT_EQ(r.pixel(rw, kPanelFMod, i, j), grey(fm)) << m.name << " " << i << "," << j;
        ASSERT_EQ(r.pixel(rw, kPanelFixed, i, j), grey(y)) << m.name << " " << i << "," << j;
        ASSERT_EQ(r.pixel(rw, kPanelFixedErr, i, j), heat_colour(e, o.fixed_ulp_max))
            << m.name << " " << i << "," << j;
        ASSERT_EQ(r.pixel(rw, kPanelModelErr, i, j), heat_colour(me, o.model_ulp_max))
            << m.name << " " << i << "," << j;
      }
    const SphereStats& s = r.stats[row];
    EXPECT_EQ(s.name, m.name);
    EXPECT_EQ(s.sphere_pixels, on);
    EXPECT_EQ(s.lobe_pixels, lobe);
    EXPECT_GT(s.lobe_pixels, 0u) << m.name;
    EXPECT_EQ(s.fixed_max_ulp, max_e);
    EXPECT_DOUBLE_EQ(s.fixed_mean_ulp, sum / static_cast<double>(lobe));
    EXPECT_EQ(s.model_max_ulp, max_me);
  }
}

TEST_F(SphereRender, PanelsFitTheImageWithoutOverlap) {
  const RenderedSpheres& r = *pic_;
  EXPECT_EQ(r.size, kSize);
  for (int p = 0; p + 1 < kSpherePanels; ++p) EXPECT_GT(r.panel_x(p + 1), r.panel_x(p) + kSize);
  for (int row = 0; row + 1 < rows(); ++row) EXPECT_GT(r.panel_y(row + 1), r.panel_y(row) + kSize);
  EXPECT_GT(r.panel_x(0), 0);
  EXPECT_GT(r.panel_y(0), 0);
  EXPECT_LT(r.panel_x(kSpherePanels - 1) + kSize, r.image.width());
  EXPECT_LT(r.panel_y(rows() - 1) + kSize, r.image.height());
}

TEST(SphereRenderPlain, DimensionsWithoutLabels) {
  UnitModel model(default_config());  // materials (20,1) (100,2) (1000,3) (10000,5)
  std::vector<SphereMaterial> mats;
  for (std::uint32_t i = 0; i < model.materials().size(); ++i)
    mats.push_back({std::to_string(i), model.materials()[i].n, model.materials()[i].k, i});
  for (int size : {8, 64, 100}) {
    SphereRenderOptions o;
    o.size = size;
    o.labels = false;
    const RenderedSpheres r = render_spheres(model, mats, o);
    const int pad = std::max(6, size / 24);
    EXPECT_EQ(r.image.width(), 5 * size + 6 * pad) << size;
    EXPECT_EQ(r.image.height(), 4 * (size + pad) + pad) << size;
    EXPECT_EQ(r.panel_x(0), pad);
    EXPECT_EQ(r.panel_y(3), pad + 3 * (size + pad));
    // Nothing but canvas outside the panels: the gaps and the border.
    for (int y = 0; y < r.image.height(); ++y) {
      EXPECT_EQ(r.image.at(0, y), kCanvas);
      EXPECT_EQ(r.image.at(r.panel_x(1) - 1, y), kCanvas);
    }
    for (int x = 0; x < r.image.width(); ++x) EXPECT_EQ(r.image.at(x, r.panel_y(1) - 1), kCanvas);
    // Even an 8-pixel sphere has its white peak.
    EXPECT_EQ(r.pixel(0, kPanelFixed, r.highlight_i, r.highlight_j), kWhite);
  }
}

TEST_F(SphereRender, BackgroundOffTheSphere) {
  const RenderedSpheres& r = *pic_;
  std::size_t off = 0;
  for (int row = 0; row < rows(); ++row)
    for (int p = 0; p < kSpherePanels; ++p) {
      for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
          Vec3 N;
          if (normal_at(i, j, kSize, N)) continue;
          ++off;
          ASSERT_EQ(r.pixel(row, p, i, j), kPanelBackground)
              << row << " " << p << " " << i << "," << j;
        }
      EXPECT_EQ(r.pixel(row, p, 0, 0), kPanelBackground);
      EXPECT_EQ(r.pixel(row, p, kSize - 1, kSize - 1), kPanelBackground);
    }
  // A disk in a square leaves 1 - pi/4 of it: 21.5 %.
  EXPECT_NEAR(static_cast<double>(off) / (rows() * kSpherePanels * kSize * kSize), 1 - M_PI / 4,
              0.01);
  // The canvas around the panels is darker than the panel background.
  EXPECT_EQ(r.image.at(0, r.image.height() / 2), kCanvas);
}

TEST_F(SphereRender, HighlightPixelIsWhiteAndErrorFree) {
  const RenderedSpheres& r = *pic_;
  // H is the normal of the highlight pixel, and the light moved by less than
  // a pixel's worth from the requested one.
  Vec3 N;
  ASSERT_TRUE(normal_at(r.highlight_i, r.highlight_j, kSize, N));
  EXPECT_EQ(N.x, r.half.x);
  EXPECT_EQ(N.y, r.half.y);
  EXPECT_EQ(N.z, r.half.z);
  const Vec3 L0 = SphereRenderOptions{}.light;
  EXPECT_LT(angle_between(r.light, L0), 4.0 / kSize);
  EXPECT_NEAR(norm(r.light), 1, 1e-12);
  for (int row = 0; row < rows(); ++row) {
    for (int p : {kPanelBlinn, kPanelFMod, kPanelFixed})
      EXPECT_EQ(r.pixel(row, p, r.highlight_i, r.highlight_j), kWhite) << row << " " << p;
    for (int p : {kPanelFixedErr, kPanelModelErr})
      EXPECT_EQ(r.pixel(row, p, r.highlight_i, r.highlight_j), kBlack) << row << " " << p;
    // It is a strict peak: its neighbours are darker in the double lobes (one
    // pixel is x ~ 2/96 rad: cos^n = 1 - 2.2e-4 n, a grey below 255 from n ~ 50).
    if (mats_[static_cast<std::size_t>(row)].n < 50) continue;
    for (int p : {kPanelBlinn, kPanelFMod})
      for (int d : {-1, 1}) {
        EXPECT_LT(r.pixel(row, p, r.highlight_i + d, r.highlight_j).r, 255);
        EXPECT_LT(r.pixel(row, p, r.highlight_i, r.highlight_j + d).r, 255);
      }
  }
}

TEST_F(SphereRender, BlinnFallsOffAwayFromTheHighlight) {
  const RenderedSpheres& r = *pic_;
  for (int row = 0; row < rows(); ++row) {
    int last = 256;
    for (int i = r.highlight_i; i < kSize; ++i) {
      Vec3 N;
      if (!normal_at(i, r.highlight_j, kSize, N)) break;
      const int g = r.pixel(row, kPanelBlinn, i, r.highlight_j).r;
      EXPECT_LE(g, last) << row << " " << i;
      last = g;
    }
    EXPECT_EQ(last, 0) << "the lobe does not reach the rim";
  }
}

TEST_F(SphereRender, EveryPixelMatchesTheDocumentedGeometry) {
  SphereRenderOptions o;
  o.size = kSize;
  expect_pixels_match(*model_, mats_, *pic_, o);
  // The 24-bit default unit: within its documented e2e bound (unit_config.hpp:
  // 0.51 .. 1.32 ulp over n in [2, 1e4]).
  for (const SphereStats& st : pic_->stats) EXPECT_LE(st.fixed_max_ulp, 1.5) << st.name;
}

// The built-in scene's plan (default PlanOptions, as `lobefx plan` derives it;
// ~2 s, so one test does all that needs it), rendered at 128 pixels.
//
// The unit's end-to-end error on the picture's pixels: the plan promises
// (test_plan, expect_meets_target) e2e <= 2 x the scene's accuracy_ulps (1)
// when it picks the input width itself (21 bits here), and its own random
// samples reached 1.30 (lacquer) and 0.98 (satin) ulp. Measured on the
// picture at size 128: lacquer max 0.69, mean 0.25 ulp; satin max 0.79,
// mean 0.26 (size 256: 0.86 / 0.26 and 0.77 / 0.27). The bound asserted is
// the plan's promise. A correctly rounded unit shows a mean near 0.25; a mean
// above 0.5 would mean a bias, not noise.
TEST(SphereRenderPlan, BuiltInSceneUnitError) {
  const Plan plan = derive_plan(default_scene());
  const UnitModel model(plan.cfg);
  const std::vector<SphereMaterial> mats = sphere_materials(plan);
  ASSERT_EQ(mats.size(), 2u);
  EXPECT_EQ(mats[0].name, "lacquer");
  EXPECT_EQ(mats[1].name, "satin");
  for (std::size_t i = 0; i < mats.size(); ++i) {
    EXPECT_EQ(mats[i].index, i);
    EXPECT_EQ(mats[i].n, plan.cfg.materials[i].n);
    EXPECT_EQ(mats[i].k, plan.cfg.materials[i].k);
  }
  SphereRenderOptions o;
  o.size = 128;
  const RenderedSpheres r = render_spheres(model, mats, o);
  expect_pixels_match(model, mats, r, o);
  for (int row = 0; row < 2; ++row)
    EXPECT_EQ(r.pixel(row, kPanelFixed, r.highlight_i, r.highlight_j), kWhite);

  const double tol = 2 * plan.scene.accuracy_ulps;
  for (const SphereStats& st : r.stats) {
    std::printf("%-8s n = %g, k = %d: unit vs F_mod max %.4f ulp (at x = %.4f), mean %.4f ulp "
                "over %zu lobe pixels; F_mod vs Blinn max %.1f ulp\n",
                st.name.c_str(), st.n, st.k, st.fixed_max_ulp, st.fixed_max_x, st.fixed_mean_ulp,
                st.lobe_pixels, st.model_max_ulp);
    EXPECT_LE(st.fixed_max_ulp, tol) << st.name;
    EXPECT_GT(st.fixed_max_ulp, 0.25) << st.name << ": suspiciously exact";
    EXPECT_LE(st.fixed_mean_ulp, 0.5) << st.name;
    EXPECT_GT(st.lobe_pixels, 100u) << st.name;
    // The model error dwarfs the arithmetic: F_mod against Blinn is thousands
    // of ulps off outside the epicenter zone.
    EXPECT_GT(st.model_max_ulp, 1000) << st.name;
  }
}

TEST_F(SphereRender, Deterministic) {
  SphereRenderOptions o;
  o.size = kSize;
  const RenderedSpheres again = render_spheres(*model_, mats_, o);
  EXPECT_TRUE(again.image == pic_->image);
  EXPECT_EQ(again.stats[0].fixed_max_ulp, pic_->stats[0].fixed_max_ulp);
}

TEST_F(SphereRender, PngReadsBackPixelForPixel) {
  const std::string path =
      (std::filesystem::path(::testing::TempDir()) / "lobefx_sphere_render.png").string();
  std::filesystem::remove(path);
  write_png(path, pic_->image);
  ASSERT_TRUE(std::filesystem::exists(path));

  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&img, path.c_str()), 0) << img.message;
  EXPECT_EQ(img.width, static_cast<png_uint_32>(pic_->image.width()));
  EXPECT_EQ(img.height, static_cast<png_uint_32>(pic_->image.height()));
  EXPECT_EQ(img.format, static_cast<png_uint_32>(PNG_FORMAT_RGB));  // no alpha written
  img.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> buf(PNG_IMAGE_SIZE(img));
  ASSERT_NE(png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr), 0) << img.message;
  png_image_free(&img);
  ASSERT_EQ(buf.size(), static_cast<std::size_t>(pic_->image.width()) * pic_->image.height() * 3);
  EXPECT_TRUE(std::equal(buf.begin(), buf.end(), pic_->image.data()));
  std::filesystem::remove(path);
}

TEST(SphereRenderPng, UnwritablePathNamesIt) {
  const RgbImage im(4, 3, {1, 2, 3});
  const std::string missing = "/nonexistent-lobefx-dir/sub/picture.png";
  try {
    write_png(missing, im);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  // A directory is not a file either.
  const std::string dir = ::testing::TempDir();
  try {
    write_png(dir, im);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png("/tmp/x.png", RgbImage{}), std::invalid_argument);
}

TEST(SphereRenderImage, BoundsAndFill) {
  RgbImage im(5, 4, {9, 8, 7});
  EXPECT_EQ(im.at(4, 3), (Rgb{9, 8, 7}));
  EXPECT_THROW(im.at(5, 0), std::out_of_range);
  EXPECT_THROW(im.set(0, -1, {}), std::out_of_range);
  im.fill_rect(3, 2, 10, 10, {1, 1, 1});  // clipped
  EXPECT_EQ(im.at(4, 3), (Rgb{1, 1, 1}));
  EXPECT_EQ(im.at(2, 3), (Rgb{9, 8, 7}));
  EXPECT_THROW(RgbImage(0, 3), std::invalid_argument);
}

TEST(SphereRenderScale, ToneAndHeatEnds) {
  EXPECT_EQ(lobe_grey(0), 0);
  EXPECT_EQ(lobe_grey(1), 255);
  EXPECT_EQ(lobe_grey(0.5), 186);  // 255 * 0.5^(1/2.2) = 186.0
  EXPECT_EQ(lobe_grey(-1), 0);
  EXPECT_EQ(lobe_grey(2), 255);
  EXPECT_EQ(heat_colour(0, 4), (Rgb{0, 0, 0}));
  EXPECT_EQ(heat_colour(4, 4), (Rgb{255, 255, 255}));
  EXPECT_EQ(heat_colour(1e9, 4), (Rgb{255, 255, 255}));
  EXPECT_EQ(heat_colour(1, 3), (Rgb{255, 0, 0}));   // t = 1/2: red
  EXPECT_EQ(heat_colour(1, 15), (Rgb{0, 0, 255}));  // t = 1/4: blue
  EXPECT_EQ(heat_colour(7, 15), (Rgb{255, 255, 0}));  // t = 3/4: yellow
}

TEST_F(SphereRender, BadArgumentsAreRefused) {
  std::vector<SphereMaterial> wrong = mats_;
  wrong[1].n += 1;
  try {
    render_spheres(*model_, wrong, 16);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("medium"), std::string::npos) << e.what();
  }
  wrong = mats_;
  wrong[0].index = 7;
  EXPECT_THROW(render_spheres(*model_, wrong, 16), std::invalid_argument);
  EXPECT_THROW(render_spheres(*model_, {}, 16), std::invalid_argument);
  EXPECT_THROW(render_spheres(*model_, mats_, 4), std::invalid_argument);
  SphereRenderOptions o;
  o.size = 16;
  o.light = {0.3, 0.2, 0};  // grazing: the light is not in front
  EXPECT_THROW(render_spheres(*model_, mats_, o), std::invalid_argument);
  o.light = {0, 0, NAN};
  EXPECT_THROW(render_spheres(*model_, mats_, o), std::invalid_argument);
  o.light = {0, 0, 1};
  o.fixed_ulp_max = 0;
  EXPECT_THROW(render_spheres(*model_, mats_, o), std::invalid_argument);
}

}  // namespace
}  // namespace lobefx
