#include "texture_image.hpp"

#include <stb_image.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "domain.hpp"

namespace lobefx {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

// Texels from stb_image's decoder, 8 or 16 bits a channel.
TextureImage decode(const std::uint8_t* bytes, std::size_t size, const std::string& name) {
  if (size == 0 || size > static_cast<std::size_t>(INT32_MAX))
    throw AssetError(name, "texture does not decode (" + std::to_string(size) + " bytes)");
  const int len = static_cast<int>(size);
  int w = 0, h = 0, ch = 0;
  const bool wide = stbi_is_16_bit_from_memory(bytes, len);
  std::vector<std::uint16_t> px;
  if (wide) {
    std::unique_ptr<stbi_us, StbFree> d(stbi_load_16_from_memory(bytes, len, &w, &h, &ch, 0));
    if (!d) throw AssetError(name, std::string("texture does not decode: ") + stbi_failure_reason());
    px.assign(d.get(), d.get() + std::size_t(w) * h * ch);
  } else {
    std::unique_ptr<stbi_uc, StbFree> d(stbi_load_from_memory(bytes, len, &w, &h, &ch, 0));
    if (!d) throw AssetError(name, std::string("texture does not decode: ") + stbi_failure_reason());
    px.assign(d.get(), d.get() + std::size_t(w) * h * ch);
  }
  return TextureImage(w, h, ch, std::move(px), wide ? 65535 : 255, name);
}

// Where coordinate t (texel units, centres at i + 0.5) falls for a wrap mode:
// texel index i of n.
int wrapped(long long i, int n, TextureWrap w) {
  switch (w) {
    case TextureWrap::clamp: return static_cast<int>(std::clamp<long long>(i, 0, n - 1));
    case TextureWrap::mirror: {
      const long long p = 2LL * n;
      long long m = ((i % p) + p) % p;
      return static_cast<int>(m < n ? m : p - 1 - m);
    }
    case TextureWrap::repeat: break;
  }
  return static_cast<int>(((i % n) + n) % n);
}

}  // namespace

int channel_index(char c) {
  switch (c) {
    case 'r': return 0;
    case 'g': return 1;
    case 'b': return 2;
    case 'a': return 3;
  }
  throw DomainError("channel", std::string_view(&c, 1), "r, g, b or a");
}

TextureImage::TextureImage(int width, int height, int channels, std::vector<std::uint16_t> texels, int max,
                           std::string name)
    : w_(width), h_(height), channels_(channels), max_(max), px_(std::move(texels)), name_(std::move(name)) {
  if (w_ < 1 || h_ < 1 || channels_ < 1 || channels_ > 4 || px_.size() != std::size_t(w_) * h_ * channels_)
    throw AssetError(name_, "texture of " + std::to_string(w_) + " x " + std::to_string(h_) + " x " +
                                std::to_string(channels_) + " texels is empty or inconsistent");
}

TextureImage TextureImage::load(const std::string& path, const LoadedAsset* asset) {
  if (!path.empty() && path.front() == '*') {
    const std::string where = (asset ? asset->file : std::string("(no asset)")) + " texture " + path;
    std::size_t i = 0;
    try {
      i = std::stoul(path.substr(1));
    } catch (const std::exception&) {
      throw AssetError(where, "not an embedded texture index");
    }
    if (!asset || i >= asset->textures.size())
      throw AssetError(where, "no such embedded texture (the asset has " +
                                  std::to_string(asset ? asset->textures.size() : 0) + ")");
    const EmbeddedTexture& e = asset->textures[i];
    if (!e.bytes.empty()) return decode(e.bytes.data(), e.bytes.size(), where);
    std::vector<std::uint16_t> px(e.rgba.begin(), e.rgba.end());
    return TextureImage(e.width, e.height, 4, std::move(px), 255, where);
  }
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw AssetError(path, "texture cannot be opened");
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  for (std::size_t r; (r = std::fread(buf, 1, sizeof buf, f.get())) > 0;) bytes.insert(bytes.end(), buf, buf + r);
  return decode(bytes.data(), bytes.size(), path);
}

double TextureImage::texel(int x, int y, int c) const {
  const std::size_t at = (std::size_t(y) * w_ + x) * channels_;
  int k = c;
  if (channels_ <= 2) {  // grey (and alpha)
    if (c == 3) {
      if (channels_ == 1) return 1;
      k = 1;
    } else {
      k = 0;
    }
  } else if (c == 3 && channels_ == 3) {
    return 1;
  }
  return static_cast<double>(px_[at + k]) / max_;
}

// u reduced to one period of its wrap (any finite u: no overflow below).
static double reduced(double u, TextureWrap w) {
  switch (w) {
    case TextureWrap::clamp: return std::clamp(u, -1.0, 2.0);
    case TextureWrap::mirror: return u - 2 * std::floor(u / 2);
    case TextureWrap::repeat: break;
  }
  return u - std::floor(u);
}

double TextureImage::sample(double u, double v, int c, TextureWrap wu, TextureWrap wv) const {
  const double x = reduced(u, wu) * w_ - 0.5, y = reduced(v, wv) * h_ - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  const long long x0 = static_cast<long long>(fx), y0 = static_cast<long long>(fy);
  const int xa = wrapped(x0, w_, wu), xb = wrapped(x0 + 1, w_, wu);
  const int ya = wrapped(y0, h_, wv), yb = wrapped(y0 + 1, h_, wv);
  const double top = (1 - ax) * texel(xa, ya, c) + ax * texel(xb, ya, c);
  const double bot = (1 - ax) * texel(xa, yb, c) + ax * texel(xb, yb, c);
  return (1 - ay) * top + ay * bot;
}

std::pair<double, double> TextureImage::range(int c) const {
  double lo = 1, hi = 0;
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const double t = texel(x, y, c);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
  return {lo, hi};
}

}  // namespace lobefx
