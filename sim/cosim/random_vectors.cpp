#include "random_vectors.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "cosim.hpp"

namespace lobefx::cosim {
namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kM1 = 0xbf58476d1ce4e5b9ULL, kM2 = 0x94d049bb133111ebULL;
constexpr int kWords = 6;      // random words per vector (of the 8 its counter range holds)
constexpr std::size_t kChunk = 64;

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2, kQuarterPi = kPi / 4, kInvTwoPi = 1 / (2 * kPi);
constexpr double kSqrtHalf = 0.70710678118654752440;
// Taylor coefficients of sin and cos on [-pi/4, pi/4] (error < 1e-11).
constexpr double S3 = -1.0 / 6, S5 = 1.0 / 120, S7 = -1.0 / 5040, S9 = 1.0 / 362880, S11 = -1.0 / 39916800;
constexpr double C2 = -1.0 / 2, C4 = 1.0 / 24, C6 = -1.0 / 720, C8 = 1.0 / 40320, C10 = -1.0 / 3628800,
                 C12 = 1.0 / 479001600;
// t + kRound rounds t to an integer (half to even) for |t| < 2^51; its bits
// less kRound's are that integer.
constexpr double kRound = 6755399441055744.0;  // 2^52 + 2^51
const std::int64_t kRoundBits = std::bit_cast<std::int64_t>(kRound);

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * kM1;
  z = (z ^ (z >> 27)) * kM2;
  return z ^ (z >> 31);
}

// [0, 1) from the top 52 bits of w.
inline double unit_of(std::uint64_t w) {
  return std::bit_cast<double>((w >> 12) | 0x3ff0000000000000ULL) - 1.0;
}

// cos and sin of 2 pi u for u in [0, 1): the quadrant, then the polynomials
// on [-pi/4, pi/4] about the quadrant's middle.
inline void sincos_turn(double u, double& c, double& s) {
  const double v = u * 4.0;
  const double q = std::floor(v);
  const double f = v - q;
  const double t = f * kHalfPi - kQuarterPi;
  const double t2 = t * t;
  const double st = t * (1.0 + t2 * (S3 + t2 * (S5 + t2 * (S7 + t2 * (S9 + t2 * S11)))));
  const double ct = 1.0 + t2 * (C2 + t2 * (C4 + t2 * (C6 + t2 * (C8 + t2 * (C10 + t2 * C12)))));
  const double s0 = (st + ct) * kSqrtHalf, c0 = (ct - st) * kSqrtHalf;
  const bool swap = q == 1.0 || q == 3.0, neg_c = q == 1.0 || q == 2.0, neg_s = q >= 2.0;
  const double cc = swap ? s0 : c0, ss = swap ? c0 : s0;
  c = neg_c ? -cc : cc;
  s = neg_s ? -ss : ss;
}

// One chunk's words and the per-vector values drawn from them.
struct Chunk {
  std::uint64_t w[kWords][kChunk];
  std::uint64_t mat[kChunk], kind[kChunk];
  std::uint32_t n[kChunk];
  double xs[kChunk];  // x = xs * u_x
};

// The codes of one vector (lane l of the chunk): raw codes from words 2..4
// (kind < 10), else N and H from the angles, rounded and saturated.
inline void codes_scalar(const Chunk& ch, std::size_t l, double scale, double lo, double hi, std::int64_t c_min,
                         std::uint64_t c_span, const VectorsSoA& out, double* t_out) {
  if (ch.kind[l] < 10) {  // the six 32-bit halves of words 2..4, high half first
    for (int j = 0; j < 6; ++j) {
      const std::uint64_t w = ch.w[2 + j / 2][l];
      const std::uint64_t h = j % 2 ? (w & 0xffffffffULL) : (w >> 32);
      out.c[j][l] = static_cast<std::int32_t>(c_min + static_cast<std::int64_t>((h * c_span) >> 32));
      if (t_out) t_out[j * kChunk + l] = 0;
    }
    return;
  }
  const double z = unit_of(ch.w[2][l]) * 2.0 - 1.0;
  const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
  double cp, sp;
  sincos_turn(unit_of(ch.w[3][l]), cp, sp);
  const double nx = rxy * cp, ny = rxy * sp, nz = z;
  // An orthonormal basis of N's tangent plane (Duff et al. 2017).
  const double sg = nz >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sg + nz);
  const double b = (nx * ny) * a;
  const double b1x = 1.0 + ((sg * nx) * nx) * a, b1y = sg * b, b1z = -(sg * nx);
  const double b2x = b, b2y = sg + (ny * ny) * a, b2z = -ny;
  double cq, sq;
  sincos_turn(unit_of(ch.w[4][l]), cq, sq);
  const double px = cq * b1x + sq * b2x, py = cq * b1y + sq * b2y, pz = cq * b1z + sq * b2z;
  const double x = ch.xs[l] * unit_of(ch.w[5][l]);
  double cx, sx;
  sincos_turn(x * kInvTwoPi, cx, sx);
  const double comp[6] = {nx, ny, nz, cx * nx + sx * px, cx * ny + sx * py, cx * nz + sx * pz};
  for (int j = 0; j < 6; ++j) {
    const double t = std::min(std::max(comp[j] * scale, lo), hi);
    out.c[j][l] = static_cast<std::int32_t>(std::bit_cast<std::int64_t>(t + kRound) - kRoundBits);
    if (t_out) t_out[j * kChunk + l] = t;
  }
}

#define LFX_AVX2 __attribute__((target("avx2")))

LFX_AVX2 inline __m256i mul64c(__m256i a, std::uint64_t c) {
  const __m256i clo = _mm256_set1_epi64x(static_cast<long long>(c & 0xffffffffULL));
  const __m256i chi = _mm256_set1_epi64x(static_cast<long long>(c >> 32));
  const __m256i lo = _mm256_mul_epu32(a, clo);
  const __m256i t1 = _mm256_mul_epu32(_mm256_srli_epi64(a, 32), clo);
  const __m256i t2 = _mm256_mul_epu32(a, chi);
  return _mm256_add_epi64(lo, _mm256_slli_epi64(_mm256_add_epi64(t1, t2), 32));
}

LFX_AVX2 inline __m256i mix64_4(__m256i z) {
  z = mul64c(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), kM1);
  z = mul64c(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), kM2);
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}

LFX_AVX2 inline __m256d unit_of4(__m256i w) {
  const __m256i bits = _mm256_or_si256(_mm256_srli_epi64(w, 12), _mm256_set1_epi64x(0x3ff0000000000000LL));
  return _mm256_sub_pd(_mm256_castsi256_pd(bits), _mm256_set1_pd(1.0));
}

LFX_AVX2 inline __m256d neg_if(__m256d v, __m256d mask) {
  return _mm256_xor_pd(v, _mm256_and_pd(mask, _mm256_set1_pd(-0.0)));
}

LFX_AVX2 inline void sincos_turn4(__m256d u, __m256d& c, __m256d& s) {
  const __m256d v = _mm256_mul_pd(u, _mm256_set1_pd(4.0));
  const __m256d q = _mm256_floor_pd(v);
  const __m256d f = _mm256_sub_pd(v, q);
  const __m256d t = _mm256_sub_pd(_mm256_mul_pd(f, _mm256_set1_pd(kHalfPi)), _mm256_set1_pd(kQuarterPi));
  const __m256d t2 = _mm256_mul_pd(t, t);
  // Horner as in sincos_turn, innermost first, the same operations in the same order.
  __m256d ps = _mm256_mul_pd(t2, _mm256_set1_pd(S11));
  ps = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(S9), ps));
  ps = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(S7), ps));
  ps = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(S5), ps));
  ps = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(S3), ps));
  const __m256d st = _mm256_mul_pd(t, _mm256_add_pd(_mm256_set1_pd(1.0), ps));
  __m256d pc = _mm256_mul_pd(t2, _mm256_set1_pd(C12));
  pc = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(C10), pc));
  pc = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(C8), pc));
  pc = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(C6), pc));
  pc = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(C4), pc));
  pc = _mm256_mul_pd(t2, _mm256_add_pd(_mm256_set1_pd(C2), pc));
  const __m256d ct = _mm256_add_pd(_mm256_set1_pd(1.0), pc);
  const __m256d k = _mm256_set1_pd(kSqrtHalf);
  const __m256d s0 = _mm256_mul_pd(_mm256_add_pd(st, ct), k), c0 = _mm256_mul_pd(_mm256_sub_pd(ct, st), k);
  const __m256d one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0), three = _mm256_set1_pd(3.0);
  const __m256d is1 = _mm256_cmp_pd(q, one, _CMP_EQ_OQ), is2 = _mm256_cmp_pd(q, two, _CMP_EQ_OQ);
  const __m256d is3 = _mm256_cmp_pd(q, three, _CMP_EQ_OQ), ge2 = _mm256_cmp_pd(q, two, _CMP_GE_OQ);
  const __m256d swap = _mm256_or_pd(is1, is3), neg_c = _mm256_or_pd(is1, is2);
  c = neg_if(_mm256_blendv_pd(c0, s0, swap), neg_c);
  s = neg_if(_mm256_blendv_pd(s0, c0, swap), ge2);
}

// codes_scalar for lanes l .. l + 3 of a chunk.
LFX_AVX2 void codes4(const Chunk& ch, std::size_t l, double scale, double lo, double hi, std::int64_t c_min,
                     std::uint64_t c_span, const VectorsSoA& out, double* t_out) {
#define LFX_WORD(j) _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&ch.w[j][l]))
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d z = _mm256_sub_pd(_mm256_mul_pd(unit_of4(LFX_WORD(2)), _mm256_set1_pd(2.0)), one);
  const __m256d rxy = _mm256_sqrt_pd(_mm256_max_pd(zero, _mm256_sub_pd(one, _mm256_mul_pd(z, z))));
  __m256d cp, sp;
  sincos_turn4(unit_of4(LFX_WORD(3)), cp, sp);
  const __m256d nx = _mm256_mul_pd(rxy, cp), ny = _mm256_mul_pd(rxy, sp), nz = z;
  const __m256d sg = _mm256_blendv_pd(_mm256_set1_pd(-1.0), one, _mm256_cmp_pd(nz, zero, _CMP_GE_OQ));
  const __m256d a = _mm256_div_pd(_mm256_set1_pd(-1.0), _mm256_add_pd(sg, nz));
  const __m256d b = _mm256_mul_pd(_mm256_mul_pd(nx, ny), a);
  const __m256d sgnx = _mm256_mul_pd(sg, nx);
  const __m256d b1x = _mm256_add_pd(one, _mm256_mul_pd(_mm256_mul_pd(sgnx, nx), a));
  const __m256d b1y = _mm256_mul_pd(sg, b);
  const __m256d b1z = _mm256_xor_pd(sgnx, _mm256_set1_pd(-0.0));
  const __m256d b2x = b;
  const __m256d b2y = _mm256_add_pd(sg, _mm256_mul_pd(_mm256_mul_pd(ny, ny), a));
  const __m256d b2z = _mm256_xor_pd(ny, _mm256_set1_pd(-0.0));
  __m256d cq, sq;
  sincos_turn4(unit_of4(LFX_WORD(4)), cq, sq);
  const __m256d px = _mm256_add_pd(_mm256_mul_pd(cq, b1x), _mm256_mul_pd(sq, b2x));
  const __m256d py = _mm256_add_pd(_mm256_mul_pd(cq, b1y), _mm256_mul_pd(sq, b2y));
  const __m256d pz = _mm256_add_pd(_mm256_mul_pd(cq, b1z), _mm256_mul_pd(sq, b2z));
  const __m256d x = _mm256_mul_pd(_mm256_loadu_pd(&ch.xs[l]), unit_of4(LFX_WORD(5)));
  __m256d cx, sx;
  sincos_turn4(_mm256_mul_pd(x, _mm256_set1_pd(kInvTwoPi)), cx, sx);
  const __m256d comp[6] = {nx,
                           ny,
                           nz,
                           _mm256_add_pd(_mm256_mul_pd(cx, nx), _mm256_mul_pd(sx, px)),
                           _mm256_add_pd(_mm256_mul_pd(cx, ny), _mm256_mul_pd(sx, py)),
                           _mm256_add_pd(_mm256_mul_pd(cx, nz), _mm256_mul_pd(sx, pz))};
  const __m256d vs = _mm256_set1_pd(scale), vlo = _mm256_set1_pd(lo), vhi = _mm256_set1_pd(hi);
  const __m256d rnd = _mm256_set1_pd(kRound);
  const __m256i rbits = _mm256_set1_epi64x(kRoundBits);
  const __m256i raw = _mm256_cmpgt_epi64(_mm256_set1_epi64x(10),
                                         _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&ch.kind[l])));
  const __m256i span = _mm256_set1_epi64x(static_cast<long long>(c_span));
  const __m256i cmin = _mm256_set1_epi64x(c_min);
  const __m256i pack = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  for (int j = 0; j < 6; ++j) {
    // std::min(std::max(v, lo), hi): max_pd(v, lo) is v unless v < lo, min_pd likewise.
    const __m256d t = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(comp[j], vs), vlo), vhi);
    const __m256i c = _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(t, rnd)), rbits);
    const __m256i w = LFX_WORD(2 + j / 2);
    const __m256i h = j % 2 ? w : _mm256_srli_epi64(w, 32);  // mul_epu32 takes the low 32 bits
    const __m256i r = _mm256_add_epi64(cmin, _mm256_srli_epi64(_mm256_mul_epu32(h, span), 32));
    const __m256i v = _mm256_blendv_epi8(c, r, raw);
    if (t_out)  // (tests: the doubles before rounding, 0 for raw codes)
      _mm256_storeu_pd(t_out + j * kChunk + l, _mm256_andnot_pd(_mm256_castsi256_pd(raw), t));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.c[j] + l),
                     _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(v, pack)));
  }
#undef LFX_WORD
}

// Material, kind and x's scale of lanes l .. l + 3, for a unit without per-pixel materials.
LFX_AVX2 void draw4(Chunk& ch, std::size_t l, std::uint32_t n_mat, const double* g) {
  const __m256i w0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&ch.w[0][l]));
  const __m256i mat = _mm256_srli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(w0, 32), _mm256_set1_epi64x(n_mat)), 32);
  const __m256i kind = _mm256_srli_epi64(_mm256_mul_epu32(w0, _mm256_set1_epi64x(100)), 32);
  const __m256d gm = _mm256_i64gather_pd(g, mat, 8);
  const __m256d near0 = _mm256_mul_pd(gm, _mm256_set1_pd(1e-3)), lobe = _mm256_mul_pd(_mm256_set1_pd(1.25), gm);
  const __m256d lt25 = _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(25), kind));
  const __m256d lt30 = _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(30), kind));
  const __m256d xs = _mm256_blendv_pd(_mm256_blendv_pd(lobe, near0, lt30), _mm256_set1_pd(kPi), lt25);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(&ch.mat[l]), mat);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(&ch.kind[l]), kind);
  _mm256_storeu_pd(&ch.xs[l], xs);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&ch.n[l]), _mm_setzero_si128());
}

LFX_AVX2 void words4(Chunk& ch, std::size_t l, std::uint64_t base) {
  // Lanes l .. l + 3: counters base + 8 G (lane), + (j + 1) G for word j.
  const __m256i b = _mm256_add_epi64(
      _mm256_set1_epi64x(static_cast<long long>(base)),
      _mm256_set_epi64x(static_cast<long long>(24 * kGolden), static_cast<long long>(16 * kGolden),
                        static_cast<long long>(8 * kGolden), 0));
  for (int j = 0; j < kWords; ++j) {
    const __m256i s = _mm256_add_epi64(b, _mm256_set1_epi64x(static_cast<long long>((j + 1) * kGolden)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(&ch.w[j][l]), mix64_4(s));
  }
}

// The AVX-512 path: the AVX2 path's operations 8 lanes at a time (vmaxpd,
// vminpd, the blends and the 64-bit products mean the same), so the same bits.
// AVX-512 brings FMA, and GCC contracts a * b + c into one rounding unless
// told not to (tested: it changes the last bit).
#define LFX_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl"), optimize("fp-contract=off")))
// GCC 12's AVX-512 headers pass _mm512_undefined_* as the unused merge source
// of unmasked intrinsics, which -Wuninitialized reports (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

LFX_AVX512 inline __m512i mix64_8(__m512i z) {
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 30)), _mm512_set1_epi64(static_cast<long long>(kM1)));
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 27)), _mm512_set1_epi64(static_cast<long long>(kM2)));
  return _mm512_xor_si512(z, _mm512_srli_epi64(z, 31));
}

LFX_AVX512 inline __m512d unit_of8(__m512i w) {
  const __m512i bits = _mm512_or_si512(_mm512_srli_epi64(w, 12), _mm512_set1_epi64(0x3ff0000000000000LL));
  return _mm512_sub_pd(_mm512_castsi512_pd(bits), _mm512_set1_pd(1.0));
}

LFX_AVX512 inline __m512d neg_if8(__m512d v, __mmask8 m) {
  return _mm512_mask_xor_pd(v, m, v, _mm512_set1_pd(-0.0));
}

LFX_AVX512 inline void sincos_turn8(__m512d u, __m512d& c, __m512d& s) {
  const __m512d v = _mm512_mul_pd(u, _mm512_set1_pd(4.0));
  const __m512d q = _mm512_roundscale_pd(v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  const __m512d f = _mm512_sub_pd(v, q);
  const __m512d t = _mm512_sub_pd(_mm512_mul_pd(f, _mm512_set1_pd(kHalfPi)), _mm512_set1_pd(kQuarterPi));
  const __m512d t2 = _mm512_mul_pd(t, t);
  __m512d ps = _mm512_mul_pd(t2, _mm512_set1_pd(S11));
  ps = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(S9), ps));
  ps = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(S7), ps));
  ps = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(S5), ps));
  ps = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(S3), ps));
  const __m512d st = _mm512_mul_pd(t, _mm512_add_pd(_mm512_set1_pd(1.0), ps));
  __m512d pc = _mm512_mul_pd(t2, _mm512_set1_pd(C12));
  pc = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(C10), pc));
  pc = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(C8), pc));
  pc = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(C6), pc));
  pc = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(C4), pc));
  pc = _mm512_mul_pd(t2, _mm512_add_pd(_mm512_set1_pd(C2), pc));
  const __m512d ct = _mm512_add_pd(_mm512_set1_pd(1.0), pc);
  const __m512d k = _mm512_set1_pd(kSqrtHalf);
  const __m512d s0 = _mm512_mul_pd(_mm512_add_pd(st, ct), k), c0 = _mm512_mul_pd(_mm512_sub_pd(ct, st), k);
  const __mmask8 is1 = _mm512_cmp_pd_mask(q, _mm512_set1_pd(1.0), _CMP_EQ_OQ);
  const __mmask8 is2 = _mm512_cmp_pd_mask(q, _mm512_set1_pd(2.0), _CMP_EQ_OQ);
  const __mmask8 is3 = _mm512_cmp_pd_mask(q, _mm512_set1_pd(3.0), _CMP_EQ_OQ);
  const __mmask8 ge2 = _mm512_cmp_pd_mask(q, _mm512_set1_pd(2.0), _CMP_GE_OQ);
  const __mmask8 swap = is1 | is3, neg_c = is1 | is2;
  c = neg_if8(_mm512_mask_blend_pd(swap, c0, s0), neg_c);
  s = neg_if8(_mm512_mask_blend_pd(swap, s0, c0), ge2);
}

// codes4 for lanes l .. l + 7.
LFX_AVX512 void codes8(const Chunk& ch, std::size_t l, double scale, double lo, double hi, std::int64_t c_min,
                       std::uint64_t c_span, const VectorsSoA& out, double* t_out) {
#define LFX_WORD8(j) _mm512_loadu_si512(reinterpret_cast<const void*>(&ch.w[j][l]))
  const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd(), neg0 = _mm512_set1_pd(-0.0);
  const __m512d z = _mm512_sub_pd(_mm512_mul_pd(unit_of8(LFX_WORD8(2)), _mm512_set1_pd(2.0)), one);
  const __m512d rxy = _mm512_sqrt_pd(_mm512_max_pd(zero, _mm512_sub_pd(one, _mm512_mul_pd(z, z))));
  __m512d cp, sp;
  sincos_turn8(unit_of8(LFX_WORD8(3)), cp, sp);
  const __m512d nx = _mm512_mul_pd(rxy, cp), ny = _mm512_mul_pd(rxy, sp), nz = z;
  const __m512d sg = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(nz, zero, _CMP_GE_OQ), _mm512_set1_pd(-1.0), one);
  const __m512d a = _mm512_div_pd(_mm512_set1_pd(-1.0), _mm512_add_pd(sg, nz));
  const __m512d b = _mm512_mul_pd(_mm512_mul_pd(nx, ny), a);
  const __m512d sgnx = _mm512_mul_pd(sg, nx);
  const __m512d b1x = _mm512_add_pd(one, _mm512_mul_pd(_mm512_mul_pd(sgnx, nx), a));
  const __m512d b1y = _mm512_mul_pd(sg, b);
  const __m512d b1z = _mm512_xor_pd(sgnx, neg0);
  const __m512d b2x = b;
  const __m512d b2y = _mm512_add_pd(sg, _mm512_mul_pd(_mm512_mul_pd(ny, ny), a));
  const __m512d b2z = _mm512_xor_pd(ny, neg0);
  __m512d cq, sq;
  sincos_turn8(unit_of8(LFX_WORD8(4)), cq, sq);
  const __m512d px = _mm512_add_pd(_mm512_mul_pd(cq, b1x), _mm512_mul_pd(sq, b2x));
  const __m512d py = _mm512_add_pd(_mm512_mul_pd(cq, b1y), _mm512_mul_pd(sq, b2y));
  const __m512d pz = _mm512_add_pd(_mm512_mul_pd(cq, b1z), _mm512_mul_pd(sq, b2z));
  const __m512d x = _mm512_mul_pd(_mm512_loadu_pd(&ch.xs[l]), unit_of8(LFX_WORD8(5)));
  __m512d cx, sx;
  sincos_turn8(_mm512_mul_pd(x, _mm512_set1_pd(kInvTwoPi)), cx, sx);
  const __m512d comp[6] = {nx,
                           ny,
                           nz,
                           _mm512_add_pd(_mm512_mul_pd(cx, nx), _mm512_mul_pd(sx, px)),
                           _mm512_add_pd(_mm512_mul_pd(cx, ny), _mm512_mul_pd(sx, py)),
                           _mm512_add_pd(_mm512_mul_pd(cx, nz), _mm512_mul_pd(sx, pz))};
  const __m512d vs = _mm512_set1_pd(scale), vlo = _mm512_set1_pd(lo), vhi = _mm512_set1_pd(hi);
  const __m512d rnd = _mm512_set1_pd(kRound);
  const __m512i rbits = _mm512_set1_epi64(kRoundBits);
  const __mmask8 raw = _mm512_cmpgt_epi64_mask(_mm512_set1_epi64(10), _mm512_loadu_si512(&ch.kind[l]));
  const __m512i span = _mm512_set1_epi64(static_cast<long long>(c_span));
  const __m512i cmin = _mm512_set1_epi64(c_min);
  for (int j = 0; j < 6; ++j) {
    const __m512d t = _mm512_min_pd(_mm512_max_pd(_mm512_mul_pd(comp[j], vs), vlo), vhi);
    const __m512i c = _mm512_sub_epi64(_mm512_castpd_si512(_mm512_add_pd(t, rnd)), rbits);
    const __m512i w = LFX_WORD8(2 + j / 2);
    const __m512i h = j % 2 ? w : _mm512_srli_epi64(w, 32);  // mul_epu32 takes the low 32 bits
    const __m512i r = _mm512_add_epi64(cmin, _mm512_srli_epi64(_mm512_mul_epu32(h, span), 32));
    const __m512i v = _mm512_mask_blend_epi64(raw, c, r);
    if (t_out) _mm512_storeu_pd(t_out + j * kChunk + l, _mm512_mask_mov_pd(t, raw, zero));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.c[j] + l), _mm512_cvtepi64_epi32(v));
  }
#undef LFX_WORD8
}

// draw4 for lanes l .. l + 7.
LFX_AVX512 void draw8(Chunk& ch, std::size_t l, std::uint32_t n_mat, const double* g) {
  const __m512i w0 = _mm512_loadu_si512(&ch.w[0][l]);
  const __m512i mat = _mm512_srli_epi64(_mm512_mul_epu32(_mm512_srli_epi64(w0, 32), _mm512_set1_epi64(n_mat)), 32);
  const __m512i kind = _mm512_srli_epi64(_mm512_mul_epu32(w0, _mm512_set1_epi64(100)), 32);
  const __m512d gm = _mm512_i64gather_pd(mat, g, 8);
  const __m512d near0 = _mm512_mul_pd(gm, _mm512_set1_pd(1e-3)), lobe = _mm512_mul_pd(_mm512_set1_pd(1.25), gm);
  const __mmask8 lt25 = _mm512_cmpgt_epi64_mask(_mm512_set1_epi64(25), kind);
  const __mmask8 lt30 = _mm512_cmpgt_epi64_mask(_mm512_set1_epi64(30), kind);
  const __m512d xs = _mm512_mask_blend_pd(lt25, _mm512_mask_blend_pd(lt30, lobe, near0), _mm512_set1_pd(kPi));
  _mm512_storeu_si512(&ch.mat[l], mat);
  _mm512_storeu_si512(&ch.kind[l], kind);
  _mm512_storeu_pd(&ch.xs[l], xs);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(&ch.n[l]), _mm256_setzero_si256());
}

LFX_AVX512 void words8(Chunk& ch, std::size_t l, std::uint64_t base) {
  const long long g8 = static_cast<long long>(8 * kGolden);
  const __m512i b = _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(base)),
                                     _mm512_mullo_epi64(_mm512_set1_epi64(g8), _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7)));
  for (int j = 0; j < kWords; ++j) {
    const __m512i s = _mm512_add_epi64(b, _mm512_set1_epi64(static_cast<long long>((j + 1) * kGolden)));
    _mm512_storeu_si512(&ch.w[j][l], mix64_8(s));
  }
}

#pragma GCC diagnostic pop

double cutoff(double n, int k) { return kHalfPi / std::sqrt(0.95 * n / k); }

}  // namespace

RandomVectors::RandomVectors(const UnitModel& m, std::uint64_t seed) {
  key_ = mix64(seed + kGolden);  // the first output of splitmix64 seeded with seed
  const auto& mats = m.materials();
  n_mat_ = static_cast<std::uint32_t>(mats.size());
  for (const MaterialConsts& mc : mats) {
    g_.push_back(cutoff(mc.per_pixel ? mc.n_lo : mc.n, mc.k));
    k_.push_back(mc.k);
    pp_.push_back(mc.per_pixel ? 1 : 0);
    if (mc.per_pixel) {
      const std::int64_t lo = m.quantize_n(mc.n_lo), hi = m.quantize_n(mc.n);
      n_lo_.push_back(lo);
      n_span_.push_back(static_cast<std::uint64_t>(hi - lo + 1));
    } else {
      n_lo_.push_back(0);
      n_span_.push_back(1);
    }
  }
  n_scale_ = m.n_value(1);
  const fx::Format f = m.config().input_fmt();
  c_min_ = f.min_raw();
  c_max_ = f.max_raw();
  c_span_ = static_cast<std::uint64_t>(c_max_ - c_min_ + 1);
  scale_ = std::ldexp(1.0, f.frac);
  for (char p : pp_) any_pp_ = any_pp_ || p;
  avx2_ = __builtin_cpu_supports("avx2");
  avx512_ = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
            __builtin_cpu_supports("avx512vl");
}

template <RandomVectors::Path kPath>
void RandomVectors::fill_chunk(std::uint64_t first, std::size_t n, const VectorsSoA& out, double* t_out) const {
  constexpr bool kAvx2 = kPath == Path::avx2, kAvx512 = kPath == Path::avx512;
  Chunk ch;
  const std::uint64_t base = key_ + 8 * kGolden * first;
  std::size_t l = 0;
  if constexpr (kAvx512)
    for (; l + 8 <= n; l += 8) words8(ch, l, base + 8 * kGolden * l);
  if constexpr (kAvx2)
    for (; l + 4 <= n; l += 4) words4(ch, l, base + 8 * kGolden * l);
  for (; l < n; ++l)
    for (int j = 0; j < kWords; ++j) ch.w[j][l] = mix64(base + 8 * kGolden * l + (j + 1) * kGolden);
  l = 0;
  if (!any_pp_) {
    if constexpr (kAvx512)
      for (; l + 8 <= n; l += 8) draw8(ch, l, n_mat_, g_.data());
    if constexpr (kAvx2)
      for (; l + 4 <= n; l += 4) draw4(ch, l, n_mat_, g_.data());
  }
  for (; l < n; ++l) {
    const std::uint64_t w0 = ch.w[0][l];
    const auto mi = static_cast<std::uint32_t>(((w0 >> 32) * n_mat_) >> 32);
    const std::uint64_t kind = ((w0 & 0xffffffffULL) * 100) >> 32;
    double g = g_[mi];
    ch.n[l] = 0;
    if (pp_[mi]) {
      const auto nc = static_cast<std::uint32_t>(
          n_lo_[mi] + static_cast<std::int64_t>((static_cast<unsigned __int128>(ch.w[1][l]) * n_span_[mi]) >> 64));
      ch.n[l] = nc;
      g = cutoff(std::max(1.0, nc * n_scale_), static_cast<int>(k_[mi]));
    }
    ch.mat[l] = mi;
    ch.kind[l] = kind;
    ch.xs[l] = kind < 25 ? kPi : kind < 30 ? g * 1e-3 : 1.25 * g;
  }
  for (l = 0; l < n; ++l) {
    out.material[l] = static_cast<std::uint16_t>(ch.mat[l]);
    out.n[l] = ch.n[l];
  }
  const double lo = static_cast<double>(c_min_), hi = static_cast<double>(c_max_);
  l = 0;
  if constexpr (kAvx512)
    for (; l + 8 <= n; l += 8) codes8(ch, l, scale_, lo, hi, c_min_, c_span_, out, t_out);
  if constexpr (kAvx2)
    for (; l + 4 <= n; l += 4) codes4(ch, l, scale_, lo, hi, c_min_, c_span_, out, t_out);
  for (; l < n; ++l) codes_scalar(ch, l, scale_, lo, hi, c_min_, c_span_, out, t_out);
}

void RandomVectors::fill_chunk(Path p, std::uint64_t first, std::size_t n, const VectorsSoA& out, double* t_out) const {
  switch (p) {
    case Path::avx512: return fill_chunk<Path::avx512>(first, n, out, t_out);
    case Path::avx2: return fill_chunk<Path::avx2>(first, n, out, t_out);
    case Path::scalar: break;
  }
  fill_chunk<Path::scalar>(first, n, out, t_out);
}

RandomVectors::Path RandomVectors::best_path() const {
  return avx512_ ? Path::avx512 : avx2_ ? Path::avx2 : Path::scalar;
}

bool RandomVectors::supports(Path p) const {
  return p == Path::scalar || (p == Path::avx2 && avx2_) || (p == Path::avx512 && avx512_);
}

void RandomVectors::fill(std::uint64_t first, std::size_t n, const VectorsSoA& out) const {
  fill(first, n, out, best_path());
}

void RandomVectors::fill(std::uint64_t first, std::size_t n, const VectorsSoA& out, Path p) const {
  if (!supports(p)) p = Path::scalar;
  for (std::size_t done = 0; done < n; done += kChunk)
    fill_chunk(p, first + done, std::min(kChunk, n - done), out.at(done), nullptr);
}

void RandomVectors::fill_scalar(std::uint64_t first, std::size_t n, const VectorsSoA& out) const {
  fill(first, n, out, Path::scalar);
}

namespace {
// A chunk's SoA buffers, to give vectors as Vector.
struct SoaBuf {
  std::int32_t c[6][kChunk];
  std::uint16_t mat[kChunk];
  std::uint32_t n[kChunk];
  VectorsSoA view() { return {{c[0], c[1], c[2], c[3], c[4], c[5]}, mat, n}; }
  void get(std::size_t l, Vector& v) const {
    for (int j = 0; j < 6; ++j) v.in[j] = c[j][l];
    v.material = mat[l];
    v.n = n[l];
  }
};
}  // namespace

void RandomVectors::fill(std::uint64_t first, std::size_t n, Vector* out) const {
  SoaBuf b;
  for (std::size_t done = 0; done < n; done += kChunk) {
    const std::size_t m = std::min(kChunk, n - done);
    fill(first + done, m, b.view());
    for (std::size_t l = 0; l < m; ++l) b.get(l, out[done + l]);
  }
}

std::vector<double> RandomVectors::scaled_components(std::uint64_t first, std::size_t n, bool avx2) const {
  return scaled_components(first, n, avx2 ? (avx2_ ? Path::avx2 : Path::scalar) : Path::scalar);
}

std::vector<double> RandomVectors::scaled_components(std::uint64_t first, std::size_t n, Path p) const {
  if (!supports(p)) p = Path::scalar;
  std::vector<double> t(6 * n);
  SoaBuf b;
  double tc[6 * kChunk];
  for (std::size_t done = 0; done < n; done += kChunk) {
    const std::size_t m = std::min(kChunk, n - done);
    fill_chunk(p, first + done, m, b.view(), tc);
    for (std::size_t l = 0; l < m; ++l)
      for (int j = 0; j < 6; ++j) t[6 * (done + l) + j] = tc[j * kChunk + l];
  }
  return t;
}

Vector RandomVectors::at(std::uint64_t i) const {
  std::int32_t c[6];
  std::uint16_t mat;
  std::uint32_t nn;
  fill_chunk<Path::scalar>(i, 1, VectorsSoA{{&c[0], &c[1], &c[2], &c[3], &c[4], &c[5]}, &mat, &nn}, nullptr);
  Vector v;
  for (int j = 0; j < 6; ++j) v.in[j] = c[j];
  v.material = mat;
  v.n = nn;
  return v;
}

bool RandomSource::operator()(std::uint64_t i, Vector& v) const {
  const std::uint64_t d = prefix ? prefix->size() : 0;
  if (i < d) {
    v = (*prefix)[i];
    return true;
  }
  if (i - d >= count) return false;
  v = gen->at(offset + (i - d));
  return true;
}

std::size_t RandomSource::fill(std::uint64_t i, std::size_t n, const VectorsSoA& out) const {
  const std::uint64_t d = prefix ? prefix->size() : 0;
  std::size_t done = 0;
  for (; done < n && i + done < d; ++done) {
    const Vector& v = (*prefix)[i + done];
    for (int j = 0; j < 6; ++j) out.c[j][done] = static_cast<std::int32_t>(v.in[j]);
    out.material[done] = static_cast<std::uint16_t>(v.material);
    out.n[done] = v.n;
  }
  const std::uint64_t r = i + done - d;  // the first random one
  if (done == n || r >= count) return done;
  const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(n - done, count - r));
  gen->fill(offset + r, m, out.at(done));
  return done + m;
}

}  // namespace lobefx::cosim
