#pragma once
// A scene's frame from its asset ([frame] asset): one primary ray per pixel
// (frame_trace.hpp), and per pixel the asset hits and every light that
// reaches it with N.L > 0, one evaluation per lobe of the pixel's material:
// the shading normal N (the vertex normals interpolated; a face seen from
// behind the side its normals point to is shaded from the side it is
// seen, whatever its winding), V towards the eye, L, H = (L + V) / |L + V|, the scene
// material and its n (per pixel: sampled from the material's texture by the
// mesh's UVs, mapped by SceneTexture and clamped into [n_lo, n]).
//
// Pixels and lobes: an asset material's lobes are the names `lobefx import`
// gives them (material_map.hpp); the scene material of that name (the
// user's n, k, texture) is the lobe. A scene material no asset lobe is
// named as, and asset materials with no lobe in the scene, are reported.
#include <cstdint>
#include <string>
#include <vector>

#include "asset_load.hpp"
#include "frame_view.hpp"
#include "scene.hpp"
#include "vec3.hpp"

namespace lobefx {

// One evaluation of the frame.
struct FrameEval {
  Vec3 N, H;
  double n = 0;            // the material's n at this pixel
  float n_dot_l = 0;
  std::uint32_t pixel = 0; // y * width + x
  std::uint16_t material = 0;  // scene material index
  std::uint8_t light = 0;
};

struct FrameMaterialUse {
  std::string name;
  std::size_t pixels = 0, evaluations = 0;
  std::size_t texel_below_min = 0;  // per-pixel: pixels whose texel gives n < kNMin (no lobe)
  std::size_t clamped = 0;          // per-pixel: pixels whose n was clamped into [n_lo, n]
  bool in_asset = false;            // some asset material has this lobe
};

struct Frame {
  std::string asset;
  int width = 0, height = 0;
  std::string view;                   // how it is framed (FrameView::description)
  std::vector<std::string> lights;    // each light, as used
  std::vector<float> diffuse;         // per pixel: the mean over the lights of max(0, N.L); < 0 off the asset
  std::size_t pixels_hit = 0;
  std::vector<FrameEval> evals;       // by pixel, then light, then lobe
  std::vector<FrameMaterialUse> materials;  // scene order
  std::vector<std::string> warnings;
  double trace_seconds = 0;           // the primary rays alone
  std::size_t rays = 0;
};

// An asset's frame holds a record per pixel and per evaluation: bounded so
// that memory is (8K UHD fits; about 2.4 GB of evaluations at the most).
struct FrameLimits {
  static constexpr std::size_t kPixelsMax = std::size_t{1} << 25;
  static constexpr std::size_t kEvaluationsMax = std::size_t{1} << 25;
};

// AssetError for a texture that does not decode; std::invalid_argument for a
// scene without an asset; std::length_error naming the scene for a frame
// past FrameLimits.
Frame build_frame(const Scene& scene, const LoadedAsset& asset);

}  // namespace lobefx
