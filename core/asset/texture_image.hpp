#pragma once
// A texture decoded (stb_image: PNG, JPEG, BMP, TGA ...; 16-bit PNG kept at
// 16 bits) for sampling one channel by UV: bilinear between texel centres,
// each axis wrapped as its sampler says. UV (0, 0) is the image's first row
// (glTF's convention, which Assimp keeps for the formats it flips).
#include <cstdint>
#include <string>
#include <vector>

#include "asset_load.hpp"

namespace lobefx {

class TextureImage {
 public:
  // A file, or the asset's embedded texture "*N". AssetError naming the
  // texture and stb_image's reason when it does not decode.
  static TextureImage load(const std::string& path, const LoadedAsset* asset);
  // Texels as stb_image gives them (channels 1..4, values 0..max).
  TextureImage(int width, int height, int channels, std::vector<std::uint16_t> texels, int max, std::string name);

  int width() const { return w_; }
  int height() const { return h_; }
  const std::string& name() const { return name_; }
  // Channel c (0 r, 1 g, 2 b, 3 a) of texel (x, y), in [0, 1]: grey images
  // give their grey for r, g and b; no alpha reads as 1.
  double texel(int x, int y, int c) const;
  double sample(double u, double v, int c, TextureWrap wu, TextureWrap wv) const;
  // The least and greatest value of channel c over every texel.
  std::pair<double, double> range(int c) const;

 private:
  int w_ = 0, h_ = 0, channels_ = 0, max_ = 255;
  std::vector<std::uint16_t> px_;
  std::string name_;
};

// 'r', 'g', 'b', 'a' as texel()'s channel index.
int channel_index(char c);

}  // namespace lobefx
