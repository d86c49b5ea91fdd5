#pragma once
// The AVX2 batch path of the unit model: the same integers as the spec
// (unit_model.hpp), four samples per step, for the configurations whose
// every operand fits its 32 x 32 -> 64 lanes (the R range cut, per-pixel
// n, Blinn units' exp stage and lut units' tables included). It owns its tables: R, C and the material constants
// rearranged for its look-ups (unit_avx2.cpp).
// Internal to the model: UnitModel::eval_batch (unit_batch.cpp) runs it.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "datapath_shape.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_io.hpp"

namespace lobefx::detail {

class Avx2Batch {
 public:
  // The path for this shape and these tables, or nothing when the CPU has no
  // AVX2 or an operand would not fit the lanes (then no result could differ
  // from the scalar path).
  static std::optional<Avx2Batch> make(const DatapathShape& shape, const UnitConfig& cfg, const Table& r,
                                       const Table& c);
  // The constants of the next material (in UnitModel's order).
  void add_material(const MaterialConsts& m);
  // y and out for samples [base, base + n) of b, n a multiple of 8 up to 128.
  // False, with nothing written, when a code of the block lies outside the
  // input format, a material index is not below the materials added, or a
  // per-pixel material's n code (b.n; null: 0) exceeds the n input's range.
  bool run(const InputBatch& b, std::size_t base, std::size_t n, std::int64_t* y, std::int64_t* out) const;

  // What one run of the path reads (built by run(), for its kernels).
  struct View {
    const DatapathShape* K;
    int a, b, t;
    const long long *R, *C, *mat, *coef;
    std::int64_t r_index_mask;  // R pairs - 1 (a power of two minus one)
    std::uint32_t code_bias, code_bad_bits;
    std::size_t n_mat;
    // Per-pixel n: the slopes' tables, n's largest code, rnd's half for ps,
    // and whether a slope is wider than one 32-bit multiplier operand.
    const long long *s2_slope, *coef_slope;
    std::int64_t n_max, ps_half;
    bool s2_slope_wide, coef_slope_wide;
  };
  using Fn = bool (*)(const View&, const InputBatch&, std::size_t, std::size_t, std::int64_t*, std::int64_t*);

 private:
  Avx2Batch() = default;

  DatapathShape K_;
  int a_ = 0, b_ = 0;  // the scalings of q and s2: 2^a q, 2^b s2
  int t_ = 0;          // Q's shift before f_r is masked
  std::uint32_t code_bias_ = 0, code_bad_bits_ = 0;  // 2^(B-1), ~(2^B - 1)
  Fn fn_ = nullptr;
  std::int64_t n_max_ = 0, ps_half_ = 0;
  bool s2_slope_wide_ = false, coef_slope_wide_ = false;
  // Value and scaled slope side by side: r_pair_[i] = {R[i], (R[i+1] - R[i])
  // 2^(32-rs-a+t)}, c_pair_[i] = {C[i], (C[i] - C[i+1]) 2^(32-cs)},
  // mat_s2k_[m] = {k flags (top bits), s2 2^b (0 per pixel)}, mat_coef_[m] =
  // coef (per pixel: coef_offset). Per-pixel n units: mat_s2_slope_[m] =
  // s2_slope with the per-pixel flag in bit 63, mat_coef_slope_[m] =
  // coef_slope (both 0 for a fixed material: its s2 and coef as they are).
  std::vector<std::int64_t> r_pair_, c_pair_, mat_s2k_, mat_coef_, mat_s2_slope_, mat_coef_slope_;
};

}  // namespace lobefx::detail
