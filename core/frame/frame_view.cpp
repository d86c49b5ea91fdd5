#include "frame_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "domain.hpp"

namespace lobefx {
namespace {

Vec3 unit(const Vec3& v) { return (1 / norm(v)) * v; }

std::string vec_text(const Vec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.4g, %.4g, %.4g)", v.x, v.y, v.z);
  return b;
}

// right and up from forward and a wished-for up (any other axis where they are parallel).
void basis(FrameView& v, Vec3 up_hint) {
  Vec3 r = cross(v.forward, up_hint);
  if (norm(r) < 1e-9) r = cross(v.forward, Vec3{1, 0, 0});
  if (norm(r) < 1e-9) r = cross(v.forward, Vec3{0, 0, 1});
  v.right = unit(r);
  v.up = unit(cross(v.right, v.forward));
}

}  // namespace

void FrameView::ray(int px, int py, Vec3& origin, Vec3& dir) const {
  const double aspect = static_cast<double>(width) / height;
  const double sx = (2 * (px + 0.5) / width - 1) * aspect;
  const double sy = 1 - 2 * (py + 0.5) / height;
  if (orthographic) {
    origin = eye + (half_height * sx) * right + (half_height * sy) * up;
    dir = forward;
  } else {
    origin = eye;
    dir = unit(forward + (tan_half_y * sx) * right + (tan_half_y * sy) * up);
  }
}

FrameView frame_view(const LoadedAsset& asset, int width, int height) {
  FrameView v;
  v.width = width;
  v.height = height;
  char b[256];
  if (!asset.cameras.empty()) {
    const AssetCamera& c = asset.cameras.front();
    v.eye = c.position;
    v.forward = unit(c.forward);
    basis(v, c.up);
    v.orthographic = c.orthographic;
    v.tan_half_y = std::tan(c.yfov / 2);
    v.half_height = c.half_height;
    if (c.orthographic)
      std::snprintf(b, sizeof b, "the asset's camera '%s' (orthographic, half height %.4g)", echo(c.name).c_str(),
                    c.half_height);
    else
      std::snprintf(b, sizeof b, "the asset's camera '%s' (perspective, vertical field of view %.2f deg)",
                    echo(c.name).c_str(), c.yfov * 180 / M_PI);
    v.description = b + std::string(" at ") + vec_text(v.eye) + " looking along " + vec_text(v.forward);
    return v;
  }
  const Vec3 centre = 0.5 * (asset.lo + asset.hi);
  const double yaw = 20 * M_PI / 180, pitch = 15 * M_PI / 180, yfov = 45 * M_PI / 180;
  const Vec3 back{std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
  v.forward = -1 * back;
  basis(v, {0, 1, 0});
  v.tan_half_y = std::tan(yfov / 2);
  // The least distance from the centre at which every corner of the box is
  // inside the view, its field of view narrowed by 5 %.
  const double ty = v.tan_half_y / 1.05, tx = ty * width / height;
  double dist = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 P{c & 1 ? asset.hi.x : asset.lo.x, c & 2 ? asset.hi.y : asset.lo.y, c & 4 ? asset.hi.z : asset.lo.z};
    const Vec3 r = P - centre;
    const double z = dot(r, back);
    dist = std::max({dist, z + std::abs(dot(r, v.right)) / tx, z + std::abs(dot(r, v.up)) / ty, z + 1e-6});
  }
  dist = std::max(dist, 1e-6);
  v.eye = centre + dist * back;
  std::snprintf(b, sizeof b,
                "default framing (the asset has no camera): its bounding box's centre from 20 deg about +Y, 15 deg up, "
                "vertical field of view 45 deg, at %.4g (the box's corners inside 95 %% of the view)",
                dist);
  v.description = b;
  return v;
}

bool FrameLight::at(const Vec3& P, Vec3& L) const {
  if (kind == AssetLight::Kind::directional) {
    L = towards;
    return true;
  }
  const Vec3 d = position - P;
  const double l = norm(d);
  if (!(l > 0)) return false;
  L = (1 / l) * d;
  return kind == AssetLight::Kind::point || dot(-1 * L, direction) >= cos_outer;
}

std::vector<FrameLight> frame_lights(const LoadedAsset& asset, const FrameView& view, int count) {
  std::vector<FrameLight> out;
  for (const AssetLight& a : asset.lights) {
    FrameLight l;
    l.kind = a.kind;
    l.position = a.position;
    l.direction = a.direction;
    l.towards = -1 * a.direction;
    l.cos_outer = std::cos(a.outer_cone);
    const char* kind = a.kind == AssetLight::Kind::directional ? "directional" : a.kind == AssetLight::Kind::point ? "point" : "spot";
    l.description = std::string("the asset's ") + kind + " light '" + echo(a.name) + "' " +
                    (a.kind == AssetLight::Kind::directional ? "towards " + vec_text(l.towards)
                                                             : "at " + vec_text(a.position));
    out.push_back(l);
  }
  if (!out.empty()) return out;
  const Vec3 back = -1 * view.forward;
  for (int i = 0; i < count; ++i) {
    const double t = 2 * M_PI * i / count;
    const double x = 0.35 * std::cos(t) - 0.45 * std::sin(t), y = 0.35 * std::sin(t) + 0.45 * std::cos(t);
    FrameLight l;
    l.towards = unit(x * view.right + y * view.up + 1.0 * back);
    l.description = "default directional light " + std::to_string(i + 1) + " of " + std::to_string(count) +
                    " towards " + vec_text(l.towards);
    out.push_back(l);
  }
  return out;
}

}  // namespace lobefx
