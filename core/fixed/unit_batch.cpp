// UnitModel::eval_batch: the spec's stages (unit_stages.hpp) a block of
// samples at a time, and the AVX2 path (unit_avx2.hpp) where it serves the
// unit. Bit-identical to eval() (test_unit_model).
#include <algorithm>
#include <string>

#include "domain.hpp"
#include "unit_model.hpp"
#include "unit_stages.hpp"

namespace lobefx {

using namespace detail;

namespace {

// Stage by stage over blocks of samples: the same stage functions as run(),
// but each loop's iterations are independent, so the CPU overlaps them.
// Inlined once with the unit's shape and once with kDefaultShape, whose
// constants the compiler then folds.
[[gnu::always_inline]] inline void batch_run(const DatapathShape& K, const std::int64_t* R,
                                             const std::int64_t* C,
                                             const std::vector<MaterialConsts>& mats,
                                             const InputBatch& b, std::size_t base, std::size_t n,
                                             std::int64_t* y, std::int64_t* out) {
  constexpr std::size_t kBlock = 128;
  std::int64_t q[kBlock], v[kBlock], s2[kBlock];
  int kk[kBlock];
  bool zero[kBlock];
  const std::int32_t *nx = b.nx + base, *ny = b.ny + base, *nz = b.nz + base;
  const std::int32_t *hx = b.hx + base, *hy = b.hy + base, *hz = b.hz + base;
  const std::uint16_t* mi = b.material + base;
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialConsts& m = mats[mi[i]];
    s2[i] = m.s2;
    kk[i] = m.k;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t qf = stage1(K, nx[i], ny[i], nz[i], hx[i], hy[i], hz[i]);
    q[i] = stage_q(K, qf);
    zero[i] = (qf >= K.two) | clamp_q_range(K, q[i]);
  }
  for (std::size_t i = 0; i < n; ++i) v[i] = stage_theta2(K, q[i], stage_r(K, R, q[i]));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t w_r = stage_w(K, s2[i], v[i]);
    const bool cut = w_r >= K.w_cut;
    zero[i] |= cut;
    q[i] = cut ? 0 : w_r;  // q now holds w
  }
  for (std::size_t i = 0; i < n; ++i) v[i] = clamp_c(K, stage_c_interp(K, C, q[i]));  // v: c
  for (std::size_t i = 0; i < n; ++i) {
    // K_MAX - 1 multiplier stages, each bypassed once j > k (as in hardware).
    const std::int64_t c = v[i];
    std::int64_t p = c;
    for (int j = 2; j <= K.k_max; ++j) {
      const std::int64_t next = power_step(K, p, c);
      p = j <= kk[i] ? next : p;
    }
    y[base + i] = zero[i] ? 0 : stage_y(K, p);
  }
  if (out) {
    for (std::size_t i = 0; i < n; ++i)
      out[base + i] = K.normalise ? stage_out(K, mats[mi[i]].coef, y[base + i]) : 0;
  }
}

}  // namespace

void UnitModel::eval_batch(const InputBatch& b, std::int64_t* y, std::int64_t* out) const {
  if (cfg_.per_pixel_n) {  // s2 and coef per sample: one at a time
    for (std::size_t i = 0; i < b.size; ++i) {
      const UnitOutput o = eval({b.nx[i], b.ny[i], b.nz[i], b.hx[i], b.hy[i], b.hz[i]}, b.material[i],
                                b.n ? b.n[i] : 0);
      y[i] = o.y;
      if (out) out[i] = o.out;
    }
    return;
  }
  constexpr std::size_t kBlock = 128;
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  const fx::Format f = cfg_.input_fmt();
  const auto lo32 = static_cast<std::int32_t>(f.min_raw());
  const auto span = static_cast<std::uint32_t>(f.max_raw() - f.min_raw());
  const std::size_t nm = mats_.size();
  const bool is_default = same_datapath(shape_, kDefaultShape);
  // Throws DomainError at the first bad code or material of [at, at + n).
  auto check_block = [&](const InputBatch& bb, std::size_t at, std::size_t cnt) {
    // One unsigned compare per code: (x - lo) > hi - lo iff x is outside [lo, hi]
    // (modulo 2^32: no signed overflow for any code).
    const auto ulo = static_cast<std::uint32_t>(lo32);
    std::uint32_t bad = 0;
    for (std::size_t i = at; i < at + cnt; ++i) {
      bad |= static_cast<std::uint32_t>(bb.material[i] >= nm);
      bad |= (static_cast<std::uint32_t>(bb.nx[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.ny[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.nz[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hx[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hy[i]) - ulo > span) |
             (static_cast<std::uint32_t>(bb.hz[i]) - ulo > span);
    }
    if (!bad) return;
    for (std::size_t i = at; i < at + cnt; ++i) {
      check_codes({bb.nx[i], bb.ny[i], bb.nz[i], bb.hx[i], bb.hy[i], bb.hz[i]});
      if (bb.material[i] >= nm)
        throw DomainError("material", bb.material[i], "an index below " + std::to_string(nm));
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
      if (is_default)
        batch_run(kDefaultShape, R, C, mats_, b, base + done, n - done, y, out);
      else
        batch_run(shape_, R, C, mats_, b, base + done, n - done, y, out);
    }
  }
}

}  // namespace lobefx
