#pragma once
// A 5x7 pixel font (two more rows for descenders) for the pictures' labels:
// ASCII 32..126, a character without a glyph drawn as '?'.
#include <string>

#include "png_image.hpp"

namespace lobefx {

inline constexpr Rgb kTitle{232, 232, 232};
inline constexpr Rgb kText{200, 200, 200};

struct Glyphs {
  int fs = 1;  // font scale: each font pixel is fs x fs
  int advance() const { return 6 * fs; }
  int line() const { return 11 * fs; }
};

// Draws `s` with its top-left at (x, y), clipped to columns [clip0, clip1).
void draw_text(RgbImage& img, int x, int y, const std::string& s, Rgb c, const Glyphs& g, int clip0, int clip1);
int text_width(const std::string& s, const Glyphs& g);

}  // namespace lobefx
