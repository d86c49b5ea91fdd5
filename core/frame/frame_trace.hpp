#pragma once
// The frame's primary rays through Embree 3: one ray per pixel centre,
// traced in packets of 16 (rtcIntersect16, a 4 x 4 tile of pixels), on the
// calling thread (the device is made with threads=1: the BVH build too).
// Embree traces in float: the rays' directions are FrameView's in float,
// unnormalised (a hit's barycentrics do not depend on the length).
#include <cstdint>
#include <memory>
#include <vector>

#include "asset_load.hpp"
#include "frame_view.hpp"

namespace lobefx {

inline constexpr std::uint32_t kNoHit = 0xffffffffu;

// What a pixel's ray hit: the mesh (kNoHit: nothing), the triangle and the
// barycentric u, v of the hit (the vertex weights are 1 - u - v, u, v).
struct FrameHit {
  std::uint32_t mesh = kNoHit, triangle = 0;
  float u = 0, v = 0;
};

class FrameTracer {
 public:
  // Builds the BVH of every mesh; std::runtime_error with Embree's message.
  explicit FrameTracer(const LoadedAsset& asset);
  ~FrameTracer();
  FrameTracer(const FrameTracer&) = delete;
  FrameTracer& operator=(const FrameTracer&) = delete;

  // Every pixel of the view, row-major from the top row: in packets of 16,
  // or one ray at a time (rtcIntersect1: the same hits, the packets' baseline).
  enum class Rays { packets16, single };
  std::vector<FrameHit> trace(const FrameView& view, Rays rays = Rays::packets16) const;

  struct Impl;  // Embree's device and scene (frame_trace.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lobefx
