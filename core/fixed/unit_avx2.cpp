// The AVX2 batch path (unit_avx2.hpp).
#include "unit_avx2.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <utility>

namespace lobefx::detail {
namespace {

// The same integers as the stage functions above, four samples per step. On
// the cores this runs on (Zen 1: every 256-bit op is two 128-bit uops), the
// count of vector ops decides: vpmuludq and vpcmpgtq are the scarce ones,
// vblendvps/pd (which select by sign bits), dword min/max, shuffles, adds and
// a single 64-bit shift are cheap. So each rounding product is scaled to
// 2^32, where the rounded value is the high dword (one vpsrlq, or a shuffle
// where only the low dword is read next), every compare is a sign test, and
// from the C look-up on two groups of four share dword-wide ops.
//   Q = q 2^a with a = 32 - ts:  theta2 = Qh r + hi32(Ql r + t_half 2^a)
//   R pair {R[i] (high), (R[i+1] - R[i]) 2^(32-rs-a+t) (low)}, fr 2^(a-t) =
//       (Q >> t) & ..  with t = max(0, rs + a - 32) (f_r's bits in one dword):
//       r = hi32(R[i] 2^32 + lo fr_a + r_half 2^(32-rs))
//   material {k flags (top k_max - 1 bits), s2 2^b (low)} with b = 32 - ws:
//       w_r = sh th 2^32 + sh tl + sl th + hi32(sl tl + w_half 2^b)
//     or, for ws = 32 + u > 32 (b = 0; w_half is a multiple of 2^32):
//       w_r = sh th 2^(32-u) + (sh tl + sl th + w_half 2^-32 + hi32(sl tl)) >> u
//   C pair {C[i] (high), (C[i] - C[i+1]) 2^(32-cs) (low; C never rises)}:
//       c_i = hi32(C[i] 2^32 + c_half 2^(32-cs) - lo f_c)
// Bit j of the k flags, from the top, is set when j + 2 <= k: the power
// stage multiplies by 1.0 (exact) instead of c once j > k; it is unrolled
// per k_max (template), and the default kernel has its own instance with
// its constants folded. The input check is part of pass 1.
// The R range cut: Q is clamped to q_lim 2^a instead of q_max 2^a, and the
// sign of q_lim 2^a - Q (q past the table: output 0) joins t_le0's flag; the
// R index then never passes q_lim's interval.
// Per-pixel n (its own instances): pass 2 adds rnd(n s2_slope, ps), clamped
// to s2's range, into the material word's s2 field (0 for a per-pixel
// material; a fixed material's slope is 0, so its s2 stays), and pass 3
// computes coef = clamp(rnd(n coef_slope, ps) + offset) the same way; n < 2^24
// times a slope of up to 32 bits is one vpmuludq, a wider slope (up to 62
// bits) adds its high dword's product shifted by 32 - ps (exact: ps < 32).
// The per-pixel flag (bit 63 of the s2 slope) masks the n check, done in
// pass 2 before anything is written. A coef wider than 32 bits multiplies y
// in two halves, ch y 2^32 + cl y, rounded like w_r: for os <= 32,
// ch y 2^(32-os) + (cl y + o_half) >> os, else (ch y + o_half 2^-32 +
// hi32(cl y)) >> (os - 32). simd_fits() checks, once per configuration, that
// every operand fits these lanes, so that no result differs from the
// scalar path (test_unit_model checks it).
struct SimdShape {
  int a = 0, b = 0;  // the scalings of q and s2
  int t = 0;         // Q's shift before f_r is masked
};
constexpr SimdShape simd_shape(const DatapathShape& K) {
  const int a = 32 - K.ts;
  return {a, K.ws <= 32 ? 32 - K.ws : 0, K.rs + a > 32 ? K.rs + a - 32 : 0};
}

// A lut unit's kernel: codes in 32-bit lanes, q_full below 2^63, the table's
// entries non-increasing within each material's table (checked across all
// of them: the next table starts at 1.0) and its steps, f_r, coef and y in
// one dword, coef y + o_half below 2^64.
bool lut_fits(const DatapathShape& K, const UnitConfig& c, const Table& r) {
  using U = unsigned __int128;
  if (c.input_bits > 30 || K.rs > 31 || K.rs < 1 || K.os > 63 || K.coef_w > 32 || c.y_frac > 30) return false;
  const fx::Format inf = c.input_fmt();
  if (inf.min_raw() != -(std::int64_t{1} << (c.input_bits - 1)) ||
      inf.max_raw() != (std::int64_t{1} << (c.input_bits - 1)) - 1)
    return false;
  const U d1 = (U{1} << c.input_bits) - 1, f1 = U{1} << (c.input_bits - 1);
  const U qfull_max = K.chord ? 3 * d1 * d1 : static_cast<U>(K.two) + 6 * f1 * f1;
  if (qfull_max + static_cast<U>(K.q_half) >= U{1} << 62 || K.qs < -30) return false;
  if (K.qs < 0 && (qfull_max << -K.qs) >= U{1} << 62) return false;
  const std::size_t tn = (std::size_t{1} << c.r_addr_bits) + 1;
  if (r.entries.size() % tn != 0) return false;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    if (r.entries[i] < 0 || r.entries[i] >= (std::int64_t{1} << 40)) return false;
    if (i % tn && (r.entries[i] > r.entries[i - 1] || r.entries[i - 1] - r.entries[i] >= (std::int64_t{1} << 32)))
      return false;
  }
  if (((((U{1} << K.coef_w) - 1) * ((U{1} << (c.y_frac + 1)) - 1)) + K.o_half) >= U{1} << 63) return false;
  return true;
}

bool simd_fits(const DatapathShape& K, const UnitConfig& c, const Table& r, const Table& ct) {
  if (!__builtin_cpu_supports("avx2")) return false;
  if (K.table_lobe) return lut_fits(K, c, r);
  using U = unsigned __int128;
  const U two32 = U{1} << 32, two62 = U{1} << 62;
  const SimdShape S = simd_shape(K);
  if (K.ts > 32 || K.ws < 1 || K.rs > 32 || K.cs > 32 || K.cs < 1) return false;
  if (K.qs - S.a < -62 || K.qs - S.a > 62 || K.k_max < 1 || K.k_max > 16) return false;
  if (c.input_bits > 30 || K.two >= (std::int64_t{1} << 61)) return false;  // q_full, d in the lanes
  // The input check of pass 1: code - min_raw within 2^B - 1 for every code.
  const fx::Format inf = c.input_fmt();
  if (inf.min_raw() != -(std::int64_t{1} << (c.input_bits - 1)) ||
      inf.max_raw() != (std::int64_t{1} << (c.input_bits - 1)) - 1)
    return false;
  // Q = q 2^a before its clamp, from the largest q_full of valid codes (chord:
  // |d| <= 2^B - 1; dot: p >= -3 2^F (2^F - 1)), and after it (q_lim: the R
  // table's range): both below 2^62, so that q_lim 2^a - Q has the right sign.
  const U f1 = U{1} << (c.input_bits - 1), d1 = (U{1} << c.input_bits) - 1;
  const U qfull_max = K.chord ? 3 * d1 * d1 : static_cast<U>(K.two) + 6 * f1 * (f1 - 1);
  const U qr_max = qfull_max + static_cast<U>(K.q_half);
  const int q_shift = K.qs - S.a;
  if ((q_shift >= 0 ? qr_max >> q_shift : qr_max << -q_shift) >= two62) return false;
  const U qmax = static_cast<U>(K.q_lim) << S.a;
  if (qmax >= two62) return false;
  std::int64_t rmax = 0;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    if (r.entries[i] < 0 || r.entries[i] >= (std::int64_t{1} << 32)) return false;
    if (i && (r.entries[i] < r.entries[i - 1] ||
              static_cast<U>(r.entries[i] - r.entries[i - 1]) << (32 - K.rs - S.a + S.t) >= two32))
      return false;
    rmax = std::max(rmax, r.entries[i]);
  }
  // theta2 never saturates, and its high dword times s2's fits the lanes.
  // Blinn's l does saturate (q * L(q)/q past the lobe's cut, q near 2): the
  // kernel clamps it, from a product below 2^62.
  U tmax = ((qmax * static_cast<U>(rmax) + (static_cast<U>(K.t_half) << S.a)) >> 32);
  if (tmax > static_cast<U>(K.t_max)) {
    if (!K.exp_stage || tmax >= two62) return false;
    tmax = static_cast<U>(K.t_max);
  }
  const U s2max = (U{1} << (c.s2_int + c.s2_frac)) << S.b;
  if (s2max >= (U{1} << (64 - std::max(K.k_max - 1, 2)))) return false;
  if (K.ws > 32) {  // sh tl + sl th + w_half 2^-32 + hi32(sl tl) in 64 bits; w_r < 2^62
    if (two32 * (((s2max - 1) >> 32) + (tmax >> 32) + 2) >= U{1} << 64) return false;
    if (((s2max - 1) * tmax + K.w_half) >> K.ws >= two62 || static_cast<U>(K.w_cut) >= two62) return false;
  } else {
    if ((s2max >> 32) * (tmax >> 32) >= two32) return false;                // sh th
    if ((s2max >> 32) * two32 + two32 * ((tmax >> 32) + 1) >= U{1} << 64) return false;  // sh tl + sl th
    if ((s2max * (tmax + 1)) >> 32 >= two62 || static_cast<U>(K.w_cut) >= two62) return false;  // w_r
  }
  for (std::size_t i = 0; i < ct.entries.size(); ++i) {
    if (ct.entries[i] < -(std::int64_t{1} << 31) || ct.entries[i] >= (std::int64_t{1} << 31)) return false;
    // C never rises (cos(sqrt(w)) up to w_cut), its steps times 2^(32-cs) in an unsigned dword.
    if (i && (ct.entries[i] > ct.entries[i - 1] || ct.entries[i - 1] - ct.entries[i] >= (std::int64_t{1} << K.cs)))
      return false;
  }
  if (*std::max_element(ct.entries.begin(), ct.entries.end()) > K.one) return false;  // c <= 1.0 unclamped
  if (c.c_frac > 30 || c.y_frac > 31) return false;  // c, p, y in one dword; 1.0 < 2^31
  // out before its saturation below 2^63 (coef in one or two dwords, y in
  // one); a per-pixel coef's offset (|offset| < 2^(KI+KF)) plus
  // rnd(n coef_slope) < 2^60 below 2^63 too.
  if (K.coef_w > 62 || K.os > 63) return false;
  if ((((U{1} << K.coef_w) - 1) * (U{1} << c.y_frac) + K.o_half) >> K.os >= U{1} << 63) return false;
  if (K.per_pixel_n) {
    // n < 2^ps <= 2^24 in the low dword; rnd(n slope, ps) < 2^(slope width)
    // (s2: <= 62 bits, compared with s2's largest code by a sign).
    if (K.ps < 1 || K.ps > 31) return false;
    if (c.s2_slope_fmt().width > 62 || c.coef_slope_fmt().width > 60) return false;
  }
  return true;
}

#define LFX_AVX2 __attribute__((target("avx2")))

LFX_AVX2 inline __m256i set1(std::int64_t v) { return _mm256_set1_epi64x(v); }
// a where m's sign bit is clear, b where it is set (one cheap blend per lane).
LFX_AVX2 inline __m256i sel_neg(__m256i a, __m256i b, __m256i m) {
  return _mm256_castpd_si256(
      _mm256_blendv_pd(_mm256_castsi256_pd(a), _mm256_castsi256_pd(b), _mm256_castsi256_pd(m)));
}
LFX_AVX2 inline __m256i srl(__m256i v, int s) { return _mm256_srl_epi64(v, _mm_cvtsi32_si128(s)); }
LFX_AVX2 inline __m256i sll(__m256i v, int s) { return _mm256_sll_epi64(v, _mm_cvtsi32_si128(s)); }
// The high dword of each lane in both dwords (a shuffle, not a shift).
LFX_AVX2 inline __m256i hi_both(__m256i v) { return _mm256_shuffle_epi32(v, 0xf5); }
// The high dword of each lane, zero-extended.
LFX_AVX2 inline __m256i hi32(__m256i v) { return _mm256_srli_epi64(v, 32); }
// Four table reads at the lanes' indices. Plain loads: on the AMD cores this
// was measured on they beat vpgatherqq.
LFX_AVX2 inline __m256i lookup4(const long long* t, __m256i idx) {
  alignas(32) long long i[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
  return _mm256_set_epi64x(t[i[3]], t[i[2]], t[i[1]], t[i[0]]);
}

// False (and nothing written) when a code of the block lies outside
// [-2^(B-1), 2^(B-1) - 1] or a material index is not below nm: pass 1 checks
// them (before any material look-up) as it loads the codes.
// kDefault: the kernel is kDefaultShape (k_max 5), whose shifts and
// constants the compiler then folds (immediate shifts, fewer live registers).
// kBlinn (k_max 1): stage 2 reads the L/q table, stage 4 is the exp stage:
// the 2^-f table at w's fraction, then y = rnd(c, ys + e), e = w >> wf per
// lane (variable shifts; a half of 2^(s-1), which vpsllvq makes 0 for s = 0).
template <int kKMax, bool kDefault, bool kPerPixel, bool kBlinn = false>
LFX_AVX2 bool batch_avx2(const Avx2Batch::View& A, const InputBatch& b, std::size_t base, std::size_t n,
                         std::int64_t* y, std::int64_t* out) {
  const DatapathShape& K = kDefault ? kDefaultShape : *A.K;
  const SimdShape S = kDefault ? simd_shape(kDefaultShape) : SimdShape{A.a, A.b, A.t};
  const long long *Rp = A.R, *Cp = A.C, *matp = A.mat, *coefp = A.coef;
  const std::size_t n_mat = A.n_mat;
  const __m256i zero = _mm256_setzero_si256();
  // Zero the compiler cannot see through: it would turn a blend with zero
  // (one cheap vblendvpd) into vpcmpgtq + and.
  __m256i zero_b = zero;
  __asm__("" : "+x"(zero_b));
  const __m256i two = set1(K.two), q_half = set1(K.q_half);
  // Q's clamp: q_lim (the R table's range; q_max without the range cut).
  const __m256i q_low = set1(~((std::int64_t{1} << S.a) - 1)), q_lim = set1(K.q_lim << S.a);
  const bool range_cut = K.q_lim != K.q_max;
  const int q_shift = K.qs - S.a, r_shift = K.rs + S.a;
  const __m256i r_mask = set1((std::int64_t{1} << (r_shift - S.t)) - 1);
  const bool w_wide = K.ws > 32;
  const __m256i r_half = set1(K.r_half << (32 - K.rs)), hi_mask = set1(~std::int64_t{0xffffffff});
  const __m256i t_half = set1(static_cast<std::int64_t>(K.t_half << S.a)), t_max = set1(K.t_max);
  // w's rounding constant: w_half 2^b, or w_half 2^-32 for ws > 32 (then b = 0).
  const __m256i w_half = set1(static_cast<std::int64_t>(K.ws > 32 ? K.w_half >> 32 : K.w_half << S.b));
  const __m256i w_cut = set1(K.w_cut);
  const __m256i sh_mask = set1(K.k_max > 1 ? (std::int64_t{1} << (33 - K.k_max)) - 1 : 0xffffffff);
  const __m256i c_mask = set1(K.c_mask), c_half = set1(K.c_half << (32 - K.cs));
  const __m256i one32 = _mm256_set1_epi32(static_cast<std::int32_t>(K.one));
  const __m256i p_half = set1(K.p_half), y_half = set1(K.y_half), low32 = set1(0xffffffff);
  const __m256i o_half = set1(static_cast<std::int64_t>(K.o_half)), o_max = set1(K.o_max);
  const bool coef_wide = K.coef_w > 32;  // coef * y in two halves
  const __m256i o_half_hi = set1(static_cast<std::int64_t>(K.o_half >> 32));  // os > 32: a multiple of 2^32
  const __m256i coef_top = set1(static_cast<std::int64_t>((std::uint64_t{1} << K.coef_w) - 1));
  // Three passes over the block (stages 1-2, 3-4, 5), each with short
  // dependency chains, so that many independent groups are in flight. Eight
  // samples enter as 32-bit lanes: group 2g holds the even samples of the
  // g-th eight, group 2g + 1 the odd ones (dwords moved down by a shuffle).
  constexpr std::size_t kMax = 128 / 4;
  __m256i TH[kMax], CC[kMax / 2], KF[kMax / 2];
  __m256i EX[kBlinn ? kMax : 1];  // Blinn: e per group (0 where w is 0)
  const __m256i f_mask = set1(K.f_mask);
  const __m256i sign = set1(std::numeric_limits<std::int64_t>::min());
  const std::size_t steps = n / 4;  // n <= 128, a multiple of 8
  auto ld8 = [&](const std::int32_t* p) LFX_AVX2 __attribute__((always_inline)) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  };
  // The input check: code + 2^(B-1) is in [0, 2^B) for every valid code, so
  // the OR of them all has no bit above B - 1; materials: the largest index.
  const __m256i bias = _mm256_set1_epi32(static_cast<std::int32_t>(A.code_bias));
  __m256i acc = _mm256_setzero_si256();
  __m128i macc = _mm_setzero_si128();
  // Out-of-range codes must not index past R: without the rounding shift's
  // zero top bits (q_shift <= 0), the index is masked to the table.
  const __m256i ri_mask = set1(q_shift <= 0 ? A.r_index_mask : -1);
  for (std::size_t g = 0; g < steps / 2; ++g) {
    const std::size_t at = base + 8 * g;
    const __m256i n0 = ld8(b.nx + at), n1 = ld8(b.ny + at), n2 = ld8(b.nz + at);
    const __m256i h0 = ld8(b.hx + at), h1 = ld8(b.hy + at), h2 = ld8(b.hz + at);
    acc = _mm256_or_si256(acc, _mm256_or_si256(_mm256_or_si256(_mm256_add_epi32(n0, bias), _mm256_add_epi32(n1, bias)),
                                               _mm256_add_epi32(n2, bias)));
    acc = _mm256_or_si256(acc, _mm256_or_si256(_mm256_or_si256(_mm256_add_epi32(h0, bias), _mm256_add_epi32(h1, bias)),
                                               _mm256_add_epi32(h2, bias)));
    macc = _mm_max_epu16(macc, _mm_loadu_si128(reinterpret_cast<const __m128i*>(b.material + at)));
    __m256i QF[2];
    if (K.chord) {
      // Stage 1: d_i in 32 bits (|d| < 2^B), squared from the low dwords.
      const __m256i d0 = _mm256_sub_epi32(n0, h0), d1 = _mm256_sub_epi32(n1, h1), d2 = _mm256_sub_epi32(n2, h2);
      const __m256i e0 = hi_both(d0), e1 = hi_both(d1), e2 = hi_both(d2);
      QF[0] = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(d0, d0), _mm256_mul_epi32(d1, d1)),
                               _mm256_mul_epi32(d2, d2));
      QF[1] = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(e0, e0), _mm256_mul_epi32(e1, e1)),
                               _mm256_mul_epi32(e2, e2));
    } else {
      const __m256i p0 = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(n0, h0), _mm256_mul_epi32(n1, h1)),
                                          _mm256_mul_epi32(n2, h2));
      const __m256i p1 = _mm256_add_epi64(
          _mm256_add_epi64(_mm256_mul_epi32(hi_both(n0), hi_both(h0)), _mm256_mul_epi32(hi_both(n1), hi_both(h1))),
          _mm256_mul_epi32(hi_both(n2), hi_both(h2)));
      for (int e = 0; e < 2; ++e) {
        QF[e] = _mm256_sub_epi64(two, _mm256_add_epi64(e ? p1 : p0, e ? p1 : p0));
        QF[e] = sel_neg(QF[e], zero, QF[e]);
      }
    }
    for (int e = 0; e < 2; ++e) {
      const std::size_t j = 2 * g + e;
      const __m256i qf = QF[e];
      // Sign set while the sample is not behind (t_le0) nor, with the range
      // cut, past the R table (q_hi).
      __m256i front = _mm256_sub_epi64(qf, two);
      // Q = q 2^a (q's rounding, then a zero bits), saturated (q_max) and
      // clamped to the R table's range (q_lim <= q_max): the sign of
      // q_lim 2^a - Q is set exactly when q > q_lim.
      const __m256i qr = _mm256_add_epi64(qf, q_half);
      __m256i Q = _mm256_and_si256(q_shift >= 0 ? srl(qr, q_shift) : sll(qr, -q_shift), q_low);
      const __m256i past = _mm256_sub_epi64(q_lim, Q);
      Q = sel_neg(Q, q_lim, past);
      if (range_cut) front = _mm256_andnot_si256(past, front);
      // Stage 2.
      const __m256i rp = lookup4(Rp, _mm256_and_si256(srl(Q, r_shift), ri_mask));
      const __m256i rv = _mm256_add_epi64(_mm256_and_si256(rp, hi_mask),
                                          _mm256_add_epi64(_mm256_mul_epu32(rp, _mm256_and_si256(S.t ? srl(Q, S.t) : Q, r_mask)), r_half));
      const __m256i r = hi_both(rv);
      const __m256i th = _mm256_add_epi64(_mm256_mul_epu32(hi_both(Q), r), hi32(_mm256_add_epi64(_mm256_mul_epu32(Q, r), t_half)));
      const __m256i thc = kBlinn ? sel_neg(th, t_max, _mm256_sub_epi64(t_max, th)) : th;  // Blinn: l = sat(..)
      TH[j] = _mm256_or_si256(thc, _mm256_andnot_si256(front, sign));  // theta2, and t_le0 | q_hi as the sign bit
    }
  }
  if (!_mm256_testz_si256(acc, _mm256_set1_epi32(static_cast<std::int32_t>(A.code_bad_bits))) || n_mat == 0 ||
      !_mm_testz_si128(_mm_subs_epu16(macc, _mm_set1_epi16(static_cast<short>(n_mat - 1))), _mm_set1_epi16(-1)))
    return false;
  // Per-pixel n: sign set where a per-pixel material's n code is past n_max.
  __m256i n_bad = zero;
  const __m256i n_max = set1(A.n_max), ps_half = set1(A.ps_half), low31 = set1(0x7fffffff);
  const __m256i s2_top = set1(static_cast<std::int64_t>((std::uint64_t{1} << (K.s2_w)) - 1));
  // n codes of group e (even or odd samples) zero-extended in 64-bit lanes.
  auto n_group = [&](std::size_t at, int e) LFX_AVX2 __attribute__((always_inline)) {
    if (!b.n) return zero;
    const __m256i v = ld8(reinterpret_cast<const std::int32_t*>(b.n + at));
    return e ? hi32(v) : _mm256_and_si256(v, low32);
  };
  // rnd(n slope, ps): the low dword's product, plus the high dword's (bit 63,
  // a flag, masked) shifted into place when the slope is wider.
  auto n_times = [&](__m256i n, __m256i slope, bool wide) LFX_AVX2 __attribute__((always_inline)) {
    __m256i v = srl(_mm256_add_epi64(_mm256_mul_epu32(n, slope), ps_half), K.ps);
    if (wide) v = _mm256_add_epi64(v, sll(_mm256_mul_epu32(n, _mm256_and_si256(hi32(slope), low31)), 32 - K.ps));
    return v;
  };
  const long long *s2sp = A.s2_slope, *cslp = A.coef_slope;
  for (std::size_t g = 0; g < steps / 2; ++g) {
    __m256i CVs[2], MH[2], OK[2];
    for (int e = 0; e < 2; ++e) {
    const std::size_t j = 2 * g + e;
    const std::uint16_t* mi = b.material + base + 8 * g + e;  // every other sample
    __m256i mat = _mm256_set_epi64x(matp[mi[6]], matp[mi[4]], matp[mi[2]], matp[mi[0]]);
    if constexpr (kPerPixel) {
      const __m256i sl = _mm256_set_epi64x(s2sp[mi[6]], s2sp[mi[4]], s2sp[mi[2]], s2sp[mi[0]]);
      const __m256i nv = n_group(base + 8 * g, e);
      n_bad = _mm256_or_si256(n_bad, _mm256_and_si256(_mm256_sub_epi64(n_max, nv), sl));
      __m256i s2 = n_times(nv, sl, A.s2_slope_wide);
      s2 = sel_neg(s2, s2_top, _mm256_sub_epi64(s2_top, s2));
      mat = _mm256_add_epi64(mat, sll(s2, S.b));
    }
    // Stage 3.
    const __m256i th = _mm256_andnot_si256(sign, TH[j]);
    const __m256i mhi = hi_both(mat);  // the k flags at the top of both dwords
    const __m256i thh = hi_both(th), sh = _mm256_and_si256(mhi, sh_mask);
    const __m256i M = _mm256_add_epi64(_mm256_mul_epu32(sh, th), _mm256_mul_epu32(mat, thh));
    __m256i wr;
    if (w_wide) {
      const __m256i L = _mm256_add_epi64(_mm256_add_epi64(M, w_half), hi32(_mm256_mul_epu32(mat, th)));
      wr = _mm256_add_epi64(sll(_mm256_mul_epu32(sh, thh), 64 - K.ws), srl(L, K.ws - 32));
    } else {
      const __m256i H = _mm256_mul_epu32(sh, thh);
      wr = _mm256_add_epi64(_mm256_add_epi64(_mm256_bslli_epi128(H, 4), M),
                            hi32(_mm256_add_epi64(_mm256_mul_epu32(mat, th), w_half)));
    }
    const __m256i live = _mm256_sub_epi64(wr, w_cut);  // sign set: not cut
    OK[e] = _mm256_andnot_si256(TH[j], live);  // sign set: neither behind nor cut
    const __m256i w = sel_neg(zero_b, wr, live);
    // Stage 4 up to the interpolation: c_i in the high dword (Blinn: the
    // table at w's fraction f; f_c is w's low cs bits either way).
    const __m256i cp = lookup4(Cp, srl(kBlinn ? _mm256_and_si256(w, f_mask) : w, K.cs));
    if constexpr (kBlinn) EX[j] = srl(w, K.wf);
    CVs[e] = _mm256_sub_epi64(_mm256_add_epi64(_mm256_and_si256(cp, hi_mask), c_half),
                              _mm256_mul_epu32(cp, _mm256_and_si256(w, c_mask)));
    MH[e] = mhi;
    }
    // Both groups side by side as dwords, {even group's, odd group's} in each
    // lane: CC = c (clamped; 0 where y is 0: c = 0 gives y = 0 exactly),
    // KF = the k flags.
    const __m256i okc = _mm256_blend_epi32(hi_both(OK[0]), OK[1], 0xaa);
    const __m256i cc = _mm256_castps_si256(_mm256_blendv_ps(  // per dword, by each dword's sign
        _mm256_castsi256_ps(zero_b), _mm256_castsi256_ps(_mm256_blend_epi32(hi32(CVs[0]), CVs[1], 0xaa)),
        _mm256_castsi256_ps(okc)));
    // C never exceeds 1.0 (simd_fits() checks it): the clamp is from below only.
    CC[g] = _mm256_max_epi32(cc, zero);
    KF[g] = _mm256_blend_epi32(MH[0], MH[1], 0xaa);
  }
  if (kPerPixel && _mm256_movemask_pd(_mm256_castsi256_pd(n_bad))) return false;
  // Even and odd lanes back in sample order: {0 2 4 6}, {1 3 5 7} -> {0 1 2 3}, {4 5 6 7}.
  auto store8 = [&](std::int64_t* dst, __m256i ev, __m256i od) LFX_AVX2 __attribute__((always_inline)) {
    const __m256i lo = _mm256_unpacklo_epi64(ev, od), hi = _mm256_unpackhi_epi64(ev, od);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), _mm256_permute2x128_si256(lo, hi, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 4), _mm256_permute2x128_si256(lo, hi, 0x31));
  };
  for (std::size_t g = 0; g < steps / 2; ++g) {
    const std::size_t at = base + 8 * g;
    __m256i YY[2];
    if constexpr (kKMax > 1) {
      // Both groups' c (clamped) and k flags side by side as dwords: {even
      // group's, odd group's} in each lane, so that one blend picks both
      // groups' multipliers (c while j <= k, else 1.0) and one add moves both
      // flags on; the odd group's multiplier is then a shuffle away.
      const __m256i cc = CC[g];
      __m256i kf = KF[g];
      __m256i pe = cc, po = hi_both(cc);  // vpmuludq reads the low dword
#pragma GCC unroll 16
      for (int jj = 2; jj <= kKMax; ++jj) {
        const __m256i m = _mm256_castps_si256(
            _mm256_blendv_ps(_mm256_castsi256_ps(one32), _mm256_castsi256_ps(cc), _mm256_castsi256_ps(kf)));
        pe = srl(_mm256_add_epi64(_mm256_mul_epu32(pe, m), p_half), K.pf);
        po = srl(_mm256_add_epi64(_mm256_mul_epu32(po, hi_both(m)), p_half), K.pf);
        kf = _mm256_add_epi32(kf, kf);
      }
      YY[0] = srl(_mm256_add_epi64(pe, y_half), K.ys);
      YY[1] = srl(_mm256_add_epi64(po, y_half), K.ys);
    } else if constexpr (kBlinn) {
      const __m256i ys = set1(K.ys), one64 = set1(1);
      for (int e = 0; e < 2; ++e) {
        const __m256i sh = _mm256_add_epi64(EX[2 * g + e], ys);
        const __m256i half = K.half_up ? _mm256_sllv_epi64(one64, _mm256_sub_epi64(sh, one64)) : zero;
        YY[e] = _mm256_srlv_epi64(_mm256_add_epi64(e ? hi32(CC[g]) : _mm256_and_si256(CC[g], low32), half), sh);
      }
    } else {
      YY[0] = srl(_mm256_add_epi64(_mm256_and_si256(CC[g], low32), y_half), K.ys);
      YY[1] = srl(_mm256_add_epi64(hi32(CC[g]), y_half), K.ys);
    }
    store8(y + at, YY[0], YY[1]);
    if (out) {
      __m256i O[2] = {zero, zero};
      if (K.normalise) {
        for (int e = 0; e < 2; ++e) {
          const std::uint16_t* mi = b.material + at + e;
          __m256i cf = _mm256_set_epi64x(coefp[mi[6]], coefp[mi[4]], coefp[mi[2]], coefp[mi[0]]);
          if constexpr (kPerPixel) {  // coef = clamp(rnd(n coef_slope) + offset, 0, coef's largest)
            const __m256i sl = _mm256_set_epi64x(cslp[mi[6]], cslp[mi[4]], cslp[mi[2]], cslp[mi[0]]);
            __m256i cv = _mm256_add_epi64(n_times(n_group(at, e), sl, A.coef_slope_wide), cf);
            cv = sel_neg(cv, zero, cv);
            cf = sel_neg(cv, coef_top, _mm256_sub_epi64(coef_top, cv));
          }
          const __m256i lo = _mm256_mul_epu32(cf, YY[e]);
          __m256i o;
          if (!coef_wide) {
            o = srl(_mm256_add_epi64(lo, o_half), K.os);
          } else {
            const __m256i hi = _mm256_mul_epu32(hi32(cf), YY[e]);
            o = K.os <= 32 ? _mm256_add_epi64(sll(hi, 32 - K.os), srl(_mm256_add_epi64(lo, o_half), K.os))
                           : srl(_mm256_add_epi64(_mm256_add_epi64(hi, o_half_hi), hi32(lo)), K.os - 32);
          }
          O[e] = sel_neg(o, o_max, _mm256_sub_epi64(o_max, o));
        }
      }
      store8(out + at, O[0], O[1]);
    }
  }
  return true;
}

// A lut unit: stage 1 and q in 64-bit lanes, then the material's table
// (base + i_r, a scalar read per lane) and y_full = T0 - ceil((D f - r_half) /
// 2^rs) with D = T0 - T1 >= 0 (the table never rises), all logical shifts.
// The codes and materials are checked before any look-up.
LFX_AVX2 bool batch_avx2_lut(const Avx2Batch::View& A, const InputBatch& b, std::size_t base, std::size_t n,
                             std::int64_t* y, std::int64_t* out) {
  const DatapathShape& K = *A.K;
  const __m256i bias = _mm256_set1_epi32(static_cast<std::int32_t>(A.code_bias));
  __m256i acc = _mm256_setzero_si256();
  std::uint16_t mmax = 0;
  const std::int32_t* c6[6] = {b.nx, b.ny, b.nz, b.hx, b.hy, b.hz};
  for (std::size_t g = 0; g < n; g += 8)
    for (const std::int32_t* p : c6)
      acc = _mm256_or_si256(acc, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + base + g)), bias));
  for (std::size_t i = 0; i < n; ++i) mmax = std::max(mmax, b.material[base + i]);
  if (!_mm256_testz_si256(acc, _mm256_set1_epi32(static_cast<std::int32_t>(A.code_bad_bits))) || mmax >= A.n_mat)
    return false;
  const __m256i zero = _mm256_setzero_si256(), two = set1(K.two), q_half = set1(K.q_half);
  const __m256i q_max = set1(K.q_max), q_lim = set1(K.q_lim), r_mask = set1(K.r_mask);
  const __m256i r_up = set1((std::int64_t{1} << K.rs) - 1 - K.r_half), y_half = set1(K.ys > 0 ? K.y_half : 0);
  const __m256i o_half = set1(static_cast<std::int64_t>(K.o_half)), o_max = set1(K.o_max);
  const __m256i two_m1 = set1(K.two - 1);
  const long long *T = A.R, *matp = A.mat, *coefp = A.coef;
  for (std::size_t g = 0; g < n; g += 4) {
    const std::size_t at = base + g;
    auto ld4 = [&](const std::int32_t* p) LFX_AVX2 __attribute__((always_inline)) {
      return _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + at)));
    };
    const __m256i n0 = ld4(b.nx), n1 = ld4(b.ny), n2 = ld4(b.nz), h0 = ld4(b.hx), h1 = ld4(b.hy), h2 = ld4(b.hz);
    __m256i qf;
    if (K.chord) {
      const __m256i d0 = _mm256_sub_epi64(n0, h0), d1 = _mm256_sub_epi64(n1, h1), d2 = _mm256_sub_epi64(n2, h2);
      qf = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(d0, d0), _mm256_mul_epi32(d1, d1)), _mm256_mul_epi32(d2, d2));
    } else {
      const __m256i p = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(n0, h0), _mm256_mul_epi32(n1, h1)),
                                         _mm256_mul_epi32(n2, h2));
      qf = _mm256_sub_epi64(two, _mm256_add_epi64(p, p));
      qf = sel_neg(qf, zero, qf);
    }
    const __m256i le0 = _mm256_cmpgt_epi64(qf, two_m1);  // qf >= two
    const __m256i qr = _mm256_add_epi64(qf, q_half);
    __m256i q = K.qs >= 0 ? srl(qr, K.qs) : sll(qf, -K.qs);
    q = sel_neg(q, q_max, _mm256_cmpgt_epi64(q, q_max));
    const __m256i hi = _mm256_cmpgt_epi64(q, q_lim);
    q = sel_neg(q, q_lim, hi);
    const __m256i dead = _mm256_or_si256(le0, hi);
    alignas(32) long long qi[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(qi), srl(q, K.rs));
    const std::uint16_t* mi = b.material + at;
    const __m256i t0 = _mm256_set_epi64x(T[matp[mi[3]] + qi[3]], T[matp[mi[2]] + qi[2]], T[matp[mi[1]] + qi[1]],
                                         T[matp[mi[0]] + qi[0]]);
    const __m256i t1 = _mm256_set_epi64x(T[matp[mi[3]] + qi[3] + 1], T[matp[mi[2]] + qi[2] + 1],
                                         T[matp[mi[1]] + qi[1] + 1], T[matp[mi[0]] + qi[0] + 1]);
    const __m256i dn = _mm256_mul_epu32(_mm256_sub_epi64(t0, t1), _mm256_and_si256(q, r_mask));
    const __m256i yf = _mm256_sub_epi64(t0, srl(_mm256_add_epi64(dn, r_up), K.rs));
    const __m256i yv = _mm256_andnot_si256(dead, srl(_mm256_add_epi64(yf, y_half), K.ys));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(y + at), yv);
    if (out) {
      __m256i o = zero;
      if (K.normalise) {
        const __m256i cf = _mm256_set_epi64x(coefp[mi[3]], coefp[mi[2]], coefp[mi[1]], coefp[mi[0]]);
        o = srl(_mm256_add_epi64(_mm256_mul_epu32(cf, yv), o_half), K.os);
        o = sel_neg(o, o_max, _mm256_cmpgt_epi64(o, o_max));
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + at), o);
    }
  }
  return true;
}

// batch_avx2 for a k_max of 1..16 (simd_fits() checks the range).
template <int... I>
Avx2Batch::Fn batch_avx2_pick(int k_max, bool per_pixel, std::integer_sequence<int, I...>) {
  static constexpr Avx2Batch::Fn fixed[] = {&batch_avx2<I + 1, false, false>...};
  static constexpr Avx2Batch::Fn pixel[] = {&batch_avx2<I + 1, false, true>...};
  return (per_pixel ? pixel : fixed)[k_max - 1];
}

}  // namespace

#undef LFX_AVX2

std::optional<Avx2Batch> Avx2Batch::make(const DatapathShape& shape, const UnitConfig& cfg, const Table& r,
                                         const Table& c) {
  if (!simd_fits(shape, cfg, r, c)) return std::nullopt;
  Avx2Batch A;
  A.K_ = shape;
  const SimdShape S = simd_shape(shape);
  A.a_ = S.a;
  A.b_ = S.b;
  A.t_ = S.t;
  A.code_bias_ = std::uint32_t{1} << (cfg.input_bits - 1);
  A.code_bad_bits_ = ~((std::uint32_t{1} << cfg.input_bits) - 1);
  if (shape.table_lobe)
    A.fn_ = &batch_avx2_lut;
  else if (shape.exp_stage)
    A.fn_ = shape.per_pixel_n ? &batch_avx2<1, false, true, true> : &batch_avx2<1, false, false, true>;
  else
    A.fn_ = same_datapath(shape, kDefaultShape)
                ? &batch_avx2<kDefaultShape.k_max, true, false>
                : batch_avx2_pick(shape.k_max, shape.per_pixel_n, std::make_integer_sequence<int, 16>{});
  A.n_max_ = cfg.per_pixel_n ? cfg.n_fmt().max_raw() : 0;
  A.ps_half_ = shape.half_up ? std::int64_t{1} << (shape.ps - 1) : 0;
  A.s2_slope_wide_ = cfg.s2_slope_fmt().width > 32;
  A.coef_slope_wide_ = cfg.coef_slope_fmt().width > 32;
  const int rsh = 32 - shape.rs - S.a + S.t, csh = 32 - shape.cs;
  if (shape.table_lobe) A.r_pair_ = r.entries;  // the tables as they are (the kernel reads T[a], T[a + 1])
  for (std::size_t i = 0; !shape.table_lobe && i + 1 < r.entries.size(); ++i)
    A.r_pair_.push_back((r.entries[i] << 32) | ((r.entries[i + 1] - r.entries[i]) << rsh));
  for (std::size_t i = 0; i + 1 < c.entries.size(); ++i)
    A.c_pair_.push_back(static_cast<std::int64_t>(
        (static_cast<std::uint64_t>(c.entries[i]) << 32) |
        static_cast<std::uint32_t>((c.entries[i] - c.entries[i + 1]) * (std::int64_t{1} << csh))));
  return A;
}

void Avx2Batch::add_material(const MaterialConsts& m) {
  // {k flags, s2 2^b}: bit j of the flags, from the top, is set when j + 2 <= k.
  // A per-pixel material's s2 field is 0: pass 2 adds rnd(n s2_slope) to it.
  std::uint64_t e = K_.table_lobe ? static_cast<std::uint64_t>(m.s2)  // lut: the table's base
                           : static_cast<std::uint64_t>(m.per_pixel ? 0 : m.s2) << b_;
  for (int j = 2; j <= K_.k_max; ++j)
    if (j <= m.k) e |= std::uint64_t{1} << (63 - (j - 2));
  mat_s2k_.push_back(static_cast<std::int64_t>(e));
  mat_coef_.push_back(m.per_pixel ? m.coef_offset : m.coef);
  if (K_.per_pixel_n) {
    mat_s2_slope_.push_back(
        m.per_pixel ? static_cast<std::int64_t>(static_cast<std::uint64_t>(m.s2_slope) | (std::uint64_t{1} << 63)) : 0);
    mat_coef_slope_.push_back(m.per_pixel ? m.coef_slope : 0);
  }
}

bool Avx2Batch::run(const InputBatch& b, std::size_t base, std::size_t n, std::int64_t* y,
                    std::int64_t* out) const {
  const View v{&K_,
               a_,
               b_,
               t_,
               reinterpret_cast<const long long*>(r_pair_.data()),
               reinterpret_cast<const long long*>(c_pair_.data()),
               reinterpret_cast<const long long*>(mat_s2k_.data()),
               reinterpret_cast<const long long*>(mat_coef_.data()),
               static_cast<std::int64_t>(r_pair_.size()) - 1,
               code_bias_,
               code_bad_bits_,
               mat_coef_.size(),
               reinterpret_cast<const long long*>(mat_s2_slope_.data()),
               reinterpret_cast<const long long*>(mat_coef_slope_.data()),
               n_max_,
               ps_half_,
               s2_slope_wide_,
               coef_slope_wide_};
  return fn_(v, b, base, n, y, out);
}

}  // namespace lobefx::detail
