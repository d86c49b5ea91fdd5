#include "stage_outputs.hpp"

#include <algorithm>

#include "unit_model.hpp"
#include "unit_stages.hpp"

namespace lobefx {

using namespace detail;

namespace {

// One block of samples, stage by stage (each loop's iterations independent,
// as in unit_batch.cpp); inlined once with kDefaultShape's constants folded,
// and per k_max (kKMax > 0: the power chain unrolled). s2 and coef per
// sample come in (per-pixel materials resolved).
template <int kKMax, bool kOutputs>
[[gnu::always_inline]] inline void block(const DatapathShape& K, const std::int64_t* R, const std::int64_t* C,
                                         const InputBatch& b, std::size_t base, std::size_t n,
                                         const std::int64_t* s2, const std::int64_t* coef, const int* kk,
                                         const StageOutputs& s) {
  const std::int32_t *nx = b.nx + base, *ny = b.ny + base, *nz = b.nz + base;
  const std::int32_t *hx = b.hx + base, *hy = b.hy + base, *hz = b.hz + base;
  std::int64_t* q = s.q + base;
  std::uint8_t* z1 = s.zero1 + base;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t qf = stage1(K, nx[i], ny[i], nz[i], hx[i], hy[i], hz[i]);
    std::int64_t qi = stage_q(K, qf);
    z1[i] = static_cast<std::uint8_t>((qf >= K.two) | clamp_q_range(K, qi));
    q[i] = qi;
  }
  std::int64_t *t2 = s.theta2 + base, *w = s.w + base, *c = s.c + base, *y = kOutputs ? s.y + base : nullptr;
  std::uint8_t* z3 = s.zero3 + base;
  if (K.table_lobe) {
    for (std::size_t i = 0; i < n; ++i) {
      t2[i] = w[i] = c[i] = 0;
      z3[i] = 0;
      if constexpr (kOutputs)
        y[i] = stage_lut_y(K, stage_lut(K, R, s2[i], q[i])) & (static_cast<std::int64_t>(z1[i]) - 1);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) t2[i] = stage_theta2(K, q[i], stage_r(K, R, q[i]));
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t w_r = stage_w(K, s2[i], t2[i]);
      const bool cut = w_r >= K.w_cut;
      z3[i] = static_cast<std::uint8_t>(z1[i] | cut);
      w[i] = cut ? 0 : w_r;
    }
    if (K.exp_stage) {
      for (std::size_t i = 0; i < n; ++i) {
        c[i] = stage_exp_c(K, C, w[i]);
        if constexpr (kOutputs) y[i] = stage_exp_y(K, c[i], w[i]) & (static_cast<std::int64_t>(z3[i]) - 1);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) c[i] = clamp_c(K, stage_c_interp(K, C, w[i]));
      // Without branches: k and the flags vary from sample to sample, and a
      // mispredicted branch costs more than the multiply it would skip.
      if constexpr (kOutputs) {
        for (std::size_t i = 0; i < n; ++i) {
          std::int64_t p = c[i];
          const int k_max = kKMax > 0 ? kKMax : K.k_max;
          for (int j = 2; j <= k_max; ++j) {
            const std::int64_t next = power_step(K, p, c[i]);
            const std::int64_t keep = -static_cast<std::int64_t>(j > kk[i]);  // all ones past k
            p = (next & ~keep) | (p & keep);
          }
          y[i] = stage_y(K, p) & (static_cast<std::int64_t>(z3[i]) - 1);
        }
      }
    }
  }
  if constexpr (kOutputs) {
    std::int64_t* out = s.out + base;
    for (std::size_t i = 0; i < n; ++i) out[i] = K.normalise ? stage_out(K, coef[i], y[i]) : 0;
  }
}

}  // namespace

void stage_outputs_batch(const UnitModel& m, const InputBatch& b, const StageOutputs& s) {
  constexpr std::size_t kBlock = 128;
  // A copy: the stores into the output arrays cannot alias it, so its fields
  // stay in registers.
  const DatapathShape K = m.shape();
  const std::int64_t* R = m.r_table().entries.data();
  const std::int64_t* C = m.c_table().entries.data();
  const MaterialConsts* mats = m.materials().data();
  const std::size_t n_mat = m.materials().size();
  const fx::Format f = m.config().input_fmt();
  const auto lo = static_cast<std::uint32_t>(static_cast<std::int32_t>(f.min_raw()));
  const auto span = static_cast<std::uint32_t>(f.max_raw() - f.min_raw());
  const bool is_default = same_datapath(K, kDefaultShape);
  const bool outputs = s.y && s.out;
  std::int64_t s2[kBlock], coef[kBlock];
  int kk[kBlock];
  for (std::size_t base = 0; base < b.size; base += kBlock) {
    const std::size_t n = std::min(kBlock, b.size - base);
    for (std::size_t i = base; i < base + n; ++i) {
      const std::uint16_t mi = b.material[i];
      const bool bad = mi >= n_mat || static_cast<std::uint32_t>(b.nx[i]) - lo > span ||
                       static_cast<std::uint32_t>(b.ny[i]) - lo > span ||
                       static_cast<std::uint32_t>(b.nz[i]) - lo > span ||
                       static_cast<std::uint32_t>(b.hx[i]) - lo > span ||
                       static_cast<std::uint32_t>(b.hy[i]) - lo > span ||
                       static_cast<std::uint32_t>(b.hz[i]) - lo > span;
      const std::uint32_t nc = b.n ? b.n[i] : 0;
      if (bad) [[unlikely]]
        (void)m.eval({b.nx[i], b.ny[i], b.nz[i], b.hx[i], b.hy[i], b.hz[i]}, mi, nc);  // throws
      const MaterialConsts& mc = mats[mi];
      if (mc.per_pixel) [[unlikely]] {
        // Its constants as stage 1 computes them (a bad n code throws).
        const MaterialConsts px = m.pixel_consts(mc, nc);
        s2[i - base] = px.s2, coef[i - base] = px.coef, kk[i - base] = px.k;
      } else {
        s2[i - base] = mc.s2, coef[i - base] = mc.coef, kk[i - base] = mc.k;
      }
    }
    if (!outputs) {
      if (is_default) block<0, false>(kDefaultShape, R, C, b, base, n, s2, coef, kk, s);
      else block<0, false>(K, R, C, b, base, n, s2, coef, kk, s);
    } else if (is_default) {
      block<kDefaultShape.k_max, true>(kDefaultShape, R, C, b, base, n, s2, coef, kk, s);
    } else if (K.k_max == 2) {
      block<2, true>(K, R, C, b, base, n, s2, coef, kk, s);
    } else if (K.k_max == 3) {
      block<3, true>(K, R, C, b, base, n, s2, coef, kk, s);
    } else {
      block<0, true>(K, R, C, b, base, n, s2, coef, kk, s);
    }
  }
}

}  // namespace lobefx
