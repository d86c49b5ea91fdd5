// UnitModel::eval_batch: the spec's stages (unit_stages.hpp) a block of
// samples at a time (a Blinn unit's exp stage and a lut unit's table too), and the AVX2 path
// (unit_avx2.hpp) where it serves the unit. Bit-identical to eval()
// (test_unit_model, test_unit_batch_blinn). UnitModel::eval_q_batch: the same
// blocks from q on (stage 1 left out), bit-identical to eval_q().
#include <algorithm>
#include <string>

#include "domain.hpp"
#include "unit_model.hpp"
#include "unit_stages.hpp"

namespace lobefx {

using namespace detail;

namespace {

// A per-pixel material's s2 and coef from the sample's n code (n_code in the
// n input's range), as UnitModel::pixel_consts computes them: both products
// exact in 128 bits (n < 2^24, slopes < 2^62) before their one rounding.
struct PixelRound {
  int ps;                     // NF + NI: both slopes carry NI more fraction bits
  u128 half;                  // 2^(ps-1) (half_up) or 0
  std::int64_t s2_max, coef_max;
  std::int64_t s2(std::uint64_t n, std::int64_t slope) const {
    const u128 v = (n * static_cast<u128>(slope) + half) >> ps;
    return static_cast<std::int64_t>(std::min(v, static_cast<u128>(s2_max)));
  }
  std::int64_t coef(std::uint64_t n, std::int64_t slope, std::int64_t offset) const {
    const auto v = static_cast<fx::i128>((n * static_cast<u128>(slope) + half) >> ps) + offset;
    return static_cast<std::int64_t>(std::clamp<fx::i128>(v, 0, coef_max));
  }
};

constexpr std::size_t kBlock = 128;

// Stages 2 to 6 over a block of n <= kBlock samples after stage 1: q[i] as
// stage 1 hands it on (clamped here to the R table's range, so overwritten),
// zero[i] its t_le0 (then every zero flag), s2, k and coef the material's
// constants per sample; y and out at the block's first sample (out may be
// null). Each loop's iterations are independent, so the CPU overlaps them.
// kBlinn: stage 2 reads the L/q table, stage 4 is the exp stage (2^-f and the
// shift by e) and there is no stage 5. The one definition of these stages
// for both batch entries (eval_batch, eval_q_batch).
template <bool kBlinn>
[[gnu::always_inline]] inline void block_from_q(const DatapathShape& K, const std::int64_t* R,
                                                const std::int64_t* C, std::int64_t* q, bool* zero,
                                                const std::int64_t* s2, const int* kk, const std::int64_t* coef,
                                                std::size_t n, std::int64_t* y, std::int64_t* out) {
  std::int64_t v[kBlock];
  for (std::size_t i = 0; i < n; ++i) zero[i] |= clamp_q_range(K, q[i]);
  for (std::size_t i = 0; i < n; ++i) v[i] = stage_theta2(K, q[i], stage_r(K, R, q[i]));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t w_r = stage_w(K, s2[i], v[i]);
    const bool cut = w_r >= K.w_cut;
    zero[i] |= cut;
    q[i] = cut ? 0 : w_r;  // q now holds w
  }
  if constexpr (kBlinn) {
    for (std::size_t i = 0; i < n; ++i) v[i] = stage_exp_c(K, C, q[i]);  // v: c = 2^-f
    for (std::size_t i = 0; i < n; ++i) y[i] = zero[i] ? 0 : stage_exp_y(K, v[i], q[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) v[i] = clamp_c(K, stage_c_interp(K, C, q[i]));  // v: c
    for (std::size_t i = 0; i < n; ++i) {
      // K_MAX - 1 multiplier stages, each bypassed once j > k (as in hardware).
      const std::int64_t c = v[i];
      std::int64_t p = c;
      for (int j = 2; j <= K.k_max; ++j) {
        const std::int64_t next = power_step(K, p, c);
        p = j <= kk[i] ? next : p;
      }
      y[i] = zero[i] ? 0 : stage_y(K, p);
    }
  }
  if (out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = K.normalise ? stage_out(K, coef[i], y[i]) : 0;
  }
}

// A lut unit's stages after stage 1, as block_from_q: the range cut, the
// material's table read (stage_lut, its base in s2) and the rounding to y,
// the flags, the normalise stage.
inline void block_lut_from_q(const DatapathShape& K, const std::int64_t* R, std::int64_t* q, bool* zero,
                             const std::int64_t* s2, const std::int64_t* coef, std::size_t n, std::int64_t* y,
                             std::int64_t* out) {
  for (std::size_t i = 0; i < n; ++i) zero[i] |= clamp_q_range(K, q[i]);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t y_pre = stage_lut_y(K, stage_lut(K, R, s2[i], q[i]));
    y[i] = zero[i] ? 0 : y_pre;
  }
  if (out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = K.normalise ? stage_out(K, coef[i], y[i]) : 0;
  }
}

// Stage 1 over a block of samples of b (from base, n <= kBlock), then the
// stages after it. Inlined once with the unit's shape and once with
// kDefaultShape, whose constants the compiler then folds; kPerPixel: s2 and
// coef per sample from the n codes (codes already checked); kLut: a lut
// unit's stages (block_lut_from_q).
template <bool kPerPixel, bool kBlinn = false, bool kLut = false>
[[gnu::always_inline]] inline void batch_run(const DatapathShape& K, const std::int64_t* R,
                                             const std::int64_t* C,
                                             const std::vector<MaterialConsts>& mats, const PixelRound& P,
                                             const InputBatch& b, std::size_t base, std::size_t n,
                                             std::int64_t* y, std::int64_t* out) {
  std::int64_t q[kBlock], s2[kBlock], coef[kBlock];
  int kk[kBlock];
  bool zero[kBlock];
  const std::int32_t *nx = b.nx + base, *ny = b.ny + base, *nz = b.nz + base;
  const std::int32_t *hx = b.hx + base, *hy = b.hy + base, *hz = b.hz + base;
  const std::uint16_t* mi = b.material + base;
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialConsts& m = mats[mi[i]];
    kk[i] = m.k;
    if constexpr (kPerPixel) {
      const std::uint64_t nc = b.n ? b.n[base + i] : 0;
      s2[i] = m.per_pixel ? P.s2(nc, m.s2_slope) : m.s2;
      coef[i] = m.per_pixel && K.normalise ? P.coef(nc, m.coef_slope, m.coef_offset) : m.coef;
    } else {
      s2[i] = m.s2;
      coef[i] = m.coef;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t qf = stage1(K, nx[i], ny[i], nz[i], hx[i], hy[i], hz[i]);
    q[i] = stage_q(K, qf);
    zero[i] = qf >= K.two;
  }
  if constexpr (kLut)
    block_lut_from_q(K, R, q, zero, s2, coef, n, y + base, out ? out + base : nullptr);
  else
    block_from_q<kBlinn>(K, R, C, q, zero, s2, kk, coef, n, y + base, out ? out + base : nullptr);
}

// eval_q_batch's blocks: count q codes of one material's constants m.
template <bool kBlinn, bool kLut>
[[gnu::always_inline]] inline void q_batch_run(const DatapathShape& K, const std::int64_t* R, const std::int64_t* C, const MaterialConsts& m,
                 const std::int64_t* qin, std::size_t count, std::int64_t* y, std::int64_t* out) {
  std::int64_t q[kBlock], s2[kBlock], coef[kBlock];
  int kk[kBlock];
  bool zero[kBlock];
  for (std::size_t i = 0; i < kBlock; ++i) s2[i] = m.s2, coef[i] = m.coef, kk[i] = m.k;
  for (std::size_t base = 0; base < count; base += kBlock) {
    const std::size_t n = std::min(kBlock, count - base);
    for (std::size_t i = 0; i < n; ++i) q[i] = qin[base + i], zero[i] = false;
    if constexpr (kLut)
      block_lut_from_q(K, R, q, zero, s2, coef, n, y + base, out ? out + base : nullptr);
    else
      block_from_q<kBlinn>(K, R, C, q, zero, s2, kk, coef, n, y + base, out ? out + base : nullptr);
  }
}

}  // namespace

void UnitModel::eval_batch(const InputBatch& b, std::int64_t* y, std::int64_t* out) const {
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  const fx::Format f = cfg_.input_fmt();
  const auto lo32 = static_cast<std::int32_t>(f.min_raw());
  const auto span = static_cast<std::uint32_t>(f.max_raw() - f.min_raw());
  const std::size_t nm = mats_.size();
  const bool is_default = same_datapath(shape_, kDefaultShape);
  const bool per_pixel = cfg_.per_pixel_n;
  // n codes are read only for per-pixel materials, as eval reads them.
  const std::uint32_t* n_codes = per_pixel ? b.n : nullptr;
  const auto n_max = static_cast<std::uint32_t>(cfg_.n_fmt().max_raw());
  const PixelRound P{shape_.ps, shape_.half_up ? u128{1} << (shape_.ps - 1) : 0, cfg_.s2_fmt().max_raw(),
                     cfg_.coef_fmt().max_raw()};
  // Throws DomainError at the first bad code, material or per-pixel n code of
  // [at, at + n), each sample's in eval's order (so naming what eval names).
  auto check_block = [&](const InputBatch& bb, std::size_t at, std::size_t cnt) {
    // One unsigned compare per code: (x - lo) > hi - lo iff x is outside [lo, hi]
    // (modulo 2^32: no signed overflow for any code).
    const auto ulo = static_cast<std::uint32_t>(lo32);
    std::uint32_t bad = 0;
    for (std::size_t i = at; i < at + cnt; ++i) {
      const std::uint16_t mi = bb.material[i];
      bad |= static_cast<std::uint32_t>(mi >= nm);
      bad |= (static_cast<std::uint32_t>(bb.nx[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.ny[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.nz[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hx[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hy[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hz[i]) - ulo > span);
      if (n_codes && nm) bad |= static_cast<std::uint32_t>(mats_[mi < nm ? mi : 0].per_pixel & (n_codes[i] > n_max));
    }
    if (!bad) return;
    for (std::size_t i = at; i < at + cnt; ++i) {
      check_codes({bb.nx[i], bb.ny[i], bb.nz[i], bb.hx[i], bb.hy[i], bb.hz[i]});
      if (bb.material[i] >= nm)
        throw DomainError("material", bb.material[i], "an index below " + std::to_string(nm));
      if (n_codes) (void)pixel_consts(mats_[bb.material[i]], n_codes[i]);  // throws for a bad n code
    }
  };
  for (std::size_t base = 0; base < b.size; base += kBlock) {
    const std::size_t n = std::min(kBlock, b.size - base);
    std::size_t done = 0;
    if (avx2_) {
      // The AVX2 path checks its own samples and returns false on a bad one,
      // before writing; the scalar check below then names it.
      done = n & ~std::size_t{7};
      if (done && !avx2_->run(b, base, done, y, out)) {
        check_block(b, base, done);  // throws
        done = 0;                    // (unreachable: the block once more, scalar)
      }
    }
    if (done < n) {
      check_block(b, base + done, n - done);
      if (shape_.table_lobe)
        batch_run<false, false, true>(shape_, R, C, mats_, P, b, base + done, n - done, y, out);
      else if (shape_.exp_stage && per_pixel)
        batch_run<true, true>(shape_, R, C, mats_, P, b, base + done, n - done, y, out);
      else if (shape_.exp_stage)
        batch_run<false, true>(shape_, R, C, mats_, P, b, base + done, n - done, y, out);
      else if (per_pixel)
        batch_run<true>(shape_, R, C, mats_, P, b, base + done, n - done, y, out);
      else if (is_default)
        batch_run<false>(kDefaultShape, R, C, mats_, P, b, base + done, n - done, y, out);
      else
        batch_run<false>(shape_, R, C, mats_, P, b, base + done, n - done, y, out);
    }
  }
}

void UnitModel::eval_q_batch(const std::int64_t* q, std::size_t count, std::uint32_t material,
                             std::int64_t n_code, std::int64_t* y, std::int64_t* out) const {
  const MaterialConsts m = pixel_consts(material_at(material), n_code);
  for (std::size_t i = 0; i < count; ++i) check_q(q[i]);
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  if (shape_.table_lobe)
    q_batch_run<false, true>(shape_, R, C, m, q, count, y, out);
  else if (shape_.exp_stage)
    q_batch_run<true, false>(shape_, R, C, m, q, count, y, out);
  else if (same_datapath(shape_, kDefaultShape))
    q_batch_run<false, false>(kDefaultShape, R, C, m, q, count, y, out);
  else
    q_batch_run<false, false>(shape_, R, C, m, q, count, y, out);
}

}  // namespace lobefx
