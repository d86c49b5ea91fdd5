#pragma once
// Scene files (TOML): what materials, frame and accuracy a scene needs, so that
// the unit can be built for it and nothing more. Parsing only checks and
// records; deriving a plan from a scene lives elsewhere.
//
//   [unit]   output_bits, accuracy_ulps, input_bits (optional), angle,
//            lobe ("fmod", the default, "blinn": exact cos^n, or "lut": cos^n
//            from a table per material; their materials give no k,
//            max_delta or scale, a lut's no per-pixel n),
//            clock_mhz (optional: pipeline the unit to it), target,
//            max_err_blinn (optional: the recommendation's budget)
//   [frame]  width, height, lights,
//            asset (optional: a 3D asset, relative to the scene file, whose
//            pixels are the frame's evaluations; core/frame)
//   [[material]] name, n (number, or { per_pixel = [lo, hi] }),
//                k (whole number, or "auto" with max_delta), normalise,
//                scale (a number, or "minimax" | "epicenter"),
//                texture, channel, texel, texel_factor, wrap (optional, with
//                a per-pixel n and [frame] asset: the texture the frame
//                samples n from; SceneTexture)
//
// Every key of [unit] and [frame] may be left out, the tables too: the
// default (Scene's initialisers below) is then taken and recorded in
// Scene::defaults, which `lobefx plan` prints.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "unit_kind.hpp"

namespace lobefx {

// A bad scene file: the message names the file, line, key, value and what is allowed.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, int line, const std::string& key, const std::string& value,
             const std::string& allowed);
  // A TOML syntax error: key() is "(syntax)".
  SceneError(const std::string& file, int line, const std::string& syntax);
  const std::string& key() const { return key_; }
  int line() const { return line_; }

 private:
  std::string key_;
  int line_;
};

// Where a per-pixel material's n comes from in an asset's frame: channel
// `channel` of the texture, t in [0, 1], sampled by the asset's UVs
// (bilinear, `wrap` per axis), mapped by `texel`:
//   "roughness"   r = factor t,      n = 2 / r^4 - 2  (glTF: alpha = r^2, n = 2 / alpha^2 - 2)
//   "glossiness"  r = 1 - factor t,  n = 2 / r^4 - 2
//   "ns"          n = factor t       (OBJ/MTL map_Ns times Ns)
// and clamped into the material's [n_lo, n]; a texel whose n falls below
// SceneLimits::kNMin has no lobe (no evaluation).
struct SceneTexture {
  std::string given;  // as the file wrote it: a path, or "*N" (the asset's embedded texture N)
  std::string path;   // resolved against the scene file's folder ("*N" as given)
  char channel = 'g';  // r, g, b or a
  std::string texel = "roughness";
  double factor = 1;
  std::string wrap_u = "repeat", wrap_v = "repeat";  // repeat | clamp | mirror
};

struct SceneMaterial {
  std::string name;
  double n = 0;           // fixed n; for per-pixel n, the upper end n_hi
  double n_lo = 0;        // lower end of n (== n when fixed)
  bool per_pixel = false; // n arrives with each pixel (gloss map) in [n_lo, n]
  int k = 0;              // 0 when k = "auto"
  double max_delta = 0;   // epicenter budget for k = "auto"
  bool normalise = true;
  // scale: the angle scale a of F(a), a number (the paper's 0.95 unless
  // given) or fitted by the plan: "minimax" (against Blinn over the whole
  // lobe) or "epicenter" (the paper's epicenter delta); scale_fit names the
  // fit ("" for a number).
  double scale = 0.95;
  std::string scale_fit;
  int line = 0;           // where the material starts in its file
  std::optional<SceneTexture> texture;  // per-pixel n from the frame's asset
};

struct Scene {
  std::string file = "<built-in>";
  int output_bits = 16;
  double accuracy_ulps = 1;
  std::optional<int> input_bits;
  std::string angle = "chord";
  Lobe lobe = Lobe::fmod;  // the unit's kind (unit_kind.hpp)
  // The clock the RTL is pipelined to (none: the natural depth) on the
  // target whose delay model the plan uses (core/rtl/timing_model.hpp).
  std::optional<double> clock_mhz;
  std::string target = "asic-osu018";
  bool target_given = false;  // named by the file or a flag (run then synthesises for it)
  int width = 1920, height = 1080, lights = 1;
  // [frame] asset: as written, and resolved against the scene file's folder
  // ("" none: the frame is the synthetic sphere's evaluations).
  std::string asset_given, asset;
  std::vector<SceneMaterial> materials;
  // [unit] max_err_blinn: the worst |unit - Blinn| over the materials a unit
  // may have, lobe units; the recommendation picks the cheapest unit within
  // it (none: it shows the front).
  std::optional<double> max_err_blinn;
  // The [unit] and [frame] keys the file left out, as "key = default".
  std::vector<std::string> defaults;
};

// Allowed ranges, shared by the parser, its messages and the tests.
struct SceneLimits {
  // The plan derives its widths from these (plan.cpp): below 8 output bits
  // some internal width falls under its format's minimum, and it searches
  // input_bits over exactly this range, so a scene inside them plans.
  static constexpr int kOutputBitsMin = 8, kOutputBitsMax = 24;
  static constexpr int kInputBitsMin = 8, kInputBitsMax = 30;
  static constexpr double kAccuracyMin = 0.5, kAccuracyMax = 1e6;
  // The least accuracy_ulps a unit of output_bits is planned for: the
  // output's rounding alone is 0.5 ulp (every output correctly rounded, which
  // no finite datapath guarantees), and the datapath (its cos and power chain
  // at most 30 fraction bits, at most 12 guard bits) carries
  // min(12, 30 - output_bits) bits below the output's ulp, whose roundings
  // through up to 15 products reach 2^5 of their last: 0.5 + 2^-7 up to 18
  // output bits, 1 at 24.
  static double accuracy_min(int output_bits) { return 0.5 + std::ldexp(1.0, std::max(output_bits, 18) - 25); }
  static constexpr double kMaxErrBlinnMin = 0, kMaxErrBlinnMax = 1;  // (0, 1], lobe units
  static constexpr int kFrameMax = 16384, kLightsMax = 64;
  static constexpr double kNMin = 1.5, kNMax = 1e6;  // n strictly above 1, as k < n needs
  static constexpr int kKMax = 15;  // UnitConfig::k_max limit
  static constexpr std::size_t kMaterialsMax = 256;
  static constexpr double kClockMhzMin = 1, kClockMhzMax = 2000;
  static constexpr double kTexelFactorMax = 1e6;  // (0, 1e6]
  static constexpr const char* kTargets[] = {"asic-osu018", "asic-osu035", "asic-osu050", "ice40-up5k"};
  // Material names: these characters, at most this many of them; not blank,
  // no space at either end.
  static constexpr std::size_t kNameMax = 64;
  static constexpr std::string_view kNamePunctuation = " _-.+()";
  // A scene file is read up to this size, not further (/dev/zero, a log).
  static constexpr std::size_t kFileBytesMax = std::size_t{16} << 20;  // 16 MiB
};

Scene parse_scene(std::string_view text, const std::string& file = "<string>");
Scene load_scene(const std::string& path);
// The built-in default scene, used when none is given (its TOML text too).
std::string_view default_scene_text();
Scene default_scene();

}  // namespace lobefx
