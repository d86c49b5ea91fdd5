#pragma once
// The scene's frame as the unit sees it: every evaluation of a width x height
// frame with `lights` lights, in the order a renderer streams them, for the
// gate-level run's activity (lobefx synth --power: the energy of a frame).
//
// The picture: a unit sphere seen orthographically along V = (0, 0, 1),
// filling the frame's shorter side, in front of a wall facing the viewer
// (N = V off the sphere). Pixel (i, j) (i to the right, j down) has its
// centre at u = (2i + 1 - W) / S, v = (H - 2j - 1) / S with S = min(W, H);
// on the sphere when u^2 + v^2 < 1, N = (u, v, sqrt(1 - u^2 - v^2)). The
// materials split the frame into vertical bands of equal width (material m
// from column m W / M on), as render_spheres shows one a row. Light l of
// L is the picture's light (0.35, 0.45, 1) turned about V by 2 pi l / L; H is
// the half-vector of it and V, not snapped to a pixel. A per-pixel material's
// n runs from n_lo (top row) to n (bottom row), a gloss gradient.
//
// Order: rows top to bottom, pixels left to right, a pixel's lights one
// after the other (evaluation e: pixel e / L, light e % L).
#include <cstdint>
#include <vector>

#include "unit_io.hpp"
#include "unit_model.hpp"

namespace lobefx {

class SphereFrame {
 public:
  // std::invalid_argument for a frame or light count below 1.
  SphereFrame(const UnitModel& model, int width, int height, int lights);
  std::uint64_t evaluations() const;
  UnitInput at(std::uint64_t e) const;  // evaluation e (< evaluations())

 private:
  const UnitModel& model_;
  int width_, height_, lights_;
  std::vector<Vec3> half_;  // per light
};

// `count` evaluations of the frame, spread over it: runs of kFrameRun
// consecutive evaluations (neighbouring pixels, as the unit sees them) at
// evenly spaced starts; the whole frame in order when count >= evaluations.
inline constexpr std::uint64_t kFrameRun = 128;
std::vector<UnitInput> frame_sample(const SphereFrame& frame, std::uint64_t count);

}  // namespace lobefx
