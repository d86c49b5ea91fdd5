#include "unit_model.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "domain.hpp"

namespace lobefx {

using fx::i128;

namespace {
detail::Kernel make_kernel(const UnitConfig& c, const Table& r, const Table& ct, std::int64_t w_cut);
bool simd_fits(const detail::Kernel& K, const UnitConfig& c, const Table& r, const Table& ct);
}  // namespace

void UnitModel::add_material_arrays(const MaterialConsts& m) {
  // Only the AVX2 path reads these, and only where simd_fits() holds (ws <= 32).
  if (!simd_ok_) return;
  // {k flags, s2 2^(32 - ws)}: see the AVX2 path below.
  std::uint64_t e = static_cast<std::uint64_t>(m.s2) << (32 - k_.ws);
  for (int j = 2; j <= k_.k_max; ++j)
    if (j <= m.k) e |= std::uint64_t{1} << (63 - (j - 2));
  mat_s2k_.push_back(static_cast<std::int64_t>(e));
  mat_coef_.push_back(m.coef);
}

UnitModel::UnitModel(UnitConfig cfg) : cfg_(std::move(cfg)) {
  cfg_.validate();
  r_ = make_r_table(cfg_);
  c_ = make_c_table(cfg_);
  w_cut_ = w_cut_code(cfg_);
  k_ = make_kernel(cfg_, r_, c_, w_cut_);
  // The AVX2 path has no R range cut (yet): such units run the scalar path.
  // Nor per-pixel n.
  simd_ok_ = cfg_.r_range_bits == 0 && !cfg_.per_pixel_n && simd_fits(k_, cfg_, r_, c_);
  if (simd_ok_) {
    const int rsh = 32 - k_.rs - (32 - k_.ts), csh = 32 - k_.cs;  // simd_shape()
    for (std::size_t i = 0; i + 1 < r_.entries.size(); ++i)
      r_pair_.push_back((r_.entries[i] << 32) | ((r_.entries[i + 1] - r_.entries[i]) << rsh));
    for (std::size_t i = 0; i + 1 < c_.entries.size(); ++i)
      c_pair_.push_back(static_cast<std::int64_t>(
          (static_cast<std::uint64_t>(c_.entries[i]) << 32) |
          static_cast<std::uint32_t>((c_.entries[i + 1] - c_.entries[i]) * (std::int64_t{1} << csh))));
  }
  for (const auto& m : cfg_.materials) {
    mats_.push_back(quantize_material(cfg_, m));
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
// q past the R table's range (r_range_bits > 0): clamped to it; returns the flag.
inline bool clamp_q_range(const Kernel& K, std::int64_t& q) {
  const bool hi = q > K.q_lim;
  if (hi) q = K.q_lim;
  return hi;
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
constexpr Kernel kernel_of(int input_bits, bool chord, int q_frac, int r_addr_bits, int r_range_bits,
                           int r_frac,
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
  K.q_lim = (std::int64_t{1} << (q_frac + 1 - r_range_bits)) - 1;
  K.rs = q_frac + 1 - r_range_bits - r_addr_bits;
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
    kernel_of(24, true, 34, 9, 0, 28, 34, 22, 32, 10, 28, 16, true, 12, 20, 16, true, 5, 0x277a79938);

Kernel make_kernel(const UnitConfig& c, const Table& r, const Table& ct, std::int64_t w_cut) {
  const Kernel K = kernel_of(c.input_bits, c.mode == AngleMode::chord, c.q_frac, c.r_addr_bits,
                             c.r_range_bits,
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
// The same integers as the stage functions above, four samples per step. On
// the cores this runs on (Zen 1: every 256-bit op is two 128-bit uops), the
// count of vector ops decides: vpmuludq and vpcmpgtq are the scarce ones,
// vblendvps/pd (which select by sign bits), dword min/max, shuffles, adds and
// a single 64-bit shift are cheap. So each rounding product is scaled to
// 2^32, where the rounded value is the high dword (one vpsrlq, or a shuffle
// where only the low dword is read next), every compare is a sign test, and
// from the C look-up on two groups of four share dword-wide ops.
//   Q = q 2^a with a = 32 - ts:  theta2 = Qh r + hi32(Ql r + t_half 2^a)
//   R pair {R[i] (high), (R[i+1] - R[i]) 2^(32-rs-a) (low)}, fr 2^a = Q & ..:
//       r = hi32(R[i] 2^32 + lo fr_a + r_half 2^(32-rs))
//   material {k flags (top k_max - 1 bits), s2 2^b (low)} with b = 32 - ws:
//       w_r = sh th 2^32 + sh tl + sl th + hi32(sl tl + w_half 2^b)
//   C pair {C[i] (high), (C[i+1] - C[i]) 2^(32-cs) (low, signed)}:
//       c_i = hi32(C[i] 2^32 + lo f_c + c_half 2^(32-cs))
// Bit j of the k flags, from the top, is set when j + 2 <= k: the power
// stage multiplies by 1.0 (exact) instead of c once j > k; it is unrolled
// per k_max (template), and the default kernel has its own instance with
// its constants folded. The input check is part of pass 1. simd_fits()
// checks, once per configuration, that every operand fits these lanes, so
// that no result differs from the scalar path (test_unit_model checks it).
struct SimdShape {
  int a = 0, b = 0;  // the scalings of q and s2
};
constexpr SimdShape simd_shape(const Kernel& K) { return {32 - K.ts, 32 - K.ws}; }

bool simd_fits(const Kernel& K, const UnitConfig& c, const Table& r, const Table& ct) {
  if (!__builtin_cpu_supports("avx2")) return false;
  using U = unsigned __int128;
  const U two32 = U{1} << 32, two62 = U{1} << 62;
  const SimdShape S = simd_shape(K);
  if (K.ts > 32 || K.ws > 32 || K.ws < 1 || K.rs + S.a > 32 || K.cs > 31 || K.cs < 1) return false;
  if (K.qs - S.a < -62 || K.qs - S.a > 62 || K.k_max < 1 || K.k_max > 16) return false;
  if (c.input_bits > 30 || K.two >= (std::int64_t{1} << 61)) return false;  // q_full, d in the lanes
  // The input check of pass 1: code - min_raw within 2^B - 1 for every code.
  const fx::Format inf = c.input_fmt();
  if (inf.min_raw() != -(std::int64_t{1} << (c.input_bits - 1)) ||
      inf.max_raw() != (std::int64_t{1} << (c.input_bits - 1)) - 1)
    return false;
  const U qmax = static_cast<U>(K.q_max) << S.a;
  if (qmax >= two62) return false;
  std::int64_t rmax = 0;
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    if (r.entries[i] < 0 || r.entries[i] >= (std::int64_t{1} << 32)) return false;
    if (i && (r.entries[i] < r.entries[i - 1] ||
              static_cast<U>(r.entries[i] - r.entries[i - 1]) << (32 - K.rs - S.a) >= two32))
      return false;
    rmax = std::max(rmax, r.entries[i]);
  }
  // theta2 never saturates, and its high dword times s2's fits the lanes.
  const U tmax = ((qmax * static_cast<U>(rmax) + (static_cast<U>(K.t_half) << S.a)) >> 32);
  if (tmax > static_cast<U>(K.t_max)) return false;
  const U s2max = (U{1} << (c.s2_int + c.s2_frac)) << S.b;
  if (s2max >= (U{1} << (64 - std::max(K.k_max - 1, 2)))) return false;
  if ((s2max >> 32) * (tmax >> 32) >= two32) return false;                // sh th
  if ((s2max >> 32) * two32 + two32 * ((tmax >> 32) + 1) >= U{1} << 64) return false;  // sh tl + sl th
  if ((s2max * (tmax + 1)) >> 32 >= two62 || static_cast<U>(K.w_cut) >= two62) return false;  // w_r
  for (std::size_t i = 0; i < ct.entries.size(); ++i) {
    if (ct.entries[i] < -(std::int64_t{1} << 31) || ct.entries[i] >= (std::int64_t{1} << 31)) return false;
    if (i && std::abs(ct.entries[i] - ct.entries[i - 1]) >= (std::int64_t{1} << (31 - (32 - K.cs))))
      return false;
  }
  if (*std::max_element(ct.entries.begin(), ct.entries.end()) > K.one) return false;  // c <= 1.0 unclamped
  if (c.c_frac > 30 || c.y_frac > 31) return false;  // c, p, y in one dword; 1.0 < 2^31
  if (c.coef_int + c.coef_frac > 32 || K.os > 63) return false;
  return true;
}

}  // namespace

namespace {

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

struct SimdArgs {
  const Kernel* K;
  SimdShape S;
  const long long *R, *C, *mat, *coef;
  std::int64_t r_index_mask;  // R pairs - 1 (a power of two minus one)
  std::uint32_t code_bias, code_bad_bits;  // 2^(B-1), ~(2^B - 1)
  std::size_t n_mat;
};

// False (and nothing written) when a code of the block lies outside
// [-2^(B-1), 2^(B-1) - 1] or a material index is not below nm: pass 1 checks
// them (before any material look-up) as it loads the codes.
// kDefault: the kernel is kDefaultKernel (k_max 5), whose shifts and
// constants the compiler then folds (immediate shifts, fewer live registers).
template <int kKMax, bool kDefault = false>
LFX_AVX2 bool batch_avx2(const SimdArgs& A, const InputBatch& b, std::size_t base, std::size_t n,
                         std::int64_t* y, std::int64_t* out) {
  const Kernel& K = kDefault ? kDefaultKernel : *A.K;
  const SimdShape S = kDefault ? simd_shape(kDefaultKernel) : A.S;
  const __m256i zero = _mm256_setzero_si256();
  // Zero the compiler cannot see through: it would turn a blend with zero
  // (one cheap vblendvpd) into vpcmpgtq + and.
  __m256i zero_b = zero;
  __asm__("" : "+x"(zero_b));
  const __m256i two = set1(K.two), q_half = set1(K.q_half);
  const __m256i q_low = set1(~((std::int64_t{1} << S.a) - 1)), q_max = set1(K.q_max << S.a);
  const int q_shift = K.qs - S.a, r_shift = K.rs + S.a;
  const __m256i r_mask = set1((std::int64_t{1} << r_shift) - 1);
  const __m256i r_half = set1(K.r_half << (32 - K.rs)), hi_mask = set1(~std::int64_t{0xffffffff});
  const __m256i t_half = set1(static_cast<std::int64_t>(K.t_half << S.a));
  const __m256i w_half = set1(static_cast<std::int64_t>(K.w_half << S.b)), w_cut = set1(K.w_cut);
  const __m256i sh_mask = set1(K.k_max > 1 ? (std::int64_t{1} << (33 - K.k_max)) - 1 : 0xffffffff);
  const __m256i c_mask = set1(K.c_mask), c_half = set1(K.c_half << (32 - K.cs));
  const __m256i one32 = _mm256_set1_epi32(static_cast<std::int32_t>(K.one));
  const __m256i p_half = set1(K.p_half), y_half = set1(K.y_half), low32 = set1(0xffffffff);
  const __m256i o_half = set1(static_cast<std::int64_t>(K.o_half)), o_max = set1(K.o_max);
  // Three passes over the block (stages 1-2, 3-4, 5), each with short
  // dependency chains, so that many independent groups are in flight. Eight
  // samples enter as 32-bit lanes: group 2g holds the even samples of the
  // g-th eight, group 2g + 1 the odd ones (dwords moved down by a shuffle).
  constexpr std::size_t kMax = 128 / 4;
  __m256i TH[kMax], CC[kMax / 2], KF[kMax / 2];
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
      // Sign set while the sample is not behind (t_le0).
      const __m256i front = _mm256_sub_epi64(qf, two);
      // Q = q 2^a (q's rounding, then a zero bits), saturated.
      const __m256i qr = _mm256_add_epi64(qf, q_half);
      __m256i Q = _mm256_and_si256(q_shift >= 0 ? srl(qr, q_shift) : sll(qr, -q_shift), q_low);
      Q = sel_neg(Q, q_max, _mm256_sub_epi64(q_max, Q));
      // Stage 2.
      const __m256i rp = lookup4(A.R, _mm256_and_si256(srl(Q, r_shift), ri_mask));
      const __m256i rv = _mm256_add_epi64(_mm256_and_si256(rp, hi_mask),
                                          _mm256_add_epi64(_mm256_mul_epu32(rp, _mm256_and_si256(Q, r_mask)), r_half));
      const __m256i r = hi_both(rv);
      const __m256i th = _mm256_add_epi64(_mm256_mul_epu32(hi_both(Q), r), hi32(_mm256_add_epi64(_mm256_mul_epu32(Q, r), t_half)));
      TH[j] = _mm256_or_si256(th, _mm256_andnot_si256(front, sign));  // theta2, and t_le0 as the sign bit
    }
  }
  if (!_mm256_testz_si256(acc, _mm256_set1_epi32(static_cast<std::int32_t>(A.code_bad_bits))) || A.n_mat == 0 ||
      !_mm_testz_si128(_mm_subs_epu16(macc, _mm_set1_epi16(static_cast<short>(A.n_mat - 1))), _mm_set1_epi16(-1)))
    return false;
  for (std::size_t g = 0; g < steps / 2; ++g) {
    __m256i CVs[2], MH[2], OK[2];
    for (int e = 0; e < 2; ++e) {
    const std::size_t j = 2 * g + e;
    const std::uint16_t* mi = b.material + base + 8 * g + e;  // every other sample
    const __m256i mat = _mm256_set_epi64x(A.mat[mi[6]], A.mat[mi[4]], A.mat[mi[2]], A.mat[mi[0]]);
    // Stage 3.
    const __m256i th = _mm256_andnot_si256(sign, TH[j]);
    const __m256i mhi = hi_both(mat);  // the k flags at the top of both dwords
    const __m256i thh = hi_both(th), sh = _mm256_and_si256(mhi, sh_mask);
    const __m256i H = _mm256_mul_epu32(sh, thh);
    const __m256i M = _mm256_add_epi64(_mm256_mul_epu32(sh, th), _mm256_mul_epu32(mat, thh));
    const __m256i wr = _mm256_add_epi64(_mm256_add_epi64(_mm256_bslli_epi128(H, 4), M),
                                        hi32(_mm256_add_epi64(_mm256_mul_epu32(mat, th), w_half)));
    const __m256i live = _mm256_sub_epi64(wr, w_cut);  // sign set: not cut
    OK[e] = _mm256_andnot_si256(TH[j], live);  // sign set: neither behind nor cut
    const __m256i w = sel_neg(zero_b, wr, live);
    // Stage 4 up to the interpolation: c_i in the high dword.
    const __m256i cp = lookup4(A.C, srl(w, K.cs));
    CVs[e] = _mm256_add_epi64(_mm256_and_si256(cp, hi_mask),
                              _mm256_add_epi64(_mm256_mul_epi32(cp, _mm256_and_si256(w, c_mask)), c_half));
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
          const __m256i cf = _mm256_set_epi64x(A.coef[mi[6]], A.coef[mi[4]], A.coef[mi[2]], A.coef[mi[0]]);
          const __m256i o = srl(_mm256_add_epi64(_mm256_mul_epu32(cf, YY[e]), o_half), K.os);
          O[e] = sel_neg(o, o_max, _mm256_sub_epi64(o_max, o));
        }
      }
      store8(out + at, O[0], O[1]);
    }
  }
  return true;
}

// batch_avx2 for a k_max of 1..16 (simd_fits() checks the range).
using BatchFn = bool (*)(const SimdArgs&, const InputBatch&, std::size_t, std::size_t, std::int64_t*,
                         std::int64_t*);
template <int... I>
BatchFn batch_avx2_pick(int k_max, std::integer_sequence<int, I...>) {
  static constexpr BatchFn fns[] = {&batch_avx2<I + 1>...};
  return fns[k_max - 1];
}
BatchFn batch_avx2_for(const Kernel& K) {
  if (K == kDefaultKernel) return &batch_avx2<kDefaultKernel.k_max, true>;
  return batch_avx2_pick(K.k_max, std::make_integer_sequence<int, 16>{});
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
  std::int64_t q = stage_q(K, q_full);
  const bool q_hi = clamp_q_range(K, q);  // output 0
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
  const std::int64_t y = (t_le0 || q_hi || cut) ? 0 : y_pre;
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
    t->q_hi = q_hi;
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
  if (q < 0 || q > k_.q_lim)
    throw DomainError("q code", static_cast<double>(q), "0.." + std::to_string(k_.q_lim) + " (the R table's range)");
  return stage_r(k_, r_.entries.data(), q);
}

std::int64_t UnitModel::c_interp(std::int64_t w) const {
  if (w < 0 || w >= w_cut_) throw DomainError("w code", static_cast<double>(w), "0 <= w < w_cut");
  return clamp_c(k_, stage_c_interp(k_, c_.entries.data(), w));
}

std::uint32_t UnitModel::add_material(const MaterialSpec& m) {
  if (mats_.size() >= 65535) throw DomainError("materials", mats_.size(), "at most 65535");
  mats_.push_back(quantize_material(cfg_, m));
  add_material_arrays(mats_.back());
  return static_cast<std::uint32_t>(mats_.size() - 1);
}

std::int64_t UnitModel::quantize_n(double n) const {
  if (!std::isfinite(n)) throw DomainError("n", n, "a finite n");
  return fx::from_double(n, cfg_.n_fmt(), fx::Rounding::half_up, fx::Overflow::saturate);
}

MaterialConsts UnitModel::pixel_consts(const MaterialConsts& m, std::int64_t n_code) const {
  if (!m.per_pixel) return m;
  const fx::Format nf = cfg_.n_fmt();
  if (n_code < 0 || n_code > nf.max_raw())
    throw DomainError("n code", static_cast<double>(n_code), "0.." + std::to_string(nf.max_raw()) + " (" + nf.str() + ")");
  // Both products are exact (at most 24 + 62 bits) before their one rounding.
  const int sh = cfg_.n_frac_bits + cfg_.n_int_bits;  // both slopes carry n_int_bits more
  MaterialConsts p = m;
  const fx::i128 s2 = fx::shift_round(fx::i128{n_code} * m.s2_slope, sh, cfg_.rounding);
  p.s2 = static_cast<std::int64_t>(std::min<fx::i128>(s2, cfg_.s2_fmt().max_raw()));
  if (cfg_.normalise) {
    const fx::i128 c = fx::shift_round(fx::i128{n_code} * m.coef_slope, sh, cfg_.rounding) + m.coef_offset;
    p.coef = static_cast<std::int64_t>(std::clamp<fx::i128>(c, 0, cfg_.coef_fmt().max_raw()));
  }
  return p;
}

UnitOutput UnitModel::eval(const InputCodes& in, std::uint32_t material, std::int64_t n_code) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  const MaterialConsts& m = mats_[material];
  if (m.per_pixel) return run<false>(in.data(), pixel_consts(m, n_code), nullptr);
  return run<false>(in.data(), m, nullptr);
}

StageTrace UnitModel::trace(const InputCodes& in, std::uint32_t material, std::int64_t n_code) const {
  check_codes(in);
  if (material >= mats_.size())
    throw DomainError("material", material, "an index below " + std::to_string(mats_.size()));
  StageTrace t;
  t.in = in;
  t.material = material;
  t.per_pixel = mats_[material].per_pixel;
  t.n_code = t.per_pixel ? n_code : 0;
  run<true>(in.data(), pixel_consts(mats_[material], n_code), &t);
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
  const bool is_default = k_ == kDefaultKernel;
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
  const auto avx2_fn = simd_ok_ ? batch_avx2_for(k_) : nullptr;
  for (std::size_t base = 0; base < b.size; base += kBlock) {
    const std::size_t n = std::min(kBlock, b.size - base);
    std::size_t done = 0;
    if (simd_ok_) {
      // The AVX2 path checks its own samples (pass 1) and returns false on a
      // bad one, before writing; the scalar check below then names it.
      done = n & ~std::size_t{7};
      const SimdArgs A{&k_,
                       simd_shape(k_),
                       reinterpret_cast<const long long*>(r_pair_.data()),
                       reinterpret_cast<const long long*>(c_pair_.data()),
                       reinterpret_cast<const long long*>(mat_s2k_.data()),
                       reinterpret_cast<const long long*>(mat_coef_.data()),
                       static_cast<std::int64_t>(r_pair_.size()) - 1,
                       std::uint32_t{1} << (cfg_.input_bits - 1),
                       ~((std::uint32_t{1} << cfg_.input_bits) - 1),
                       nm};
      if (done && !avx2_fn(A, b, base, done, y, out)) {
        check_block(b, base, done);  // throws
        done = 0;                    // (unreachable: the block once more, scalar)
      }
    }
    if (done < n) {
      check_block(b, base + done, n - done);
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
  if (t.per_pixel) line("n (per pixel)", t.n_code);
  line("d0", t.d[0]);
  line("d1", t.d[1]);
  line("d2", t.d[2]);
  line("q_full", t.q_full);
  o << "t_le0 = " << t.t_le0 << "\n";
  o << "q_hi = " << t.q_hi << "\n";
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
