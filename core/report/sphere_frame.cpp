#include "sphere_frame.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lobefx {

SphereFrame::SphereFrame(const UnitModel& model, int width, int height, int lights)
    : model_(model), width_(width), height_(height), lights_(lights) {
  if (width < 1 || height < 1 || lights < 1)
    throw std::invalid_argument("sphere frame: " + std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(lights) + " lights: each must be at least 1");
  if (model.materials().empty()) throw std::invalid_argument("sphere frame: the unit has no materials");
  constexpr double kPi = 3.14159265358979323846;
  const Vec3 base{0.35, 0.45, 1.0}, V{0, 0, 1};
  for (int l = 0; l < lights; ++l) {
    const double a = 2 * kPi * l / lights, c = std::cos(a), s = std::sin(a);
    const Vec3 L{base.x * c - base.y * s, base.x * s + base.y * c, base.z};
    const Vec3 LV = (1 / norm(L)) * L + V;
    half_.push_back((1 / norm(LV)) * LV);
  }
}

std::uint64_t SphereFrame::evaluations() const {
  return static_cast<std::uint64_t>(width_) * static_cast<std::uint64_t>(height_) * static_cast<std::uint64_t>(lights_);
}

UnitInput SphereFrame::at(std::uint64_t e) const {
  if (e >= evaluations()) throw std::out_of_range("sphere frame: evaluation " + std::to_string(e) + " of " +
                                                  std::to_string(evaluations()));
  const std::uint64_t p = e / static_cast<std::uint64_t>(lights_);
  const int light = static_cast<int>(e % static_cast<std::uint64_t>(lights_));
  const int j = static_cast<int>(p / static_cast<std::uint64_t>(width_)), i = static_cast<int>(p % static_cast<std::uint64_t>(width_));
  const double S = std::min(width_, height_);
  const double u = (2.0 * i + 1 - width_) / S, v = (height_ - 2.0 * j - 1) / S, r2 = u * u + v * v;
  const Vec3 N = r2 < 1 ? Vec3{u, v, std::sqrt(1 - r2)} : Vec3{0, 0, 1};
  const std::size_t M = model_.materials().size();
  const std::size_t m = std::min(M - 1, static_cast<std::size_t>(i) * M / static_cast<std::size_t>(width_));
  const MaterialConsts& mc = model_.materials()[m];
  UnitInput x;
  x.in = model_.quantize(N, half_[static_cast<std::size_t>(light)]);
  x.material = static_cast<std::uint32_t>(m);
  if (mc.per_pixel)
    x.n = static_cast<std::uint32_t>(model_.quantize_n(mc.n_lo + (mc.n - mc.n_lo) * (j + 0.5) / height_));
  return x;
}

std::vector<UnitInput> frame_sample(const SphereFrame& frame, std::uint64_t count) {
  const std::uint64_t E = frame.evaluations();
  std::vector<UnitInput> out;
  if (count >= E) {
    out.reserve(E);
    for (std::uint64_t e = 0; e < E; ++e) out.push_back(frame.at(e));
    return out;
  }
  const std::uint64_t run = std::min(kFrameRun, count), runs = (count + run - 1) / run;
  out.reserve(count);
  for (std::uint64_t r = 0; r < runs; ++r) {
    const std::uint64_t start = runs > 1 ? r * (E - run) / (runs - 1) : (E - run) / 2;
    for (std::uint64_t k = 0; k < run && out.size() < count; ++k) out.push_back(frame.at(start + k));
  }
  return out;
}

}  // namespace lobefx
