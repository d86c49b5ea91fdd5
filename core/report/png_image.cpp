#include "png_image.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "output_file.hpp"

namespace lobefx {

RgbImage::RgbImage(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("RgbImage: size " + std::to_string(width) + " x " +
                                std::to_string(height) + ", both must be >= 1");
  px_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < px_.size(); i += 3) {
    px_[i] = fill.r;
    px_[i + 1] = fill.g;
    px_[i + 2] = fill.b;
  }
}

Rgb RgbImage::at(int x, int y) const {
  if (!contains(x, y))
    throw std::out_of_range("RgbImage::at(" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width_) + " x " +
                            std::to_string(height_));
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) * 3;
  return {px_[i], px_[i + 1], px_[i + 2]};
}

void RgbImage::set(int x, int y, Rgb c) {
  if (!contains(x, y))
    throw std::out_of_range("RgbImage::set(" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width_) + " x " +
                            std::to_string(height_));
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) * 3;
  px_[i] = c.r;
  px_[i + 1] = c.g;
  px_[i + 2] = c.b;
}

void RgbImage::fill_rect(int x0, int y0, int w, int h, Rgb c) {
  const int xa = std::max(0, x0), ya = std::max(0, y0);
  const int xb = std::min(width_, x0 + std::max(0, w)), yb = std::min(height_, y0 + std::max(0, h));
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) set(x, y, c);
}

void write_png(const std::string& path, const RgbImage& image) {
  if (image.width() < 1 || image.height() < 1)
    throw std::invalid_argument("write_png: \"" + path + "\": empty image");
  // The simplified API (libpng >= 1.6) handles libpng's longjmp internally and
  // reports failure by its return value and image.message.
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width());
  img.height = static_cast<png_uint_32>(image.height());
  img.format = PNG_FORMAT_RGB;
  // Encoded in memory (first its size), then written as every file is (output_file.hpp).
  png_alloc_size_t size = 0;
  std::vector<unsigned char> bytes;
  int ok = png_image_write_to_memory(&img, nullptr, &size, /*convert_to_8bit=*/0, image.data(),
                                     /*row_stride=*/0, /*colormap=*/nullptr);
  if (ok) {
    bytes.resize(size);
    ok = png_image_write_to_memory(&img, bytes.data(), &size, 0, image.data(), 0, nullptr);
  }
  const std::string why = img.message[0] ? img.message : "unknown libpng error";
  png_image_free(&img);
  if (!ok) throw std::runtime_error("write_png: cannot encode \"" + path + "\": " + why);
  write_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), size));
}

}  // namespace lobefx
