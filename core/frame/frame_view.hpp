#pragma once
// Where the frame looks from and what lights it: the asset's first camera,
// else a default framing of its bounding box; its punctual lights
// (KHR_lights_punctual), else the scene's [frame] lights placed as the
// sphere picture places its one (core/report/sphere_render.hpp).
//
// Default framing: the camera looks at the bounding box's centre from the
// direction turned 20 degrees about +Y from +Z (glTF's front) and raised 15
// degrees, +Y up, vertical field of view 45 degrees, at the least distance
// that has every corner of the box inside 95 % of the view.
// Default lights: directional, light i of L towards (0.35, 0.45, 1) in the
// camera's frame (x right, y up, z back towards the viewer), turned by
// 2 pi i / L about the view axis.
// The frame's aspect is width / height; a camera's vertical field of view
// (or an orthographic camera's height) is kept.
#include <string>
#include <vector>

#include "asset_load.hpp"
#include "vec3.hpp"

namespace lobefx {

struct FrameView {
  int width = 0, height = 0;
  Vec3 eye, forward, right, up;  // unit forward, right, up
  bool orthographic = false;
  double tan_half_y = 0;   // perspective
  double half_height = 0;  // orthographic
  std::string description;
  // The primary ray through the centre of pixel (px, py) (py = 0 the top row).
  void ray(int px, int py, Vec3& origin, Vec3& dir) const;
};

FrameView frame_view(const LoadedAsset& asset, int width, int height);

struct FrameLight {
  AssetLight::Kind kind = AssetLight::Kind::directional;
  Vec3 towards;   // directional: unit vector towards the light
  Vec3 position;  // point, spot
  Vec3 direction; // spot: where it shines
  double cos_outer = -1;
  std::string description;
  // Unit L at P; false where the light does not reach P (outside a spot's cone).
  bool at(const Vec3& P, Vec3& L) const;
};

// The asset's lights, else `count` default ones (scene [frame] lights).
std::vector<FrameLight> frame_lights(const LoadedAsset& asset, const FrameView& view, int count);

}  // namespace lobefx
