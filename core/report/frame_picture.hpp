#pragma once
// The picture of an asset's frame (frame.png, a report of the main job):
// four panels of the frame's size, a title above each,
//   top left      the asset shaded with Blinn cos^n (double)
//   top right     with the unit's lobe in double (F(a) at the material's
//                 scale, or cos^n for a Blinn or lut unit)
//   bottom left   with the bit-accurate unit (its y)
//   bottom right  |unit - Blinn| of the two pictures' 8-bit values, a heat
//                 map (sphere_render.hpp heat_colour) topped at 64 LSB
// Shading, per pixel on the asset: c = 0.15 D + 0.85 S, D the mean over the
// lights of max(0, N.L) (a diffuse term, the same in every panel, that
// shows the shape), S the sum over the pixel's evaluations of lobe x N.L,
// divided by the number of lights; the lobes un-normalised, in [0, 1].
// One fixed exposure: c = 1 is white (a pixel with two lobes may pass it:
// clipped); 8-bit sRGB (IEC 61966-2-1) of min(c, 1). Pixels off the asset
// are kFrameBackground in every panel.
//
// The image figures compare the 8-bit values of two panels over the
// pixels on the asset: the largest difference in LSB, the percentage of
// pixels that differ at all, and the PSNR in dB (none when they are equal).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frame_build.hpp"
#include "frame_eval.hpp"
#include "png_image.hpp"

namespace lobefx {

struct ImageDiff {
  int max_lsb = 0;
  double pixels_differing_pct = 0;
  std::optional<double> psnr_db;  // none: the two are equal
};
// Two 8-bit grey pictures of equal length (std::invalid_argument otherwise).
ImageDiff image_diff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

// 8-bit sRGB of a linear value (clamped to [0, 1]).
std::uint8_t srgb8(double v);
inline constexpr double kFrameDiffuse = 0.15, kFrameSpecular = 0.85;
inline constexpr Rgb kFrameBackground{36, 40, 56};
inline constexpr int kFrameHeatMaxLsb = 64;

struct FramePicture {
  RgbImage image;
  ImageDiff vs_blinn, vs_lobe_double;  // the unit's panel against each
  std::size_t pixels = 0;              // on the asset
};

// lobe_title names the unit's lobe ("F(a) (double)", "cos^n (double)").
FramePicture frame_picture(const Frame& frame, const FrameValues& v, int y_frac, const std::string& lobe_title);

}  // namespace lobefx
