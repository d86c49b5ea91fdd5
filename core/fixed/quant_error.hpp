#pragma once
// Quantization-error analysis of the unit model (DESIGN.md section 4), the
// three kinds kept apart. y errors are in ulps of y_fmt() (2^-y_frac of the
// un-normalised lobe y in [0, 1]):
// The references are those of the material's lobe: F(a) with its scale a
// (F_mod at the paper's a = 0.95, the default); for a Blinn unit (lobe =
// blinn) cos^n itself, the datapath one as (1 - q/2)^n of the exact q.
//   arith     fixed y against double F_mod of the angle between the quantized
//             vectors the unit received (angle_between, atan2 form). It
//             includes the effect of their length error, which the unit
//             cannot see.
//   datapath  fixed y against double F_mod of the angle the unit's exact q
//             implies, 2 asin(sqrt(q)/2) with q = |Nq-Hq|^2 (chord) or
//             2 - 2 Nq.Hq (dot) computed exactly: the datapath alone. In dot
//             mode it differs most from arith: there the length error enters
//             q additively.
//   e2e       fixed y against double F_mod of the exact (unquantized) vectors.
//   model     F_mod against Blinn: the paper's max epicenter delta (relative).
//   normalise out = coef * y against coef(n,k) * y_fixed, both exact in
//             double: relative to coef (full scale) and relative to coef * y
//             for y >= 2^-8.
#include <cstdint>
#include <vector>

#include "unit_config.hpp"
#include "vec3.hpp"

namespace lobefx {

class UnitModel;

// A pair of exact unit vectors N, H with the angle between them.
struct VectorPair {
  Vec3 N, H;
};

// Sample pairs for material (n, k), reproducible from seed (own generator,
// same on every platform). Of every 16: one x = 0 (H = N), two within 1e-3
// relative of the cutoff gran(n,k), one with t = cos x <= 0, one with N on a
// coordinate axis (the +1 corner saturates to 1 - ulp), the rest x uniform
// in [0, 1.05 gran]; N uniform on the sphere.
// (a: the material's scale, whose cutoff gran(n, k, a) the samples straddle.)
std::vector<VectorPair> lobe_samples(double n, int k, std::size_t count, std::uint64_t seed,
                                     double a = 0.95);

// Samples as lobe_samples does, straddling the angle g instead of the cutoff.
std::vector<VectorPair> samples_to(double g, std::size_t count, std::uint64_t seed);
// A Blinn unit's samples straddle the angle where cos^n falls to 2^-(y_frac+2),
// the unit's zero cut: acos(2^(-(y_frac + 2)/n)).
double blinn_zero_angle(double n, int y_frac);
std::vector<VectorPair> blinn_samples(double n, int y_frac, std::size_t count, std::uint64_t seed);

struct Worst {
  double ulp = -1;  // the error it reached (-1: none recorded yet)
  VectorPair v;
};

struct QuantStats {
  double n = 0;
  int k = 0;
  std::size_t samples = 0;
  double arith_max_ulp = 0, arith_rms_ulp = 0;
  double datapath_max_ulp = 0, datapath_rms_ulp = 0;
  double e2e_max_ulp = 0, e2e_rms_ulp = 0;
  double model_max_rel = 0;     // max epicenter |F_mod - F_B| / F_B
  double norm_max_rel = 0;      // max |out - coef y| / coef
  double norm_max_rel_y = 0;    // max |out - coef y| / (coef y), y >= 2^-8
  Worst worst_arith, worst_datapath, worst_e2e;
};

// Analyse the configuration cfg (its material table is ignored) for one
// material on lobe_samples(n, k, samples, seed).
// normalise = false: the material's coef is 1 (MaterialSpec::normalise).
// a: the material's scale; the references are F(a) (F_mod at the paper's 0.95).
QuantStats analyse(const UnitConfig& cfg, double n, int k, std::size_t samples,
                   std::uint64_t seed, bool normalise = true, double a = 0.95);
// The same on an already built model (its tables; material (n, k) is added
// to a copy): use it when sweeping many materials over one configuration.
QuantStats analyse(const UnitModel& model, double n, int k, std::size_t samples,
                   std::uint64_t seed, bool normalise = true, double a = 0.95);

// A material as a unit holds it: a fixed one as above; a per-pixel one at
// kPerPixelPoints values of n across [n_lo, n] (geometric, ends included),
// `samples` each, its s2 and coef computed in the unit from n; the
// normalise error then includes the linear fit's. Maxima over all points.
inline constexpr int kPerPixelPoints = 5;
QuantStats analyse(const UnitModel& model, const MaterialSpec& m, std::size_t samples,
                   std::uint64_t seed);

// The (n, k) grid of `lobefx quant --grid`: n in {2, 3, 5, 10, 20, 50, 100,
// 200, 500, 1000, 2000, 5000, 10000}, k in 1..5 with k < n and 0.95 n >= k.
std::vector<MaterialSpec> quant_grid();
// The grid of a lobe: the cos^n lobes (blinn, lut) have no k, one point per n (k = 1).
std::vector<MaterialSpec> quant_grid(Lobe lobe);

// A material's samples for analysing many units of it (the planner's width
// search): what analyse(model, m, samples, seed) computes that does not
// depend on the unit's internal widths, done once: the vector pairs and
// their exact references per n (for the unit's lobe kind, output and n
// format), and, for the last input format asked for, the input codes and
// the references of the quantized vectors. One thread at a time.
class SampleSet {
 public:
  SampleSet(const MaterialSpec& m, std::size_t samples, std::uint64_t seed);
  ~SampleSet();
  SampleSet(SampleSet&&) noexcept;
  SampleSet& operator=(SampleSet&&) noexcept;
  const MaterialSpec& spec() const { return m_; }
  std::size_t samples() const { return samples_; }

 private:
  friend QuantStats analyse(const UnitModel& model, std::uint32_t material, SampleSet& set);
  struct Point;
  struct Key {
    bool cos_power = false;
    int y_frac = 0;
    bool normalise = false;
    int n_width = 0, n_frac = 0;
    int input_bits = 0, mode = -1;
    bool operator==(const Key&) const = default;
  };
  void prepare(const UnitModel& model);  // the points for model's formats
  double lobe(bool cos_power, double n, double x) const;
  MaterialSpec m_;
  std::size_t samples_;
  std::uint64_t seed_;
  std::vector<Point> points_;
  Key exact_key_, quant_key_;
};

// The figures analyse(model without it, set.spec(), samples, seed) gives:
// material `material` of model, which is set.spec(); the first on a copy of
// base with set.spec() added.
QuantStats analyse(const UnitModel& model, std::uint32_t material, SampleSet& set);
QuantStats analyse(const UnitModel& base, SampleSet& set);

}  // namespace lobefx
