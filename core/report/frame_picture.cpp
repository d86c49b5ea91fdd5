#include "frame_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pixel_font.hpp"
#include "sphere_render.hpp"

namespace lobefx {

ImageDiff image_diff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("image_diff: pictures of different sizes");
  ImageDiff d;
  if (a.empty()) return d;
  double se = 0;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int e = std::abs(int{a[i]} - int{b[i]});
    d.max_lsb = std::max(d.max_lsb, e);
    differ += e != 0;
    se += double(e) * e;
  }
  d.pixels_differing_pct = 100.0 * static_cast<double>(differ) / static_cast<double>(a.size());
  if (se > 0) d.psnr_db = 10 * std::log10(255.0 * 255.0 / (se / static_cast<double>(a.size())));
  return d;
}

std::uint8_t srgb8(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(255 * s));
}

FramePicture frame_picture(const Frame& frame, const FrameValues& v, int y_frac, const std::string& lobe_title) {
  const int W = frame.width, H = frame.height;
  const std::size_t px = static_cast<std::size_t>(W) * H;
  const double lights = static_cast<double>(std::max<std::size_t>(1, frame.lights.size()));
  // Linear values of the three shadings.
  std::vector<double> blinn(px, 0), lobe(px, 0), unit(px, 0);
  for (std::size_t e = 0; e < frame.evals.size(); ++e) {
    const FrameEval& ev = frame.evals[e];
    const double w = ev.n_dot_l / lights;
    blinn[ev.pixel] += w * v.blinn[e];
    lobe[ev.pixel] += w * v.lobe[e];
    unit[ev.pixel] += w * std::ldexp(static_cast<double>(v.y[e]), -y_frac);
  }
  std::vector<std::uint8_t> gb, gl, gu;
  const Glyphs g{W >= 960 ? 2 : 1};
  const int pad = std::max(6, W / 96), title = g.line() + pad / 2;
  FramePicture out;
  out.image = RgbImage(2 * W + 3 * pad, 2 * (H + title) + 3 * pad, kCanvas);
  auto origin = [&](int panel, int& x0, int& y0) {
    x0 = pad + (panel % 2) * (W + pad);
    y0 = pad + title + (panel / 2) * (H + title + pad);
  };
  for (int panel = 0; panel < 4; ++panel) {
    int x0, y0;
    origin(panel, x0, y0);
    out.image.fill_rect(x0, y0, W, H, kFrameBackground);
  }
  for (std::size_t p = 0; p < px; ++p) {
    if (frame.diffuse[p] < 0) continue;
    const double base = kFrameDiffuse * frame.diffuse[p];
    const std::uint8_t b = srgb8(base + kFrameSpecular * blinn[p]), l = srgb8(base + kFrameSpecular * lobe[p]),
                       u = srgb8(base + kFrameSpecular * unit[p]);
    gb.push_back(b), gl.push_back(l), gu.push_back(u);
    const int x = static_cast<int>(p % W), y = static_cast<int>(p / W);
    const Rgb cols[4] = {{b, b, b}, {l, l, l}, {u, u, u}, heat_colour(std::abs(int{u} - int{b}), kFrameHeatMaxLsb)};
    for (int panel = 0; panel < 4; ++panel) {
      int x0, y0;
      origin(panel, x0, y0);
      out.image.set(x0 + x, y0 + y, cols[panel]);
    }
  }
  const std::string titles[4] = {"Blinn cos^n (double)", lobe_title, "fixed-point unit",
                                 "|unit - Blinn|, 8-bit LSB (log, white = " + std::to_string(kFrameHeatMaxLsb) + ")"};
  for (int panel = 0; panel < 4; ++panel) {
    int x0, y0;
    origin(panel, x0, y0);
    draw_text(out.image, x0, y0 - title + pad / 4, titles[panel], kTitle, g, x0, x0 + W);
  }
  out.pixels = gb.size();
  out.vs_blinn = image_diff(gu, gb);
  out.vs_lobe_double = image_diff(gu, gl);
  return out;
}

}  // namespace lobefx
