#pragma once
// A picture of the unit at work (a report of the main job): a sphere lit by one light,
// rendered with Blinn, double F_mod and the fixed-point unit for each of a
// scene's materials, with the errors as heat maps.
//
// ================================ THE PICTURE ================================
// One row per material, five square panels of `size` x `size` pixels per row:
//   0  Blinn cos(x)^n                       (double)
//   1  F_mod(x), a = 0.95                   (double, models.hpp)
//   2  the fixed-point unit's lobe y        (UnitModel::eval, y_value(y))
//   3  |y - F_mod(x)|, in output ulps (2^-y_frac): the end-to-end error of the
//      unit (DESIGN.md section 4, kind 3): quantized inputs and fixed-point
//      arithmetic against F_mod of the exact angle
//   4  |F_mod(x) - Blinn(x)|, ABSOLUTE, in the same output ulps: the model
//      error (kind 1), absolute rather than the paper's relative delta so that
//      the dark rim, where both lobes vanish, does not light up
// x is the angle between the pixel's normal N and the half-vector H
// (angle_between, double). All three lobes are un-normalised (no coef), in
// [0, 1].
//
// Geometry: orthographic view V = (0, 0, 1) onto the unit sphere. Pixel (i, j)
// of a panel (i to the right, j down, 0..size-1) has its centre at
//   u = (2i + 1 - size) / size,  v = (size - 2j - 1) / size;
// it is on the sphere when u^2 + v^2 < 1, with N = (u, v, sqrt(1 - u^2 - v^2)).
// One directional light L (default normalised (0.35, 0.45, 1); L.z > 0 is
// required); H = (L + V) / |L + V|, then SNAPPED to the N of the pixel whose
// centre is nearest H's projection, so that exactly one pixel sees x = 0 (the
// peak, 1.0 in every lobe): the light moves by at most half a pixel. The light
// actually used is reported (RenderedSpheres::light, L = 2 (H.V) H - V).
//
// Tone curve of the lobe panels: grey = round(255 * y^(1/2.2)) (gamma 2.2), the
// same for all three, so equal values give equal greys; 1.0 is white.
//
// Colour scale of the heat maps (both panels 3 and 4): an error e (in ulps)
// maps to t = log2(1 + e) / log2(1 + e_max), clamped to [0, 1], and t to a
// ramp black (t = 0) -> blue (1/4) -> red (1/2) -> yellow (3/4) -> white (1),
// linear in RGB between those stops. e = 0 is pure black, e >= e_max white.
//   panel 3: e_max = SphereRenderOptions::fixed_ulp_max, default 4 ulps:
//            0.5 ulp (the final rounding's own error) is at t = 0.25, pure
//            blue; 1 ulp at t = 0.43, violet; 2 ulps at t = 0.68, orange;
//            4 ulps and more white.
//   panel 4: e_max = SphereRenderOptions::model_ulp_max, default 16384 ulps
//            (2^14 ulps = 1/4 of full scale at y_frac = 16): 16 ulps at
//            t = 0.29, 256 at 0.57, 4096 at 0.86.
// With labels on, a bar under each heat-map column shows its scale, with ticks
// at 0, 1, r, r^2, ... (r = 2^s, the smallest giving at most 6 ticks) and e_max.
//
// Layout: panels `gap` = pad = max(6, size / 24) pixels apart, pad around.
// Without labels the image is (5 size + 6 pad) x (M (size + pad) + pad) for M
// materials; labels add a title line, a line above each row and the colour
// bars below. RenderedSpheres::panel_x / panel_y locate the panels.
//
// Pixels off the sphere are dark grey (kPanelBackground) in every panel; the
// canvas around the panels is darker (kCanvas). Labels (on by default) are a
// built-in 5x7 pixel font: column titles, a line per material with its name,
// n, k and the measured errors, and the two colour bars.
//
// Everything is deterministic: no randomness, no threads, fixed iteration order.
// ============================================================================
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "png_image.hpp"
#include "unit_model.hpp"
#include "vec3.hpp"

namespace lobefx {

struct Plan;

// One material to render: its name, the double models' n and k, and its index
// in the UnitModel's material table (whose n and k must be the same).
struct SphereMaterial {
  std::string name;
  double n = 0;
  int k = 1;
  std::uint32_t index = 0;
  double scale = 0.95;  // the a of its lobe F(a): the "F_mod" panel shows F(a)
};

// The scene's materials in plan order, index i = plan.cfg.materials[i]: use
// with UnitModel(plan.cfg).
std::vector<SphereMaterial> sphere_materials(const Plan& plan);

struct SphereRenderOptions {
  int size = 256;                        // panel edge in pixels, 8..4096
  Vec3 light{0.35, 0.45, 1.0};           // towards the light, any length, z > 0
  double fixed_ulp_max = 4;              // top of panel 3's colour scale, ulps
  double model_ulp_max = 16384;          // top of panel 4's colour scale, ulps
  bool labels = true;                    // titles, per-material lines, colour bars
};

inline constexpr Rgb kCanvas{24, 24, 24};
inline constexpr Rgb kPanelBackground{64, 64, 64};
inline constexpr int kSpherePanels = 5;
enum SpherePanel : int { kPanelBlinn = 0, kPanelFMod, kPanelFixed, kPanelFixedErr, kPanelModelErr };

// Per material, over the pixels on the sphere.
struct SphereStats {
  std::string name;
  double n = 0;
  int k = 0;
  std::size_t sphere_pixels = 0;  // pixels on the sphere
  std::size_t lobe_pixels = 0;    // of those, where F_mod > 0 or y > 0
  double fixed_max_ulp = 0;       // max |y - F_mod(x)|, output ulps
  double fixed_mean_ulp = 0;      // its mean over the lobe pixels
  double fixed_max_x = 0;         // the angle x (radians) where the max is
  double model_max_ulp = 0;       // max |F_mod(x) - Blinn(x)|, output ulps
  double model_max_x = 0;         // the angle x where that max is
};

struct RenderedSpheres {
  RgbImage image;
  std::vector<SphereStats> stats;  // one per material, in order
  int size = 0;                    // panel edge
  int highlight_i = 0, highlight_j = 0;  // the pixel (within a panel) where N = H
  Vec3 half{};                     // H actually used (the N of that pixel)
  Vec3 light{};                    // L actually used: 2 (H.V) H - V, unit length
  double ulp = 0;                  // 2^-y_frac
  // Top-left corner, in the image, of panel p (SpherePanel) of material row `row`.
  int panel_x(int p) const { return x0_ + p * (size + gap_); }
  int panel_y(int row) const { return y0_ + row * row_pitch_; }
  // Colour of pixel (i, j) of a panel.
  Rgb pixel(int row, int p, int i, int j) const {
    return image.at(panel_x(p) + i, panel_y(row) + j);
  }
  // Whether pixel (i, j) of a panel is on the sphere (the geometry above).
  bool on_sphere(int i, int j) const {
    const double u = (2.0 * i + 1 - size) / size, v = (size - 2.0 * j - 1) / size;
    return u * u + v * v < 1;
  }

  // Layout, set by render_spheres.
  int x0_ = 0, y0_ = 0, gap_ = 0, row_pitch_ = 0;
};

// Renders the picture (see the top of this file). Throws std::invalid_argument
// for an empty material list, a size outside 8..4096, a light with z <= 0 or
// not finite, a non-positive colour scale, or a material whose index is not
// in the model or whose n or k differ from the model's material there (the
// message names the material).
RenderedSpheres render_spheres(const UnitModel& model, const std::vector<SphereMaterial>& mats,
                               const SphereRenderOptions& opt = {});
inline RenderedSpheres render_spheres(const UnitModel& model,
                                      const std::vector<SphereMaterial>& mats, int size) {
  SphereRenderOptions o;
  o.size = size;
  return render_spheres(model, mats, o);
}

// The shared tone curve of the lobe panels: round(255 * v^(1/2.2)), v clamped to [0, 1].
std::uint8_t lobe_grey(double v);
// The heat-map colour of an error e (>= 0) on a scale topped at e_max (see above).
Rgb heat_colour(double e, double e_max);

}  // namespace lobefx
