#pragma once
// The stimulus side of the harness (cosim_harness.hpp):
//
//   Rng     splitmix64, the driver's and sink's seeded RNG
//   Driver  offers vectors on the valid/ready input with gaps, holds an
//           offered vector until it is taken, random garbage on the payload
//           while valid is low; the expected outputs (and, where the stages
//           are scoreboarded, every stage's output) computed ahead in chunks
//           by the golden model in batch
//   Sink    drops out_ready at a probability (back-pressure)
//
// Driver and Sink draw from one RNG, in a fixed order per cycle (gap,
// garbage, stall), so that a run is a function of its seed.
#include <cstdint>

#include "cosim.hpp"
#include "random_vectors.hpp"
#include "rtl_emit.hpp"
#include "stage_outputs.hpp"

namespace lobefx::cosim::detail {

// splitmix64: the driver's fast, seedable RNG.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // true with probability p (on = p > 0; off: never, without drawing).
  bool chance(bool on, std::uint64_t threshold) { return on && next() < threshold; }
};
inline std::uint64_t threshold_of(double p) {
  if (p <= 0) return 0;
  if (p >= 1) return ~std::uint64_t{0};
  return static_cast<std::uint64_t>(p * 18446744073709551616.0);
}

// The input pins of lobefx_top.
template <class V>
void set_payload(V& top, const Vector& v, std::int64_t mask) {
  top.in_nx = static_cast<std::uint32_t>(v.in[0] & mask);
  top.in_ny = static_cast<std::uint32_t>(v.in[1] & mask);
  top.in_nz = static_cast<std::uint32_t>(v.in[2] & mask);
  top.in_hx = static_cast<std::uint32_t>(v.in[3] & mask);
  top.in_hy = static_cast<std::uint32_t>(v.in[4] & mask);
  top.in_hz = static_cast<std::uint32_t>(v.in[5] & mask);
  top.in_mat = v.material;
  top.in_n = v.n;
}

// A vector's expected stage outputs (lobefx_top's q1/z1, t2, w3/z3, c4, y5).
struct StageExpect {
  std::int64_t q = 0, theta2 = 0, w = 0, c = 0, y = 0;
  std::uint8_t zero1 = 0, zero3 = 0;
};

// Offers the source's vectors, one held until it is taken, with a gap
// (nothing offered) at probability gap per cycle, and garbage on the payload
// while valid is low. Vectors are fetched and their expected outputs
// computed in chunks ahead (ref, or the golden model in batch when ref is
// empty: UnitModel::eval_batch), with stages every stage's output before y
// (stage_outputs_batch; y5 is y), held as eval_batch takes them (structure of
// arrays); the seeded random source fills a chunk in one call. Per vector the
// scoreboard's cost is a push and a few compares.
class Driver {
 public:
  Driver(const VectorSource& src, const Reference& ref, const UnitModel& model, Rng& rng, double gap,
         bool garbage, bool stages)
      : src_(src), random_(src.target<RandomSource>()), ref_(ref), model_(model), rng_(rng), gap_on_(gap > 0),
        t_gap_(threshold_of(gap)), garbage_(garbage), stages_(stages),
        mask_((std::int64_t{1} << model.config().input_bits) - 1),
        mat_mask_((1u << rtl_material_index_bits(model.materials().size())) - 1) {}

  // The inputs of this cycle (nothing new while in reset).
  template <class V>
  [[gnu::always_inline]] void drive(V& top, bool in_reset) {
    if (!have_ && !src_done_ && !in_reset && !rng_.chance(gap_on_, t_gap_)) {
      if (pos_ == len_ && !exhausted_) refill();
      if (pos_ < len_) {
        have_ = true;
      } else {
        src_done_ = true;
      }
    }
    if (have_) {
      // All read before any pin is written: a narrow unit's pins are bytes,
      // and a byte store may alias anything, so each would read pos_ and the
      // arrays again.
      const std::size_t p = pos_;
      const auto m = static_cast<std::uint32_t>(mask_);
      const std::uint32_t nx = static_cast<std::uint32_t>(c_[0][p]) & m, ny = static_cast<std::uint32_t>(c_[1][p]) & m,
                          nz = static_cast<std::uint32_t>(c_[2][p]) & m, hx = static_cast<std::uint32_t>(c_[3][p]) & m,
                          hy = static_cast<std::uint32_t>(c_[4][p]) & m, hz = static_cast<std::uint32_t>(c_[5][p]) & m;
      const std::uint32_t mat = mat_[p], n = n_[p];
      top.in_valid = 1;
      top.in_nx = nx;
      top.in_ny = ny;
      top.in_nz = nz;
      top.in_hx = hx;
      top.in_hy = hy;
      top.in_hz = hz;
      top.in_mat = mat;
      top.in_n = n;
      return;
    }
    top.in_valid = 0;
    if (garbage_) {
      const std::uint64_t g = rng_.next(), g2 = rng_.next();
      top.in_nx = static_cast<std::uint32_t>(g & mask_);
      top.in_ny = static_cast<std::uint32_t>((g >> 20) & mask_);
      top.in_nz = static_cast<std::uint32_t>((g >> 40) & mask_);
      top.in_hx = static_cast<std::uint32_t>(g2 & mask_);
      top.in_hy = static_cast<std::uint32_t>((g2 >> 20) & mask_);
      top.in_hz = static_cast<std::uint32_t>((g2 >> 40) & mask_);
      top.in_mat = static_cast<std::uint32_t>(g2 >> 60) & mat_mask_;
    }
  }
  // The offered vector was taken: its index, expected output and (with
  // stages) expected stage outputs.
  std::uint64_t take(UnitOutput& expected, StageExpect& st) {
    const std::size_t p = pos_;
    expected = UnitOutput{y_[p], out_[p]};
    if (stages_) st = StageExpect{q_[p], t2_[p], w_[p], cc_[p], y_[p], z1_[p], z3_[p]};
    ++pos_;
    have_ = false;
    return next_index_++;
  }
  std::uint64_t next_index() const { return next_index_; }
  bool offering() const { return have_; }
  // Nothing offered and nothing more to offer.
  bool done() const { return src_done_ && !have_; }

 private:
  static constexpr std::size_t kChunk = 256;
  VectorsSoA soa() { return {{c_[0], c_[1], c_[2], c_[3], c_[4], c_[5]}, mat_, n_}; }
  Vector vector_at(std::size_t i) const {
    Vector v;
    for (int j = 0; j < 6; ++j) v.in[j] = c_[j][i];
    v.material = mat_[i];
    v.n = n_[i];
    return v;
  }
  [[gnu::noinline]] void refill() {
    // Vectors next_index_ + i go to element i (the chunk starts where the
    // last one ended: pos_ == len_).
    pos_ = 0;
    len_ = 0;
    if (random_) {  // the seeded random vectors: a chunk in one call
      len_ = random_->fill(next_index_, kChunk, soa());
    } else {
      Vector v;
      while (len_ < kChunk && src_(next_index_ + len_, v)) {
        for (int j = 0; j < 6; ++j) c_[j][len_] = static_cast<std::int32_t>(v.in[j]);
        mat_[len_] = static_cast<std::uint16_t>(v.material);
        n_[len_] = v.n;
        ++len_;
      }
    }
    exhausted_ = len_ < kChunk;
    if (len_ == 0) return;
    const InputBatch b{c_[0], c_[1], c_[2], c_[3], c_[4], c_[5], mat_, len_, n_};
    if (ref_) {
      for (std::size_t i = 0; i < len_; ++i) {
        const UnitOutput u = ref_(vector_at(i));
        y_[i] = u.y;
        out_[i] = u.out;
      }
    } else {
      model_.eval_batch(b, y_, out_);
    }
    if (stages_) stage_outputs_batch(model_, b, StageOutputs{q_, z1_, t2_, w_, z3_, cc_, nullptr, nullptr});
  }

  const VectorSource& src_;
  const RandomSource* random_;  // src_'s target when it is one
  const Reference& ref_;
  const UnitModel& model_;
  Rng& rng_;
  bool gap_on_;
  std::uint64_t t_gap_;
  bool garbage_;
  bool stages_;
  std::int64_t mask_;
  std::uint32_t mat_mask_;
  std::int32_t c_[6][kChunk];
  std::uint16_t mat_[kChunk];
  std::uint32_t n_[kChunk];
  std::int64_t y_[kChunk], out_[kChunk];
  std::int64_t q_[kChunk], t2_[kChunk], w_[kChunk], cc_[kChunk];  // (y5 is y)
  std::uint8_t z1_[kChunk], z3_[kChunk];
  std::size_t pos_ = 0, len_ = 0;
  bool exhausted_ = false, have_ = false, src_done_ = false;
  std::uint64_t next_index_ = 0;
};

// Drops out_ready at probability stall per cycle.
class Sink {
 public:
  Sink(Rng& rng, double stall) : rng_(rng), on_(stall > 0), t_(threshold_of(stall)) {}
  bool ready() { return !rng_.chance(on_, t_); }

 private:
  Rng& rng_;
  bool on_;
  std::uint64_t t_;
};

}  // namespace lobefx::cosim::detail
