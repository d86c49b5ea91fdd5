#pragma once
// An 8-bit RGB image and a PNG writer (libpng's simplified API).
#include <cstdint>
#include <string>
#include <vector>

namespace lobefx {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend constexpr bool operator==(const Rgb&, const Rgb&) = default;
};

// Row-major, top row first, 3 bytes per pixel (R, G, B), no row padding.
class RgbImage {
 public:
  RgbImage() = default;
  // width, height >= 1 (std::invalid_argument otherwise), every pixel `fill`.
  RgbImage(int width, int height, Rgb fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Bounds-checked (std::out_of_range).
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
  // The part of the rectangle that lies inside the image; the rest is ignored.
  void fill_rect(int x0, int y0, int w, int h, Rgb c);
  const std::uint8_t* data() const { return px_.data(); }
  friend bool operator==(const RgbImage&, const RgbImage&) = default;

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> px_;
};

// Writes an 8-bit RGB PNG (no alpha, no gamma chunk). Throws std::runtime_error
// whose message names the path and the reason when the file cannot be
// created or written (OutputError: a partly written file is removed), and
// std::invalid_argument for an empty image.
void write_png(const std::string& path, const RgbImage& image);

}  // namespace lobefx
