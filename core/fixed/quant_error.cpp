#include "quant_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models.hpp"
#include "normalisation.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

// splitmix64: tiny, fast, identical everywhere.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

Vec3 unit(const Vec3& v) { return (1 / norm(v)) * v; }

Vec3 random_unit(Rng& r) {
  const double z = 2 * r.uniform() - 1, phi = 2 * std::numbers::pi * r.uniform();
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// A unit vector at angle x from unit N, in a random direction.
Vec3 at_angle(const Vec3& N, double x, Rng& r) {
  Vec3 p;
  do {
    const Vec3 a = random_unit(r);
    p = a - dot(a, N) * N;
  } while (norm(p) < 1e-3);
  p = unit(p);
  return unit(std::cos(x) * N + std::sin(x) * p);
}

void note(Worst& w, double e, const VectorPair& v) {
  if (e > w.ulp) w = {e, v};
}

}  // namespace

std::vector<VectorPair> lobe_samples(double n, int k, std::size_t count, std::uint64_t seed, double a) {
  return samples_to(gran(n, k, a), count, seed);
}

double blinn_zero_angle(double n, int y_frac) { return std::acos(std::exp2(-(y_frac + 2) / n)); }

std::vector<VectorPair> blinn_samples(double n, int y_frac, std::size_t count, std::uint64_t seed) {
  return samples_to(blinn_zero_angle(n, y_frac), count, seed);
}

std::vector<VectorPair> samples_to(double g, std::size_t count, std::uint64_t seed) {
  Rng r{seed * 0x2545f4914f6cdd1dULL + 12345};
  std::vector<VectorPair> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 N = random_unit(r);
    double x;
    switch (i % 16) {
      case 0: x = 0; break;
      case 1:
      case 2: x = std::min(g * (1 + 1e-3 * (2 * r.uniform() - 1)), std::numbers::pi); break;
      case 3: x = std::numbers::pi / 2 + r.uniform() * std::numbers::pi / 2; break;
      case 4: {
        const int axis = static_cast<int>(r.next() % 3);
        const double sgn = (r.next() & 1) ? 1.0 : -1.0;
        N = {axis == 0 ? sgn : 0.0, axis == 1 ? sgn : 0.0, axis == 2 ? sgn : 0.0};
        x = std::min(1.05 * g * r.uniform(), std::numbers::pi);
        break;
      }
      default: x = std::min(1.05 * g * r.uniform(), std::numbers::pi);
    }
    const Vec3 H = x == 0 ? N : at_angle(N, x, r);
    out.push_back({N, H});
  }
  return out;
}

QuantStats analyse(const UnitConfig& cfg_in, double n, int k, std::size_t samples,
                   std::uint64_t seed, bool normalise, double a) {
  UnitConfig cfg = cfg_in;
  cfg.materials.clear();
  return analyse(UnitModel(cfg), n, k, samples, seed, normalise, a);
}

namespace {

// Running sums of squares beside the maxima in s.
struct Sums {
  double a = 0, d = 0, e = 0;
  std::size_t count = 0;
};

// One n: material mi of model (n_code its per-pixel n, ignored otherwise,
// a its scale) against the double references F(a) at n; accumulates into s.
void analyse_at(const UnitModel& model, std::uint32_t mi, double n, int k, double a, std::int64_t n_code,
                double c_exact, std::size_t samples, std::uint64_t seed, QuantStats& s, Sums& sum) {
  const UnitConfig& cfg = model.config();
  const double ulp = std::ldexp(1.0, -cfg.y_frac);
  const bool bl = cfg.cos_power();
  // A Blinn or lut unit's references are cos^n itself (its model error is 0).
  if (!bl) s.model_max_rel = std::max(s.model_max_rel, max_epicenter_delta(n, k, a).delta);
  auto lobe = [&](double x) { return bl ? blinn(x, n) : angle_based(x, n, k, a); };
  // Blinn's datapath reference: (1 - q/2)^n of the exact q, the cos of the
  // implied angle without the detour through it.
  auto datapath_ref = [&](const InputCodes& codes) {
    if (!bl) return lobe(model.implied_angle(codes));
    const double q = model.q_exact(codes);
    return q >= 2 ? 0.0 : std::exp(n * std::log1p(-std::max(q, 0.0) / 2));
  };
  for (const VectorPair& v : bl ? blinn_samples(n, cfg.y_frac, samples, seed) : lobe_samples(n, k, samples, seed, a)) {
    const InputCodes codes = model.quantize(v.N, v.H);
    const UnitOutput o = model.eval(codes, mi, n_code);
    const double y = model.y_value(o.y);
    const Vec3 Nq = model.component_values(codes, false), Hq = model.component_values(codes, true);
    const double ref_e2e = lobe(angle_between(v.N, v.H));
    const double ea = std::fabs(y - lobe(angle_between(Nq, Hq))) / ulp;
    const double ed = std::fabs(y - datapath_ref(codes)) / ulp;
    const double ee = std::fabs(y - ref_e2e) / ulp;
    sum.a += ea * ea, sum.d += ed * ed, sum.e += ee * ee;
    ++sum.count;
    s.arith_max_ulp = std::max(s.arith_max_ulp, ea);
    s.datapath_max_ulp = std::max(s.datapath_max_ulp, ed);
    s.e2e_max_ulp = std::max(s.e2e_max_ulp, ee);
    note(s.worst_arith, ea, v);
    note(s.worst_datapath, ed, v);
    note(s.worst_e2e, ee, v);
    if (cfg.normalise) {
      const double exact = c_exact * y, got = model.out_value(o.out);
      s.norm_max_rel = std::max(s.norm_max_rel, std::fabs(got - exact) / c_exact);
      if (y >= 1.0 / 256) s.norm_max_rel_y = std::max(s.norm_max_rel_y, std::fabs(got - exact) / exact);
    }
  }
}

void finish(QuantStats& s, const Sums& sum) {
  const double m = sum.count ? static_cast<double>(sum.count) : 1.0;
  s.arith_rms_ulp = std::sqrt(sum.a / m);
  s.datapath_rms_ulp = std::sqrt(sum.d / m);
  s.e2e_rms_ulp = std::sqrt(sum.e / m);
}

}  // namespace

QuantStats analyse(const UnitModel& base, double n, int k, std::size_t samples,
                   std::uint64_t seed, bool normalise, double a) {
  UnitModel model = base;
  const std::uint32_t mi = model.add_material(MaterialSpec{n, k, normalise, false, n, a});
  const double c_exact =
      model.config().normalise ? (normalise ? (model.config().cos_power() ? blinn_coef(n) : coef(n, k, a)) : 1.0) : 0;
  QuantStats s;
  s.n = n;
  s.k = k;
  s.samples = samples;
  Sums sum;
  analyse_at(model, mi, n, k, a, 0, c_exact, samples, seed, s, sum);
  finish(s, sum);
  return s;
}

QuantStats analyse(const UnitModel& base, const MaterialSpec& m, std::size_t samples,
                   std::uint64_t seed) {
  if (!m.per_pixel) return analyse(base, m.n, m.k, samples, seed, m.normalise, m.scale);
  UnitModel model = base;
  const std::uint32_t mi = model.add_material(m);
  QuantStats s;
  s.n = m.n;
  s.k = m.k;
  Sums sum;
  // The ends of the range and points between (geometric): the n codes the
  // unit receives, the references at the n those codes carry.
  for (int j = 0; j < kPerPixelPoints; ++j) {
    const double nj = m.n_lo * std::pow(m.n / m.n_lo, static_cast<double>(j) / (kPerPixelPoints - 1));
    const std::int64_t code = model.quantize_n(nj);
    const double nv = model.n_value(code);
    const double c_exact = model.config().normalise
                               ? (m.normalise ? (model.config().cos_power() ? blinn_coef(nv) : coef(nv, m.k, m.scale)) : 1.0)
                               : 0;
    analyse_at(model, mi, nv, m.k, m.scale, code, c_exact, samples, seed + static_cast<std::uint64_t>(j), s, sum);
  }
  s.samples = sum.count;
  finish(s, sum);
  return s;
}

std::vector<MaterialSpec> quant_grid() {
  std::vector<MaterialSpec> g;
  for (double n : {2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0,
                   10000.0})
    for (int k = 1; k <= 5; ++k)
      if (k < n && kModA * n >= k) g.push_back({n, k});
  return g;
}

std::vector<MaterialSpec> quant_grid(Lobe lobe) {
  std::vector<MaterialSpec> g = quant_grid();
  if (lobe != Lobe::fmod) std::erase_if(g, [](const MaterialSpec& m) { return m.k != 1; });
  return g;
}

}  // namespace lobefx
