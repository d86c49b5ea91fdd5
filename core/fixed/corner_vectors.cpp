// The hand-picked corners of edge_vectors.hpp (geometry rather than the
// datapath's edges: x = 0, around the cutoff, the lobe, t <= 0, extreme
// codes), the material contexts, and both sets together.
#include <algorithm>
#include <cmath>

#include "edge_vectors.hpp"
#include "quant_error.hpp"

namespace lobefx {

namespace {

// The s-th of n axes spread over the sphere (a golden-angle spiral): the
// directions the corners turn H about, the same on every platform.
Vec3 spiral_axis(int s, int n) {
  const double z = 1 - 2 * (s + 0.5) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = 2.399963229728653 * s;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// H at angle x from N (unit), about an axis from a.
Vec3 rotate_towards(const Vec3& n, const Vec3& a, double x) {
  // p = a - (a.n) n, normalised: a unit vector perpendicular to n.
  const double d = a.x * n.x + a.y * n.y + a.z * n.z;
  Vec3 p{a.x - d * n.x, a.y - d * n.y, a.z - d * n.z};
  double l = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  if (l < 1e-9) {
    p = std::abs(n.x) < 0.9 ? Vec3{0, -n.z, n.y} : Vec3{-n.z, 0, n.x};
    l = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  }
  p = {p.x / l, p.y / l, p.z / l};
  const double c = std::cos(x), s = std::sin(x);
  return {c * n.x + s * p.x, c * n.y + s * p.y, c * n.z + s * p.z};
}

}  // namespace

std::vector<EdgeContext> edge_contexts(const UnitModel& m) {
  std::vector<EdgeContext> v;
  const auto top = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
  for (std::uint32_t mi = 0; mi < m.materials().size(); ++mi) {
    const MaterialConsts& mc = m.materials()[mi];
    if (!mc.per_pixel) {
      v.push_back({mi, 0});
      continue;
    }
    // Both ends of its n range, the n input's top code, and n = 0 (s2 = 0,
    // coef = the offset).
    std::vector<std::uint32_t> ns;
    for (double nv : {mc.n_lo, mc.n}) ns.push_back(static_cast<std::uint32_t>(m.quantize_n(nv)));
    ns.push_back(top);
    ns.push_back(0);
    for (std::size_t i = 0; i < ns.size(); ++i)
      if (std::find(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(i), ns[i]) == ns.begin() + static_cast<std::ptrdiff_t>(i))
        v.push_back({mi, ns[i]});
  }
  return v;
}

std::vector<EdgeVector> corner_vectors(const UnitModel& m) {
  std::vector<EdgeVector> out;
  const fx::Format f = m.config().input_fmt();
  const std::int64_t lo = f.min_raw(), hi = f.max_raw();
  int axis = 0;  // the next spiral axis
  auto next_axis = [&] { return spiral_axis(axis++ % 97, 97); };
  const Vec3 dirs[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {-1, 0, 0},
                       {0.6, 0.0, 0.8}, {0.48, 0.6, 0.64}, {-0.36, 0.48, -0.8}};
  // A Blinn (or lut) unit's lobe reaches to where cos^n falls to 2^-(y_frac + 2).
  const bool cos_n = m.config().cos_power();
  auto cut_angle = [&](double n, int k) {
    return cos_n ? blinn_zero_angle(std::max(n, 2.0), m.config().y_frac) : (M_PI / 2) / std::sqrt(0.95 * n / k);
  };
  for (const EdgeContext& cx : edge_contexts(m)) {
    const MaterialConsts& mc = m.materials()[cx.material];
    const double g = cut_angle(mc.per_pixel && cx.n > 0 ? m.n_value(cx.n) : mc.n, mc.k);
    auto add = [&](const InputCodes& c) {
      EdgeVector v;
      v.in = c, v.material = cx.material, v.n = cx.n;
      out.push_back(v);
    };
    auto add_angle = [&](const Vec3& n, const Vec3& a, double x) { add(m.quantize(n, rotate_towards(n, a, x))); };
    // x = 0: N = H, on and off the axes (the axis 1.0 saturates to 1 - ulp).
    for (const Vec3& d : dirs) add(m.quantize(d, d));
    add({0, 0, 0, 0, 0, 0});
    add({hi, hi, hi, hi, hi, hi});
    add({lo, lo, lo, lo, lo, lo});
    // Around the cutoff, finer and finer.
    for (const Vec3& d : dirs) {
      for (int s = -20; s <= 20; ++s) add_angle(d, next_axis(), g * (1 + s * 1e-3));
      for (double e : {1e-6, 1e-5, 1e-4}) {
        add_angle(d, dirs[2], g * (1 - e));
        add_angle(d, dirs[2], g * (1 + e));
      }
      // The lobe itself.
      for (int s = 1; s < 16; ++s) add_angle(d, next_axis(), g * s / 16.0);
      // t <= 0: N.H = 0 (and either side), opposite vectors.
      for (double x : {M_PI / 2 - 1e-3, M_PI / 2, M_PI / 2 + 1e-3, 2.0, M_PI - 1e-3, M_PI})
        add_angle(d, next_axis(), x);
    }
    // The largest |N-H|: extreme codes against each other.
    add({hi, hi, hi, lo, lo, lo});
    add({lo, lo, lo, hi, hi, hi});
    add({hi, 0, 0, lo, 0, 0});
    add({0, lo, 0, 0, hi, 0});
    // Every combination of {lo, 0, hi} in N against 0 / hi / lo in H.
    const std::int64_t e3[3] = {lo, 0, hi};
    for (int a = 0; a < 27; ++a)
      for (int h = 0; h < 3; ++h)
        add({e3[a % 3], e3[(a / 3) % 3], e3[a / 9], e3[h], e3[(h + 1) % 3], e3[(h + 2) % 3]});
    // One-code steps off x = 0 (the smallest nonzero q).
    for (std::int64_t d1 : {1, -1, 2}) {
      add({hi, 0, 0, hi - std::abs(d1), 0, 0});
      add({0, 0, hi, d1, 0, hi});
      add({0, 0, lo, 0, d1, lo});
    }
  }
  return out;
}

std::vector<EdgeVector> directed_edge_vectors(const UnitModel& m) {
  std::vector<EdgeVector> v = corner_vectors(m);
  const std::vector<EdgeVector> e = edge_vectors(m);
  v.insert(v.end(), e.begin(), e.end());
  return v;
}

}  // namespace lobefx
