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

void finish(QuantStats& s, const Sums& sum) {
  const double m = sum.count ? static_cast<double>(sum.count) : 1.0;
  s.arith_rms_ulp = std::sqrt(sum.a / m);
  s.datapath_rms_ulp = std::sqrt(sum.d / m);
  s.e2e_rms_ulp = std::sqrt(sum.e / m);
}

}  // namespace

// One n of the material: its samples and the references against F(a) at it
// (a Blinn or lut unit's: cos^n itself, the datapath one as (1 - q/2)^n of
// the exact q, the cos of the implied angle without the detour through it).
struct SampleSet::Point {
  std::int64_t n_code = 0;  // the per-pixel n input (0: a fixed n)
  double n = 0;             // the n the references are at (per pixel: n_code's value)
  double c_exact = 0;       // its exact coef (0: the unit has no normalise stage)
  double model_max_rel = 0;
  std::vector<VectorPair> pairs;
  std::vector<double> ref_e2e;            // at the exact vectors
  std::vector<InputCodes> codes;          // quantized as the unit receives them
  std::vector<double> ref_arith, ref_dp;  // at the quantized vectors, at the exact q
};

SampleSet::SampleSet(const MaterialSpec& m, std::size_t samples, std::uint64_t seed)
    : m_(m), samples_(samples), seed_(seed) {}
SampleSet::~SampleSet() = default;
SampleSet::SampleSet(SampleSet&&) noexcept = default;
SampleSet& SampleSet::operator=(SampleSet&&) noexcept = default;

void SampleSet::prepare(const UnitModel& model) {
  const UnitConfig& cfg = model.config();
  const bool bl = cfg.cos_power();
  const Key a{bl, cfg.y_frac, cfg.normalise, m_.per_pixel ? cfg.n_int_bits : 0, m_.per_pixel ? cfg.n_frac_bits : 0};
  Key b = a;
  b.input_bits = cfg.input_bits;
  b.mode = static_cast<int>(cfg.mode);
  if (points_.empty() || !(exact_key_ == a)) {
    points_.clear();
    // A per-pixel material: the ends of its range and points between
    // (geometric), at the n the unit's n codes carry.
    const int count = m_.per_pixel ? kPerPixelPoints : 1;
    for (int j = 0; j < count; ++j) {
      Point p;
      if (m_.per_pixel) {
        const double nj = m_.n_lo * std::pow(m_.n / m_.n_lo, static_cast<double>(j) / (kPerPixelPoints - 1));
        p.n_code = model.quantize_n(nj);
        p.n = model.n_value(p.n_code);
      } else {
        p.n = m_.n;
      }
      p.c_exact = cfg.normalise ? (m_.normalise ? (bl ? blinn_coef(p.n) : coef(p.n, m_.k, m_.scale)) : 1.0) : 0;
      if (!bl) p.model_max_rel = max_epicenter_delta(p.n, m_.k, m_.scale).delta;
      const std::uint64_t sd = seed_ + static_cast<std::uint64_t>(j);
      p.pairs = bl ? blinn_samples(p.n, cfg.y_frac, samples_, sd) : lobe_samples(p.n, m_.k, samples_, sd, m_.scale);
      for (const VectorPair& v : p.pairs) p.ref_e2e.push_back(lobe(bl, p.n, angle_between(v.N, v.H)));
      points_.push_back(std::move(p));
    }
    exact_key_ = a;
    quant_key_ = Key{};
  }
  if (quant_key_ == b) return;
  for (Point& p : points_) {
    p.codes.clear(), p.ref_arith.clear(), p.ref_dp.clear();
    for (const VectorPair& v : p.pairs) {
      const InputCodes codes = model.quantize(v.N, v.H);
      const Vec3 Nq = model.component_values(codes, false), Hq = model.component_values(codes, true);
      p.codes.push_back(codes);
      p.ref_arith.push_back(lobe(bl, p.n, angle_between(Nq, Hq)));
      if (bl) {
        const double q = model.q_exact(codes);
        p.ref_dp.push_back(q >= 2 ? 0.0 : std::exp(p.n * std::log1p(-std::max(q, 0.0) / 2)));
      } else {
        p.ref_dp.push_back(lobe(false, p.n, model.implied_angle(codes)));
      }
    }
  }
  quant_key_ = b;
}

double SampleSet::lobe(bool cos_power, double n, double x) const {
  return cos_power ? blinn(x, n) : angle_based(x, n, m_.k, m_.scale);
}

QuantStats analyse(const UnitModel& model, std::uint32_t mi, SampleSet& set) {
  set.prepare(model);
  const UnitConfig& cfg = model.config();
  const double ulp = std::ldexp(1.0, -cfg.y_frac);
  const MaterialSpec& m = set.spec();
  QuantStats s;
  s.n = m.n;
  s.k = m.k;
  Sums sum;
  for (const SampleSet::Point& p : set.points_) {
    s.model_max_rel = std::max(s.model_max_rel, p.model_max_rel);
    for (std::size_t i = 0; i < p.pairs.size(); ++i) {
      const UnitOutput o = model.eval(p.codes[i], mi, p.n_code);
      const double y = model.y_value(o.y);
      const double ea = std::fabs(y - p.ref_arith[i]) / ulp;
      const double ed = std::fabs(y - p.ref_dp[i]) / ulp;
      const double ee = std::fabs(y - p.ref_e2e[i]) / ulp;
      sum.a += ea * ea, sum.d += ed * ed, sum.e += ee * ee;
      ++sum.count;
      s.arith_max_ulp = std::max(s.arith_max_ulp, ea);
      s.datapath_max_ulp = std::max(s.datapath_max_ulp, ed);
      s.e2e_max_ulp = std::max(s.e2e_max_ulp, ee);
      note(s.worst_arith, ea, p.pairs[i]);
      note(s.worst_datapath, ed, p.pairs[i]);
      note(s.worst_e2e, ee, p.pairs[i]);
      if (cfg.normalise) {
        const double exact = p.c_exact * y, got = model.out_value(o.out);
        s.norm_max_rel = std::max(s.norm_max_rel, std::fabs(got - exact) / p.c_exact);
        if (y >= 1.0 / 256) s.norm_max_rel_y = std::max(s.norm_max_rel_y, std::fabs(got - exact) / exact);
      }
    }
  }
  s.samples = m.per_pixel ? sum.count : set.samples();
  finish(s, sum);
  return s;
}

QuantStats analyse(const UnitModel& base, SampleSet& set) {
  UnitModel model = base;
  const std::uint32_t mi = model.add_material(set.spec());
  return analyse(model, mi, set);
}

QuantStats analyse(const UnitModel& base, double n, int k, std::size_t samples,
                   std::uint64_t seed, bool normalise, double a) {
  SampleSet set(MaterialSpec{n, k, normalise, false, n, a}, samples, seed);
  return analyse(base, set);
}

QuantStats analyse(const UnitModel& base, const MaterialSpec& m, std::size_t samples,
                   std::uint64_t seed) {
  SampleSet set(m, samples, seed);
  return analyse(base, set);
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
  if (datapath_of(lobe).cos_power) std::erase_if(g, [](const MaterialSpec& m) { return m.k != 1; });
  return g;
}

}  // namespace lobefx
