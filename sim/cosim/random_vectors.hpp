#pragma once
// The seeded random vectors of co-simulation, generated in blocks.
//
// Vector i is a function of (unit, seed, i) alone: its random words are
// splitmix64 outputs at counter 8 i + j (j = 0..5) of a key drawn from the
// seed, so any vector can be made without the ones before it (replay, shards,
// the harness fetching ahead). From the words:
//   material  uniform over the unit's materials; a per-pixel material's n code
//             uniform over its range;
//   kind      10 % raw codes (anything, non-unit vectors included), 15 % any
//             angle in [0, pi), 5 % within 1e-3 of the material's cutoff angle
//             g = (pi/2) / sqrt(0.95 n / k) from x = 0, 70 % in [0, 1.25 g)
//             (the lobe and its cutoff);
//   N         uniform on the sphere (z uniform, azimuth uniform);
//   H         at angle x from N, towards a uniform direction of N's tangent
//             plane (an orthonormal basis from N without a branch);
//   codes     N and H rounded to the nearest input code, saturated.
// The angles' sines and cosines are polynomials (|error| < 1e-11) rather
// than libm's: the same IEEE operations in the same order on every path, so
// the AVX-512 path (8 vectors a step), the AVX2 one (4) and the scalar one
// give the same bits (tested), whatever the machine. Cheap enough that random
// co-simulation runs near the bare verilated model's speed (bench_cosim).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "unit_model.hpp"

namespace lobefx::cosim {

struct Vector;

// Vectors as UnitModel::eval_batch takes them (unit_io.hpp InputBatch):
// element l of each array is vector l.
struct VectorsSoA {
  std::int32_t* c[6] = {};  // nx ny nz hx hy hz
  std::uint16_t* material = nullptr;
  std::uint32_t* n = nullptr;
  VectorsSoA at(std::size_t l) const {  // the arrays from element l on
    return {{c[0] + l, c[1] + l, c[2] + l, c[3] + l, c[4] + l, c[5] + l}, material + l, n + l};
  }
};

class RandomVectors {
 public:
  // The ways to make them (the same bits on each, tested): one vector at a
  // time, 4 (AVX2) or 8 (AVX-512 F, DQ, VL) a step.
  enum class Path { scalar, avx2, avx512 };
  RandomVectors(const UnitModel& m, std::uint64_t seed);
  // Vectors first .. first + n - 1, into out[0 .. n-1], on the fastest path
  // this machine has.
  void fill(std::uint64_t first, std::size_t n, Vector* out) const;
  void fill(std::uint64_t first, std::size_t n, const VectorsSoA& out) const;
  // The same on path p (scalar where the machine does not have p).
  void fill(std::uint64_t first, std::size_t n, const VectorsSoA& out, Path p) const;
  void fill_scalar(std::uint64_t first, std::size_t n, const VectorsSoA& out) const;
  Vector at(std::uint64_t i) const;
  bool uses_avx2() const { return avx2_; }
  bool supports(Path p) const;
  Path best_path() const;
  // For tests: the six components of each vector scaled to codes and
  // saturated, before their rounding (0 for raw codes), on path p (or the
  // AVX2 path, where the machine has it, or the scalar one): the same doubles.
  std::vector<double> scaled_components(std::uint64_t first, std::size_t n, bool avx2) const;
  std::vector<double> scaled_components(std::uint64_t first, std::size_t n, Path p) const;

 private:
  template <Path kPath>
  void fill_chunk(std::uint64_t first, std::size_t n, const VectorsSoA& out, double* t_out) const;
  void fill_chunk(Path p, std::uint64_t first, std::size_t n, const VectorsSoA& out, double* t_out) const;

  std::uint64_t key_ = 0;
  std::uint32_t n_mat_ = 1;
  std::vector<double> g_;      // cutoff angle of a fixed material
  std::vector<double> k_;      // k, for a per-pixel material's g
  std::vector<char> pp_;       // per-pixel material
  std::vector<std::int64_t> n_lo_;   // its n code range: lo ..
  std::vector<std::uint64_t> n_span_;  // .. lo + span - 1
  double n_scale_ = 1;         // n code -> n
  std::int64_t c_min_ = 0, c_max_ = 0;
  std::uint64_t c_span_ = 1;
  double scale_ = 1;           // 2^F
  bool any_pp_ = false;
  bool avx2_ = false;
  bool avx512_ = false;
};

// A VectorSource over RandomVectors (cosim.hpp random_source): the prefix's
// vectors (if any: the directed corners), then random vector offset + i for
// i < count. The harness's driver recognises it and fills its chunks in one
// call instead of a call per vector.
struct RandomSource {
  std::shared_ptr<const RandomVectors> gen;
  std::uint64_t offset = 0;
  std::uint64_t count = 0;
  std::shared_ptr<const std::vector<Vector>> prefix;
  std::uint64_t size() const { return (prefix ? prefix->size() : 0) + count; }
  bool operator()(std::uint64_t i, Vector& v) const;
  // Vectors i .. i + n - 1 (as many as remain); returns how many.
  std::size_t fill(std::uint64_t i, std::size_t n, const VectorsSoA& out) const;
};

}  // namespace lobefx::cosim
