#pragma once
// The AVX2 batch path of the unit model: the same integers as the spec
// (unit_model.hpp), four samples per step, for the configurations whose
// every operand fits its 32 x 32 -> 64 lanes. It owns its tables: R, C and
// the material constants rearranged for its look-ups (unit_avx2.cpp).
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
  // AVX2, the unit has an R range cut or per-pixel n, or an operand would
  // not fit the lanes (then no result could differ from the scalar path).
  static std::optional<Avx2Batch> make(const DatapathShape& shape, const UnitConfig& cfg, const Table& r,
                                       const Table& c);
  // The constants of the next material (in UnitModel's order).
  void add_material(const MaterialConsts& m);
  // y and out for samples [base, base + n) of b, n a multiple of 8 up to 128.
  // False, with nothing written, when a code of the block lies outside the
  // input format or a material index is not below the materials added.
  bool run(const InputBatch& b, std::size_t base, std::size_t n, std::int64_t* y, std::int64_t* out) const;

  // What one run of the path reads (built by run(), for its kernels).
  struct View {
    const DatapathShape* K;
    int a, b;
    const long long *R, *C, *mat, *coef;
    std::int64_t r_index_mask;  // R pairs - 1 (a power of two minus one)
    std::uint32_t code_bias, code_bad_bits;
    std::size_t n_mat;
  };
  using Fn = bool (*)(const View&, const InputBatch&, std::size_t, std::size_t, std::int64_t*, std::int64_t*);

 private:
  Avx2Batch() = default;

  DatapathShape K_;
  int a_ = 0, b_ = 0;  // the scalings of q and s2: 2^a q, 2^b s2
  std::uint32_t code_bias_ = 0, code_bad_bits_ = 0;  // 2^(B-1), ~(2^B - 1)
  Fn fn_ = nullptr;
  // Value and scaled slope side by side: r_pair_[i] = {R[i], (R[i+1] - R[i])
  // 2^(32-rs-a)}, c_pair_[i] = {C[i], (C[i+1] - C[i]) 2^(32-cs)},
  // mat_s2k_[m] = {k flags (top bits), s2 2^b}, mat_coef_[m] = coef.
  std::vector<std::int64_t> r_pair_, c_pair_, mat_s2k_, mat_coef_;
};

}  // namespace lobefx::detail
