#include "unit_model.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "domain.hpp"

namespace lobefx {

using fx::i128;

namespace {
detail::Kernel make_kernel(const UnitConfig& c, const Table& r, const Table& ct, std::int64_t w_cut);
bool simd_fits(const detail::Kernel& K, const UnitConfig& c, const Table& r, const Table& ct);
}  // namespace

void UnitModel::add_material_arrays(const MaterialConsts& m) {
  mat_s2k_.push_back(m.s2 | (static_cast<std::int64_t>(m.k) << 56));
  mat_coef_.push_back(m.coef);
}

UnitModel::UnitModel(UnitConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  r_ = make_r_table(cfg_);
  c_ = make_c_table(cfg_);
  w_cut_ = w_cut_code(cfg_);
  k_ = make_kernel(cfg_, r_, c_, w_cut_);
  simd_ok_ = simd_fits(k_, cfg_, r_, c_);
  for (std::size_t i = 0; i + 1 < r_.entries.size(); ++i)
    r_pair_.push_back((r_.entries[i] << 32) | (r_.entries[i + 1] - r_.entries[i]));
  for (std::size_t i = 0; i + 1 < c_.entries.size(); ++i)
    c_pair_.push_back(((c_.entries[i] + (std::int64_t{1} << 30)) << 32) |
                      static_cast<std::uint32_t>(c_.entries[i + 1] - c_.entries[i]));
  for (const auto& m : cfg_.materials) {
    mats_.push_back(quantize_material(cfg_, m.n, m.k, m.normalise));
    add_material_arrays(mats_.back());
  }
}

std::uint32_t UnitModel::add_material(double n, int k, bool normalise) {
  if (mats_.size() >= 65535) throw DomainError("materials", mats_.size(), "at most 65535");
  mats_.push_back(quantize_material(cfg_, n, k, normalise));
  add_material_arrays(mats_.back());
  return static_cast<std::uint32_t>(mats_.size() - 1);
}

std::int64_t UnitModel::quantize_component(double v) const {
  if (!std::isfinite(v)) throw DomainError("component", v, "a finite real");
  return fx::from_double(v, cfg_.input_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
}

InputCodes UnitModel::quantize(const Vec3& N, const Vec3& H) const {
  return {quantize_component(N.x), quantize_component(N.y), quantize_component(N.z),
          quantize_component(H.x), quantize_component(H.y), quantize_component(H.z)};
}

Vec3 UnitModel::component_values(const InputCodes& c, bool h) const {
  const int o = h ? 3 : 0, f = cfg_.input_bits - 1;
  return {fx::to_double(c[o], f), fx::to_double(c[o + 1], f), fx::to_double(c[o + 2], f)};
}

void UnitModel::check_codes(const InputCodes& in) const {
  const fx::Format f = cfg_.input_fmt();
  static const char* names[6] = {"nx code", "ny code", "nz code", "hx code", "hy code", "hz code"};
  for (int i = 0; i < 6; ++i)
    if (in[i] < f.min_raw() || in[i] > f.max_raw())
      throw DomainError(names[i], static_cast<double>(in[i]),
                        "a code of " + f.str() + ": " + std::to_string(f.min_raw()) + ".." +
                            std::to_string(f.max_raw()));
}

double UnitModel::q_exact(const InputCodes& in) const {
  const int f2 = 2 * (cfg_.input_bits - 1);
  i128 q;
  if (cfg_.mode == AngleMode::chord) {
    q = 0;
    for (int i = 0; i < 3; ++i) {
      const i128 d = in[i] - in[i + 3];
      q += d * d;
    }
  } else {
    i128 p = 0;
    for (int i = 0; i < 3; ++i) p += i128{in[i]} * in[i + 3];
    q = (i128{1} << (f2 + 1)) - 2 * p;
  }
  return std::ldexp(static_cast<double>(q), -f2);  // exact: |q| < 2^(2B+3) <= 2^53 for B <= 25
}

double UnitModel::implied_angle(const InputCodes& in) const {
  double q = q_exact(in);
  if (q < 0) q = 0;
  if (q > 4) q = 4;
  return 2 * std::asin(std::sqrt(q) / 2);
}

namespace {

using u128 = unsigned __int128;
using detail::Kernel;

// The stages of unit_model.hpp's description. Every rounding is
// (v + half) >> s with half = 2^(s-1) (half_up) or 0 (truncate); >> on signed
// values is arithmetic (floor), as C++20 defines it.
inline std::int64_t stage1(const Kernel& K, std::int64_t n0, std::int64_t n1, std::int64_t n2,
                           std::int64_t h0, std::int64_t h1, std::int64_t h2) {
  if (K.chord) {
    const std::int64_t d0 = n0 - h0, d1 = n1 - h1, d2 = n2 - h2;
    return d0 * d0 + d1 * d1 + d2 * d2;
  }
  const std::int64_t q = K.two - 2 * (n0 * h0 + n1 * h1 + n2 * h2);
  return q < 0 ? 0 : q;
}
inline std::int64_t stage_q(const Kernel& K, std::int64_t q_full) {
  const std::int64_t q = K.qs >= 0 ? (q_full + K.q_half) >> K.qs : q_full << -K.qs;
  return q > K.q_max ? K.q_max : q;
}
inline std::int64_t interp(std::int64_t e0, std::int64_t e1, std::int64_t f, int s,
                           std::int64_t half) {
  return e0 + (((e1 - e0) * f + half) >> s);
}
inline std::int64_t stage_r(const Kernel& K, const std::int64_t* R, std::int64_t q) {
  const std::int64_t i = q >> K.rs;
  return interp(R[i], R[i + 1], q & K.r_mask, K.rs, K.r_half);
}
// The 128-bit products are shifted by less than 64 (make_kernel checks it);
// telling the compiler so spares a branch per shift.
inline void assume_small(int s) {
  if (s < 0 || s > 63) __builtin_unreachable();
}
inline std::int64_t stage_theta2(const Kernel& K, std::int64_t q, std::int64_t r) {
  assume_small(K.ts);
  const auto t = static_cast<std::int64_t>((static_cast<u128>(q) * static_cast<u128>(r) + K.t_half) >> K.ts);
  return t > K.t_max ? K.t_max : t;
}
inline std::int64_t stage_w(const Kernel& K, std::int64_t s2, std::int64_t theta2) {
  assume_small(K.ws);
  return static_cast<std::int64_t>((static_cast<u128>(s2) * static_cast<u128>(theta2) + K.w_half) >> K.ws);
}
inline std::int64_t stage_c_interp(const Kernel& K, const std::int64_t* C, std::int64_t w) {
  const std::int64_t i = w >> K.cs;
  return interp(C[i], C[i + 1], w & K.c_mask, K.cs, K.c_half);
}
inline std::int64_t clamp_c(const Kernel& K, std::int64_t c) { return c < 0 ? 0 : (c > K.one ? K.one : c); }
inline std::int64_t power_step(const Kernel& K, std::int64_t p, std::int64_t c) {
  return (p * c + K.p_half) >> K.pf;
}
inline std::int64_t stage_y(const Kernel& K, std::int64_t p) { return (p + K.y_half) >> K.ys; }
inline std::int64_t stage_out(const Kernel& K, std::int64_t coef, std::int64_t y) {
  assume_small(K.os);
  const auto o = static_cast<std::int64_t>((static_cast<u128>(coef) * static_cast<u128>(y) + K.o_half) >> K.os);
  return o > K.o_max ? K.o_max : o;
}

std::int64_t max_step(const Table& t) {
  std::int64_t m = 0;
  for (std::size_t i = 1; i < t.entries.size(); ++i) m = std::max(m, std::abs(t.entries[i] - t.entries[i - 1]));
  return m;
}

constexpr std::int64_t half_c(int s, bool half_up) { return (half_up && s > 0) ? std::int64_t{1} << (s - 1) : 0; }

// The kernel's constants from the configuration's widths (constexpr, so the
// default configuration's kernel exists at compile time too).
constexpr Kernel kernel_of(int input_bits, bool chord, int q_frac, int r_addr_bits, int r_frac,
                           int theta2_frac, int s2_frac, int w_frac, int c_addr_bits, int c_frac,
                           int y_frac, bool normalise, int coef_int, int coef_frac, int out_frac,
                           bool half_up, int k_max, std::int64_t w_cut) {
  Kernel K;
  const int f2 = 2 * (input_bits - 1);
  K.chord = chord;
  K.two = std::int64_t{1} << (f2 + 1);
  K.qs = f2 - q_frac;
  K.q_half = half_c(K.qs, half_up);
  K.q_max = (std::int64_t{1} << (q_frac + 1)) - 1;
  K.rs = q_frac + 1 - r_addr_bits;
  K.r_mask = (std::int64_t{1} << K.rs) - 1;
  K.r_half = half_c(K.rs, half_up);
  K.ts = q_frac + r_frac - theta2_frac;
  K.t_half = static_cast<std::uint64_t>(half_c(K.ts, half_up));
  K.t_max = (std::int64_t{1} << (theta2_frac + 2)) - 1;
  K.ws = s2_frac + theta2_frac - w_frac;
  K.w_half = static_cast<std::uint64_t>(half_c(K.ws, half_up));
  K.w_cut = w_cut;
  K.cs = w_frac + 2 - c_addr_bits;
  K.c_mask = (std::int64_t{1} << K.cs) - 1;
  K.c_half = half_c(K.cs, half_up);
  K.one = std::int64_t{1} << c_frac;
  K.pf = c_frac;
  K.p_half = half_c(K.pf, half_up);
  K.ys = c_frac - y_frac;
  K.y_half = half_c(K.ys, half_up);
  K.normalise = normalise;
  K.os = coef_frac + y_frac - out_frac;
  K.o_half = static_cast<std::uint64_t>(half_c(K.os, half_up));
  K.o_max = (std::int64_t{1} << (coef_int + out_frac)) - 1;
  K.k_max = k_max;
  return K;
}

// default_config()'s kernel (W_CUT = rnd((pi/2)^2 2^32) = 0x277a79938). The
// constructor compares, so a change of the defaults only loses speed.
constexpr Kernel kDefaultKernel =
    kernel_of(24, true, 34, 9, 28, 34, 22, 32, 10, 28, 16, true, 12, 20, 16, true, 5, 0x277a79938);

Kernel make_kernel(const UnitConfig& c, const Table& r, const Table& ct, std::int64_t w_cut) {
  const Kernel K = kernel_of(c.input_bits, c.mode == AngleMode::chord, c.q_frac, c.r_addr_bits,
                             c.r_frac, c.theta2_frac, c.s2_frac, c.w_frac, c.c_addr_bits, c.c_frac,
                             c.y_frac, c.normalise, c.coef_int, c.coef_frac, c.out_frac,
                             c.rounding == fx::Rounding::half_up, c.k_max, w_cut);
  if (K.ts > 63 || K.ws > 63 || K.os > 63)
    throw DomainError("theta2_frac/w_frac/out_frac", std::max({K.ts, K.ws, K.os}),
                      "every product's rounding shift < 64");
  // The interpolation products are formed in 64 bits: check they fit.
  if (max_step(r) >= (std::int64_t{1} << (62 - K.rs)))
    throw DomainError("r_addr_bits", c.r_addr_bits, "an R table whose steps times 2^rs fit 62 bits");
  if (max_step(ct) >= (std::int64_t{1} << (62 - K.cs)))
    throw DomainError("c_addr_bits", c.c_addr_bits, "a C table whose steps times 2^cs fit 62 bits");
  return K;
}


// ---- AVX2 batch path ------------------------------------------------------
// The same integers as the stage functions above, four samples per step. Each
// 64-bit product is formed from 32 x 32 -> 64 lane multiplies; simd_fits()
// checks, once per configuration, that every operand fits them, so that no
// result differs from the scalar path (test_unit_model checks batch == scalar).
bool simd_fits(const Kernel& K, const UnitConfig& c, const Table& r, const Table& ct) {
  if (!__builtin_cpu_supports("avx2")) return false;
  using U = unsigned __int128;
  const U two32 = U{1} << 32, two64 = U{1} << 64;
  if (K.qs < -62 || K.rs > 32 || K.cs > 31 || K.ws < 1 || K.ws > 32 || K.ts > 63) return false;
  std::int64_t rmax = 0;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    if (r.entries[i] < 0 || r.entries[i] >= (std::int64_t{1} << 32)) return false;
    if (i && (r.entries[i] < r.entries[i - 1] || r.entries[i] - r.entries[i - 1] >= (std::int64_t{1} << 31))) return false;
    rmax = std::max(rmax, r.entries[i]);
  }
  for (std::size_t i = 1; i < ct.entries.size(); ++i)
    if (std::abs(ct.entries[i] - ct.entries[i - 1]) >= (std::int64_t{1} << 31)) return false;
  for (auto e : ct.entries)
    if (e < -(std::int64_t{1} << 30) || e >= (std::int64_t{1} << 31)) return false;
  if (c.s2_int + c.s2_frac > 56) return false;
  const U qmax = static_cast<U>(K.q_max);
  if ((qmax >> 32) * static_cast<U>(rmax) >= two32) return false;      // qh * r in 32 bits
  if (qmax * static_cast<U>(rmax) + K.t_half >= two64) return false;   // q * r in 64 bits
  const U s2max = U{1} << (c.s2_int + c.s2_frac), tmax = static_cast<U>(K.t_max) + 1;
  if ((s2max >> 32) * two32 + (tmax >> 32) * two32 >= two64) return false;  // the middle term
  if (c.coef_int + c.coef_frac > 32 || c.c_frac > 30 || c.y_frac > 30) return false;
  return true;
}

}  // namespace

namespace {

#define LFX_AVX2 __attribute__((target("avx2")))

LFX_AVX2 inline __m256i set1(std::int64_t v) { return _mm256_set1_epi64x(v); }
LFX_AVX2 inline __m256i sel(__m256i a, __m256i b, __m256i m) { return _mm256_blendv_epi8(a, b, m); }
LFX_AVX2 inline __m256i srl(__m256i v, int s) { return _mm256_srl_epi64(v, _mm_cvtsi32_si128(s)); }
LFX_AVX2 inline __m256i sll(__m256i v, int s) { return _mm256_sll_epi64(v, _mm_cvtsi32_si128(s)); }
// Four table reads at the lanes' indices. Plain loads: on the AMD cores this
// was measured on they beat vpgatherqq.
LFX_AVX2 inline __m256i lookup4(const long long* t, __m256i idx) {
  alignas(32) long long i[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(i), idx);
  return _mm256_set_epi64x(t[i[3]], t[i[2]], t[i[1]], t[i[0]]);
}
LFX_AVX2 inline __m256i load4(const std::int32_t* p) {
  return _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

LFX_AVX2 void batch_avx2(const Kernel& K, const std::int64_t* RP, const std::int64_t* CP,
                         const std::int64_t* ms2k, const std::int64_t* mcoef,
                         const InputBatch& b, std::size_t base, std::size_t n, std::int64_t* y,
                         std::int64_t* out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i two_m1 = set1(K.two - 1), two = set1(K.two), q_half = set1(K.q_half), q_max = set1(K.q_max);
  const __m256i r_mask = set1(K.r_mask), r_half = set1(K.r_half);
  const __m256i t_half = set1(static_cast<std::int64_t>(K.t_half)), t_max = set1(K.t_max);
  const __m256i w_half = set1(static_cast<std::int64_t>(K.w_half)), w_cut_m1 = set1(K.w_cut - 1);
  const __m256i c_mask = set1(K.c_mask), c_half = set1(K.c_half), one = set1(K.one);
  const __m256i bias = set1(std::int64_t{1} << 62), unbias = set1(std::int64_t{1} << (62 - K.cs));
  const __m256i p_half = set1(K.p_half), y_half = set1(K.y_half);
  const __m256i o_half = set1(static_cast<std::int64_t>(K.o_half)), o_max = set1(K.o_max);
  const auto* R64 = reinterpret_cast<const long long*>(RP);
  const auto* C64 = reinterpret_cast<const long long*>(CP);
  const __m256i low56 = set1((std::int64_t{1} << 56) - 1), c_off = set1(std::int64_t{1} << 30);
  // Three passes over the block, each with short dependency chains, so that
  // many independent lanes are in flight (one pass per two stages).
  constexpr std::size_t kMax = 128 / 4;
  __m256i TH[kMax], Z[kMax], S[kMax], W[kMax];
  const std::size_t steps = n / 4;  // n <= 128, a multiple of 4
  for (std::size_t j = 0; j < steps; ++j) {
    const std::size_t at = base + 4 * j;
    const __m256i n0 = load4(b.nx + at), n1 = load4(b.ny + at), n2 = load4(b.nz + at);
    const __m256i h0 = load4(b.hx + at), h1 = load4(b.hy + at), h2 = load4(b.hz + at);
    // Stage 1.
    __m256i qf;
    if (K.chord) {
      const __m256i d0 = _mm256_sub_epi64(n0, h0), d1 = _mm256_sub_epi64(n1, h1), d2 = _mm256_sub_epi64(n2, h2);
      qf = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(d0, d0), _mm256_mul_epi32(d1, d1)),
                            _mm256_mul_epi32(d2, d2));
    } else {
      const __m256i p = _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(n0, h0), _mm256_mul_epi32(n1, h1)),
                                         _mm256_mul_epi32(n2, h2));
      qf = _mm256_sub_epi64(two, _mm256_add_epi64(p, p));
      qf = sel(qf, zero, _mm256_cmpgt_epi64(zero, qf));
    }
    Z[j] = _mm256_cmpgt_epi64(qf, two_m1);
    __m256i q = K.qs >= 0 ? srl(_mm256_add_epi64(qf, q_half), K.qs) : sll(qf, -K.qs);
    q = sel(q, q_max, _mm256_cmpgt_epi64(q, q_max));
    // Stage 2.
    const __m256i ir = srl(q, K.rs), fr = _mm256_and_si256(q, r_mask);
    const __m256i rp = lookup4(R64, ir);  // {r0, r1 - r0}
    const __m256i r = _mm256_add_epi64(_mm256_srli_epi64(rp, 32),
                                       srl(_mm256_add_epi64(_mm256_mul_epu32(rp, fr), r_half), K.rs));
    const __m256i qr = _mm256_add_epi64(_mm256_mul_epu32(q, r), _mm256_slli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(q, 32), r), 32));
    const __m256i th = srl(_mm256_add_epi64(qr, t_half), K.ts);
    TH[j] = sel(th, t_max, _mm256_cmpgt_epi64(th, t_max));
  }
  for (std::size_t j = 0; j < steps; ++j) {
    const std::size_t at = base + 4 * j;
    std::uint64_t m4;
    std::memcpy(&m4, b.material + at, sizeof m4);
    const __m256i mi = _mm256_cvtepu16_epi64(_mm_cvtsi64_si128(static_cast<long long>(m4)));
    // Stage 3: s2 * theta2 from 32-bit halves; (H 2^64 + M 2^32 + P + half) >> ws.
    const __m256i th = TH[j];
    const __m256i s2k = lookup4(reinterpret_cast<const long long*>(ms2k), mi);
    S[j] = s2k;
    const __m256i s2 = _mm256_and_si256(s2k, low56);
    const __m256i sh = _mm256_srli_epi64(s2, 32), thh = _mm256_srli_epi64(th, 32);
    const __m256i P = _mm256_mul_epu32(s2, th);
    const __m256i M = _mm256_add_epi64(_mm256_mul_epu32(sh, th), _mm256_mul_epu32(s2, thh));
    const __m256i H = _mm256_mul_epu32(sh, thh);
    const __m256i wr = _mm256_add_epi64(_mm256_add_epi64(sll(H, 64 - K.ws), sll(M, 32 - K.ws)),
                                        srl(_mm256_add_epi64(P, w_half), K.ws));
    const __m256i cut = _mm256_cmpgt_epi64(wr, w_cut_m1);
    Z[j] = _mm256_or_si256(Z[j], cut);
    W[j] = _mm256_andnot_si256(cut, wr);
  }
  for (std::size_t j = 0; j < steps; ++j) {
    const std::size_t at = base + 4 * j;
    // Stage 4: floor shift of a signed value as a logical shift of value + 2^62.
    const __m256i w = W[j];
    const __m256i ic = srl(w, K.cs), fc = _mm256_and_si256(w, c_mask);
    const __m256i cp = lookup4(C64, ic);  // {c0 + 2^30, c1 - c0}
    const __m256i c0 = _mm256_sub_epi64(_mm256_srli_epi64(cp, 32), c_off);
    const __m256i t = _mm256_add_epi64(_mm256_mul_epi32(cp, fc), c_half);
    __m256i c = _mm256_add_epi64(c0, _mm256_sub_epi64(srl(_mm256_add_epi64(t, bias), K.cs), unbias));
    c = sel(c, zero, _mm256_cmpgt_epi64(zero, c));
    c = sel(c, one, _mm256_cmpgt_epi64(c, one));
    // Stage 5.
    const __m256i k = _mm256_srli_epi64(S[j], 56);
    __m256i p = c;
    for (int jj = 2; jj <= K.k_max; ++jj) {
      const __m256i next = srl(_mm256_add_epi64(_mm256_mul_epu32(p, c), p_half), K.pf);
      p = sel(p, next, _mm256_cmpgt_epi64(k, set1(jj - 1)));
    }
    const __m256i yy = _mm256_andnot_si256(Z[j], srl(_mm256_add_epi64(p, y_half), K.ys));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(y + at), yy);
  }
  if (out) {
    for (std::size_t j = 0; j < steps; ++j) {
      const std::size_t at = base + 4 * j;
      __m256i o = zero;
      if (K.normalise) {
        std::uint64_t m4;
        std::memcpy(&m4, b.material + at, sizeof m4);
        const __m256i mi = _mm256_cvtepu16_epi64(_mm_cvtsi64_si128(static_cast<long long>(m4)));
        const __m256i cf = lookup4(reinterpret_cast<const long long*>(mcoef), mi);
        const __m256i yy = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(y + at));
        o = srl(_mm256_add_epi64(_mm256_mul_epu32(cf, yy), o_half), K.os);
        o = sel(o, o_max, _mm256_cmpgt_epi64(o, o_max));
      }
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + at), o);
    }
  }
}

// True when every code of samples [base, base + n) lies in [lo, hi] and every
// material index is below nm: eight 32-bit lanes per compare.
LFX_AVX2 bool codes_ok_avx2(const InputBatch& b, std::size_t base, std::size_t n, std::int32_t lo,
                            std::int32_t hi, std::size_t nm) {
  const __m256i vlo = _mm256_set1_epi32(lo - 1), vhi = _mm256_set1_epi32(hi);
  const __m256i mmax = _mm256_set1_epi32(static_cast<std::int32_t>(nm) - 1);
  __m256i bad = _mm256_setzero_si256();
  const std::int32_t* comp[6] = {b.nx, b.ny, b.nz, b.hx, b.hy, b.hz};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (const std::int32_t* c : comp) {
      const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + base + i));
      bad = _mm256_or_si256(bad, _mm256_or_si256(_mm256_cmpgt_epi32(v, vhi), _mm256_cmpgt_epi32(vlo, v)));
    }
    const __m256i m = _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(b.material + base + i)));
    bad = _mm256_or_si256(bad, _mm256_cmpgt_epi32(m, mmax));
  }
  bool ok = _mm256_testz_si256(bad, bad);
  for (; i < n; ++i) {
    for (const std::int32_t* c : comp) ok &= c[base + i] >= lo && c[base + i] <= hi;
    ok &= b.material[base + i] < nm;
  }
  return ok;
}

#undef LFX_AVX2

}  // namespace

template <bool kTrace>
UnitOutput UnitModel::run(const std::int64_t* in, const MaterialConsts& m, StageTrace* t) const {
  const Kernel& K = k_;
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  const std::int64_t q_full = stage1(K, in[0], in[1], in[2], in[3], in[4], in[5]);
  const bool t_le0 = q_full >= K.two;
  const std::int64_t q = stage_q(K, q_full);
  const std::int64_t r = stage_r(K, R, q);
  const std::int64_t theta2 = stage_theta2(K, q, r);
  const std::int64_t w_r = stage_w(K, m.s2, theta2);
  const bool cut = w_r >= K.w_cut;
  const std::int64_t w = cut ? 0 : w_r;
  const std::int64_t c_i = stage_c_interp(K, C, w);
  const std::int64_t c = clamp_c(K, c_i);
  std::int64_t p = c;
  if constexpr (kTrace) t->p[0] = p;
  for (int j = 2; j <= K.k_max; ++j) {
    if (j <= m.k) p = power_step(K, p, c);
    if constexpr (kTrace) t->p[j - 1] = p;
  }
  const std::int64_t y_pre = stage_y(K, p);
  const std::int64_t y = (t_le0 || cut) ? 0 : y_pre;
  const std::int64_t out = K.normalise ? stage_out(K, m.coef, y) : 0;

  if constexpr (kTrace) {
    t->k = m.k;
    t->k_max = cfg_.k_max;
    if (K.chord) {
      for (int i = 0; i < 3; ++i) t->d[i] = in[i] - in[i + 3];
    } else {
      for (int i = 0; i < 3; ++i) t->d[i] = in[i] * in[i + 3];
    }
    t->q_full = q_full;
    t->t_le0 = t_le0;
    t->q = q;
    t->i_r = q >> K.rs, t->f_r = q & K.r_mask;
    t->r0 = R[t->i_r], t->r1 = R[t->i_r + 1], t->r = r, t->theta2 = theta2;
    t->s2 = m.s2, t->w_r = w_r, t->cut = cut, t->w = w;
    t->i_c = w >> K.cs, t->f_c = w & K.c_mask;
    t->c0 = C[t->i_c], t->c1 = C[t->i_c + 1], t->c_i = c_i, t->c = c;
    t->y_pre = y_pre, t->y = y, t->coef = m.coef, t->out = out;
  }
  return {y, out};
}

std::int64_t UnitModel::r_interp(std::int64_t q) const {
  if (q < 0 || q > cfg_.q_fmt().max_raw()) throw DomainError("q code", static_cast<double>(q), cfg_.q_fmt().str());
  return stage_r(k_, r_.entries.data(), q);
}

std::int64_t UnitModel::c_interp(std::int64_t w) const {
  if (w < 0 || w >= w_cut_) throw DomainError("w code", static_cast<double>(w), "0 <= w < w_cut");
  return clamp_c(k_, stage_c_interp(k_, c_.entries.data(), w));
}

UnitOutput UnitModel::eval(const InputCodes& in, std::uint32_t material) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  return run<false>(in.data(), mats_[material], nullptr);
}

StageTrace UnitModel::trace(const InputCodes& in, std::uint32_t material) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  StageTrace t;
  t.in = in;
  t.material = material;
  run<true>(in.data(), mats_[material], &t);
  return t;
}

namespace {

// Stage by stage over blocks of samples: the same stage functions as run(),
// but each loop's iterations are independent, so the CPU overlaps them.
// Inlined once with the run-time kernel and once with kDefaultKernel, whose
// constants the compiler then folds.
[[gnu::always_inline]] inline void batch_run(const Kernel& K, const std::int64_t* R,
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
    zero[i] = qf >= K.two;
    q[i] = stage_q(K, qf);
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
  constexpr std::size_t kBlock = 128;
  const std::int64_t* R = r_.entries.data();
  const std::int64_t* C = c_.entries.data();
  const fx::Format f = cfg_.input_fmt();
  const auto lo32 = static_cast<std::int32_t>(f.min_raw());
  const auto span = static_cast<std::uint32_t>(f.max_raw() - f.min_raw());
  const std::size_t nm = mats_.size();
  const bool is_default = k_ == kDefaultKernel;
  for (std::size_t base = 0; base < b.size; base += kBlock) {
    const std::size_t n = std::min(kBlock, b.size - base);
    // One unsigned compare per code: (x - lo) > hi - lo iff x is outside [lo, hi].
    std::uint32_t bad = 0;
    if (simd_ok_) {
      bad = !codes_ok_avx2(b, base, n, lo32, static_cast<std::int32_t>(f.max_raw()), nm);
    } else {
      for (std::size_t i = base; i < base + n; ++i) {
      bad |= static_cast<std::uint32_t>(b.material[i] >= nm);
      bad |= (static_cast<std::uint32_t>(b.nx[i] - lo32) > span) |
             (static_cast<std::uint32_t>(b.ny[i] - lo32) > span) |
             (static_cast<std::uint32_t>(b.nz[i] - lo32) > span) |
             (static_cast<std::uint32_t>(b.hx[i] - lo32) > span) |
             (static_cast<std::uint32_t>(b.hy[i] - lo32) > span) |
             (static_cast<std::uint32_t>(b.hz[i] - lo32) > span);
      }
    }
    if (bad) {
      for (std::size_t i = base; i < base + n; ++i) {
        check_codes({b.nx[i], b.ny[i], b.nz[i], b.hx[i], b.hy[i], b.hz[i]});
        if (b.material[i] >= nm)
          throw DomainError("material", b.material[i], "an index below " + std::to_string(nm));
      }
    }
    std::size_t done = 0;
    if (simd_ok_) {
      done = n & ~std::size_t{3};
      batch_avx2(k_, r_pair_.data(), c_pair_.data(), mat_s2k_.data(), mat_coef_.data(), b, base, done, y, out);
    }
    if (done < n) {
      if (is_default)
        batch_run(kDefaultKernel, R, C, mats_, b, base + done, n - done, y, out);
      else
        batch_run(k_, R, C, mats_, b, base + done, n - done, y, out);
    }
  }
}

std::string to_string(const StageTrace& t) {
  std::ostringstream o;
  auto line = [&](const char* name, std::int64_t v) {
    o << name << " = " << v << " (0x" << std::hex << v << std::dec << ")\n";
  };
  static const char* in_names[6] = {"nx", "ny", "nz", "hx", "hy", "hz"};
  for (int i = 0; i < 6; ++i) line(in_names[i], t.in[i]);
  o << "material = " << t.material << "\nk = " << t.k << "\n";
  line("d0", t.d[0]);
  line("d1", t.d[1]);
  line("d2", t.d[2]);
  line("q_full", t.q_full);
  o << "t_le0 = " << t.t_le0 << "\n";
  line("q", t.q);
  line("i_r", t.i_r);
  line("f_r", t.f_r);
  line("r0", t.r0);
  line("r1", t.r1);
  line("r", t.r);
  line("theta2", t.theta2);
  line("s2", t.s2);
  line("w_r", t.w_r);
  o << "cut = " << t.cut << "\n";
  line("w", t.w);
  line("i_c", t.i_c);
  line("f_c", t.f_c);
  line("c0", t.c0);
  line("c1", t.c1);
  line("c_i", t.c_i);
  line("c", t.c);
  for (int j = 0; j < t.k_max && j < 16; ++j) {
    o << "p_" << (j + 1) << " = " << t.p[j] << " (0x" << std::hex << t.p[j] << std::dec << ")\n";
  }
  line("y_pre", t.y_pre);
  line("y", t.y);
  line("coef", t.coef);
  line("out", t.out);
  return o.str();
}

}  // namespace lobefx
