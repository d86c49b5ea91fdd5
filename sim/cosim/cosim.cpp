#include "cosim.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "cosim_harness.hpp"
#include "random_vectors.hpp"
#include "runtime_verilate.hpp"
#include "domain.hpp"
#include "quant_error.hpp"
#include "rtl_emit.hpp"

namespace lobefx::cosim {

const std::vector<std::string>& configs() { return rtl_config_names(); }

std::shared_ptr<const UnitModel> golden_model(const std::string& config) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const UnitModel>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(config);
  if (it != cache.end()) return it->second;
  auto m = std::make_shared<const UnitModel>(rtl_config(config));
  cache[config] = m;
  return m;
}

std::unique_ptr<Harness> make_harness(const std::string& config) { return named_unit(config)->make_harness(); }

RunResult Harness::run(const VectorSource& src, const RunOptions& o) {
  return run(src, Reference{}, o);  // empty: the golden model, in batch
}

std::string Mismatch::report() const {
  std::ostringstream o;
  o << "MISMATCH at vector " << index << " (output handshake in cycle " << cycle << ")\n"
    << "  input: nx ny nz hx hy hz = " << v.in[0] << " " << v.in[1] << " " << v.in[2] << " "
    << v.in[3] << " " << v.in[4] << " " << v.in[5] << ", material " << v.material << ", n code " << v.n << "\n"
    << "  rtl:   y = " << rtl.y << " out = " << rtl.out << "\n"
    << "  model: y = " << model.y << " out = " << model.out << "\n"
    << "--- model stages (core/fixed/unit_model.hpp names) ---\n"
    << model_stages;
  if (!rtl_stages.empty()) o << "--- rtl stage outputs (lobefx_top q1 z1 t2 w3 z3 c4 y5) ---\n" << rtl_stages;
  if (!stage_at_fault.empty()) o << "--- first stage that differs: " << stage_at_fault << "\n";
  if (!trace_file.empty()) o << "--- waveform around it: " << trace_file << "\n";
  return o.str();
}

namespace {

double uniform(detail::Rng& r) { return static_cast<double>(r.next() >> 11) * 0x1.0p-53; }

Vec3 unit_vector(detail::Rng& r) {
  for (;;) {
    const double x = 2 * uniform(r) - 1, y = 2 * uniform(r) - 1, z = 2 * uniform(r) - 1;
    const double l2 = x * x + y * y + z * z;
    if (l2 > 1e-4 && l2 <= 1) {
      const double l = std::sqrt(l2);
      return {x / l, y / l, z / l};
    }
  }
}

// H at angle x from N (unit), about an axis from a.
Vec3 rotate_towards(const Vec3& n, const Vec3& a, double x) {
  // p = a - (a.n) n, normalised: a unit vector perpendicular to n.
  const double d = a.x * n.x + a.y * n.y + a.z * n.z;
  Vec3 p{a.x - d * n.x, a.y - d * n.y, a.z - d * n.z};
  double l = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  if (l < 1e-9) {
    p = std::abs(n.x) < 0.9 ? Vec3{0, -n.z, n.y} : Vec3{-n.z, 0, n.x};
    l = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  }
  p = {p.x / l, p.y / l, p.z / l};
  const double c = std::cos(x), s = std::sin(x);
  return {c * n.x + s * p.x, c * n.y + s * p.y, c * n.z + s * p.z};
}

double cutoff_angle(double n, int k) { return (M_PI / 2) / std::sqrt(0.95 * n / k); }

// Integer square root: the largest r with r * r <= v (v >= 0).
std::int64_t isqrt(std::int64_t v) {
  if (v <= 0) return 0;
  auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(v)));
  while (r * r > v) --r;
  while ((r + 1) * (r + 1) <= v) ++r;
  return r;
}

}  // namespace

std::pair<std::int64_t, std::int64_t> q_full_window(const UnitModel& m, std::int64_t q) {
  const UnitConfig& c = m.config();
  const int qs = c.qfull_frac() - c.q_frac;
  if (qs <= 0) {  // an exact left shift: one q_full, if any
    const std::int64_t step = std::int64_t{1} << -qs;
    if (q % step != 0) return {1, 0};
    return {q / step, q / step};
  }
  const std::int64_t half = c.rounding == fx::Rounding::half_up ? std::int64_t{1} << (qs - 1) : 0;
  return {std::max<std::int64_t>(0, (q << qs) - half), (q << qs) - half + (std::int64_t{1} << qs) - 1};
}

std::optional<InputCodes> codes_for_q_full(const UnitModel& m, std::int64_t lo, std::int64_t hi) {
  if (hi < lo || hi < 0) return std::nullopt;
  lo = std::max<std::int64_t>(lo, 0);
  const fx::Format f = m.config().input_fmt();
  const std::int64_t cmax = f.max_raw(), cmin = f.min_raw();
  auto confirmed = [&](const InputCodes& c) -> std::optional<InputCodes> {
    const std::int64_t q = m.trace(c, 0).q_full;
    if (q >= lo && q <= hi) return c;
    return std::nullopt;
  };
  if (m.config().mode == AngleMode::chord) {
    // N = (d0, 0, d2), H = (0, -d1, 0): q_full = d0^2 + d1^2 + d2^2, nearly
    // unit and perpendicular N and H near q = 2.
    auto codes = [&](std::int64_t d0, std::int64_t d1, std::int64_t d2) {
      return InputCodes{d0, 0, d2, 0, -d1, 0};
    };
    if (f.width <= 7) {  // every d
      for (std::int64_t d0 = 0; d0 <= cmax; ++d0)
        for (std::int64_t d1 = 0; d1 <= -cmin; ++d1)
          for (std::int64_t d2 = 0; d2 <= cmax; ++d2) {
            const std::int64_t s = d0 * d0 + d1 * d1 + d2 * d2;
            if (s >= lo && s <= hi) return confirmed(codes(d0, d1, d2));
          }
      return std::nullopt;
    }
    // A greedy sum of three squares aimed at hi: its shortfall is tiny
    // against any window of a rounding's width; a few starts find one.
    const std::int64_t start = std::min(cmax, isqrt(hi));
    for (std::int64_t j = 0; j < 4096 && start - j >= 0; ++j) {
      const std::int64_t d0 = start - j;
      const std::int64_t r0 = hi - d0 * d0;
      for (std::int64_t e = 0; e < 4; ++e) {
        const std::int64_t d1 = std::min(-cmin, isqrt(r0)) - e;
        if (d1 < 0) break;
        const std::int64_t r1 = r0 - d1 * d1;
        const std::int64_t d2 = std::min(cmax, isqrt(r1));
        const std::int64_t s = d0 * d0 + d1 * d1 + d2 * d2;
        if (s >= lo && s <= hi) return confirmed(codes(d0, d1, d2));
      }
    }
    return std::nullopt;
  }
  // Dot: q_full = max(0, 2 - 2p) with p = N.H at 2F fraction bits; N =
  // (max, max, 1) and H aimed at a p in the window's range.
  const std::int64_t two = std::int64_t{1} << (m.config().qfull_frac() + 1);
  const std::int64_t p_lo = (two - hi + 1) / 2;                // 2 - 2p <= hi
  const std::int64_t p_hi = lo == 0 ? p_lo + cmax : (two - lo) / 2;  // 2 - 2p >= lo
  for (const std::int64_t p : {p_lo, p_lo + (p_hi - p_lo) / 2, p_hi}) {
    if (p < p_lo || p > p_hi) continue;
    const std::int64_t h0 = std::clamp<std::int64_t>(p / cmax, cmin, cmax);
    const std::int64_t r0 = p - cmax * h0;
    const std::int64_t h1 = std::clamp<std::int64_t>(r0 / cmax, cmin, cmax);
    const std::int64_t h2 = std::clamp<std::int64_t>(r0 - cmax * h1, cmin, cmax);
    if (cmax * (h0 + h1) + h2 == p)
      if (auto c = confirmed({cmax, cmax, 1, h0, h1, h2})) return c;
  }
  return std::nullopt;
}

std::optional<InputCodes> codes_for_q(const UnitModel& m, std::int64_t q) {
  const auto [lo, hi] = q_full_window(m, q);
  auto c = codes_for_q_full(m, lo, hi);
  if (c && m.trace(*c, 0).q_full < (std::int64_t{1} << (m.config().qfull_frac() + 1))) return c;
  return std::nullopt;  // (q >= 2 is t_le0's, not this q's)
}

std::int64_t w_r_of_q(const UnitModel& m, std::int64_t s2, std::int64_t q) {
  const UnitConfig& c = m.config();
  const fx::i128 t = fx::shift_round(fx::i128{q} * m.r_interp(q), c.q_frac + c.r_frac - c.theta2_frac, c.rounding);
  const std::int64_t theta2 = static_cast<std::int64_t>(std::min<fx::i128>(t, c.theta2_fmt().max_raw()));
  return static_cast<std::int64_t>(fx::shift_round(fx::i128{s2} * theta2, c.s2_frac + c.theta2_frac - c.w_frac, c.rounding));
}

std::int64_t c_unclamped(const UnitModel& m, std::int64_t w) {
  const UnitConfig& c = m.config();
  const int cs = c.w_frac + 2 - c.c_addr_bits;
  const auto& C = m.c_table().entries;
  const auto i = static_cast<std::size_t>(w >> cs);
  const std::int64_t f = w & ((std::int64_t{1} << cs) - 1);
  return C[i] + static_cast<std::int64_t>(fx::shift_round(fx::i128{C[i + 1] - C[i]} * f, cs, c.rounding));
}

namespace {

// The largest q the R table covers (q_lim of unit_model.hpp).
std::int64_t q_limit(const UnitConfig& c) { return (std::int64_t{1} << (c.q_frac + 1 - c.r_range_bits)) - 1; }

// The smallest q code whose w reaches the cut (or `at`) for this s2 (q_lim + 1: none).
std::int64_t first_cut_q(const UnitModel& m, std::int64_t s2, std::int64_t at = -1) {
  if (at < 0) at = m.w_cut();
  std::int64_t a = 0, b = q_limit(m.config()) + 1;  // w_r(b) >= cut by convention
  while (a < b) {
    const std::int64_t mid = a + (b - a) / 2;
    if (w_r_of_q(m, s2, mid) >= at) b = mid;
    else a = mid + 1;
  }
  return a;
}

// The corners of stage 1 that need no material: q within half a q ulp below
// 2 (it rounds up to 2.0 and saturates: t_le0 stays low), q = q_max without
// saturating, q = 2 exactly (t_le0's boundary), the R table's range cut (q at
// q_lim and one past it).
std::vector<InputCodes> stage_q_corners(const UnitModel& m) {
  const UnitConfig& c = m.config();
  const std::int64_t two = std::int64_t{1} << (c.qfull_frac() + 1);
  const std::int64_t q_max = c.q_fmt().max_raw();
  std::vector<InputCodes> v;
  auto add = [&](const std::optional<InputCodes>& x) {
    if (x) v.push_back(*x);
  };
  // Rounds to 2^(QF+1), past q_max, while q_full < 2.
  const auto sat = q_full_window(m, q_max + 1);
  add(codes_for_q_full(m, sat.first, std::min(sat.second, two - 1)));
  add(codes_for_q_full(m, sat.first, sat.first));  // the window's low end, where it exists
  add(codes_for_q(m, q_max));
  add(codes_for_q_full(m, two, two));
  if (c.r_range_bits > 0) {
    add(codes_for_q(m, q_limit(c)));
    add(codes_for_q(m, q_limit(c) + 1));
  }
  return v;
}

}  // namespace

Vector random_vector(const UnitModel& m, std::uint64_t seed, std::uint64_t i) {
  return RandomVectors(m, seed).at(i);
}

VectorSource random_source(const UnitModel& m, std::uint64_t seed, std::uint64_t count) {
  return RandomSource{std::make_shared<const RandomVectors>(m, seed), 0, count, nullptr};
}

VectorSource list_source(std::vector<Vector> vs) {
  auto p = std::make_shared<std::vector<Vector>>(std::move(vs));
  return [p](std::uint64_t i, Vector& v) {
    if (i >= p->size()) return false;
    v = (*p)[i];
    return true;
  };
}

std::vector<Vector> directed_vectors(const UnitModel& m) {
  std::vector<Vector> out;
  const fx::Format f = m.config().input_fmt();
  const std::int64_t lo = f.min_raw(), hi = f.max_raw();
  detail::Rng r(12345);
  const Vec3 dirs[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {-1, 0, 0},
                       {0.6, 0.0, 0.8}, {0.48, 0.6, 0.64}, {-0.36, 0.48, -0.8}};
  // Each material; a per-pixel one at both ends of its n range and with
  // the n input's extreme codes.
  struct Case {
    std::uint32_t mi, n_code;
    double g;
  };
  std::vector<Case> cases;
  // A Blinn unit's lobe reaches to where cos^n falls to 2^-(y_frac + 2).
  const bool bl = m.config().blinn(), lut = m.config().lut();
  auto cut_angle = [&](double n, int k) {
    return bl || lut ? blinn_zero_angle(std::max(n, 2.0), m.config().y_frac) : cutoff_angle(n, k);
  };
  for (std::uint32_t mi = 0; mi < m.materials().size(); ++mi) {
    const MaterialConsts& mc = m.materials()[mi];
    if (!mc.per_pixel) {
      cases.push_back({mi, 0, cut_angle(mc.n, mc.k)});
      continue;
    }
    for (double nv : {mc.n_lo, mc.n}) {
      const auto code = static_cast<std::uint32_t>(m.quantize_n(nv));
      cases.push_back({mi, code, cut_angle(m.n_value(code), mc.k)});
    }
    const auto top = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
    cases.push_back({mi, top, cut_angle(m.n_value(top), mc.k)});
    cases.push_back({mi, 0, cut_angle(mc.n, mc.k)});  // n = 0: s2 = 0, coef = the offset
  }
  const std::vector<InputCodes> q_corners = stage_q_corners(m);
  for (const Case& cs : cases) {
    const std::uint32_t mi = cs.mi;
    auto add = [&](const InputCodes& c) { out.push_back({c, mi, cs.n_code}); };
    auto add_angle = [&](const Vec3& n, const Vec3& a, double x) {
      add(m.quantize(n, rotate_towards(n, a, x)));
    };
    const double g = cs.g;
    // x = 0: N = H, on and off the axes (the axis 1.0 saturates to 1 - ulp).
    for (const Vec3& d : dirs) add(m.quantize(d, d));
    add({0, 0, 0, 0, 0, 0});
    add({hi, hi, hi, hi, hi, hi});
    add({lo, lo, lo, lo, lo, lo});
    // Around the cutoff, finer and finer.
    for (const Vec3& d : dirs) {
      for (int s = -20; s <= 20; ++s) add_angle(d, unit_vector(r), g * (1 + s * 1e-3));
      for (double e : {1e-6, 1e-5, 1e-4}) {
        add_angle(d, dirs[2], g * (1 - e));
        add_angle(d, dirs[2], g * (1 + e));
      }
      // The lobe itself.
      for (int s = 1; s < 16; ++s) add_angle(d, unit_vector(r), g * s / 16.0);
      // t <= 0: N.H = 0 (and either side), opposite vectors.
      for (double x : {M_PI / 2 - 1e-3, M_PI / 2, M_PI / 2 + 1e-3, 2.0, M_PI - 1e-3, M_PI})
        add_angle(d, unit_vector(r), x);
    }
    // The largest |N-H|: extreme codes against each other.
    add({hi, hi, hi, lo, lo, lo});
    add({lo, lo, lo, hi, hi, hi});
    add({hi, 0, 0, lo, 0, 0});
    add({0, lo, 0, 0, hi, 0});
    // Every combination of {lo, 0, hi} in N against 0 / hi / lo in H.
    const std::int64_t e3[3] = {lo, 0, hi};
    for (int a = 0; a < 27; ++a)
      for (int h = 0; h < 3; ++h)
        add({e3[a % 3], e3[(a / 3) % 3], e3[a / 9], e3[h], e3[(h + 1) % 3], e3[(h + 2) % 3]});
    // One-code steps off x = 0 (the smallest nonzero q).
    for (std::int64_t d1 : {1, -1, 2}) {
      add({hi, 0, 0, hi - std::abs(d1), 0, 0});
      add({0, 0, hi, d1, 0, hi});
      add({0, 0, lo, 0, d1, lo});
    }
    // Stage 1's saturation of q and the R table's range cut.
    for (const InputCodes& c : q_corners) add(c);
    // lut: the ends of the table's intervals (q = i 2^rs and the code below),
    // the first 256 of them; it has no w and no cut.
    if (lut) {
      const int rs = m.shape().rs;
      for (std::int64_t i = 1; i <= std::min<std::int64_t>(256, std::int64_t{1} << m.config().r_addr_bits); ++i)
        for (std::int64_t q : {(i << rs) - 1, i << rs})
          if (q <= q_limit(m.config()))
            if (const auto c = codes_for_q(m, q)) add(*c);
      continue;
    }
    // The cut: the first q whose w reaches it and the nearest q below (each
    // the nearest one that input codes can give).
    const std::int64_t s2 = m.pixel_consts(m.materials()[mi], cs.n_code).s2;
    const std::int64_t q_lim = q_limit(m.config());
    const std::int64_t qc = first_cut_q(m, s2);
    for (std::int64_t q = qc; q <= q_lim && q < qc + 64; ++q)
      if (const auto c = codes_for_q(m, q)) {
        add(*c);
        break;
      }
    for (std::int64_t q = std::min(qc, q_lim + 1) - 1; q >= 0 && q > qc - 65; --q)
      if (const auto c = codes_for_q(m, q)) {
        add(*c);
        break;
      }
    // Blinn: each step of the shift by w's integer part e (the first q whose
    // w reaches e 2^w_frac, and the q below it).
    if (bl)
      for (std::int64_t e = 1; (e << m.config().w_frac) < m.w_cut(); ++e) {
        const std::int64_t qe = first_cut_q(m, s2, e << m.config().w_frac);
        for (std::int64_t q = qe; q <= q_lim && q < qe + 64; ++q)
          if (const auto c = codes_for_q(m, q)) {
            add(*c);
            break;
          }
        for (std::int64_t q = std::min(qe, q_lim + 1) - 1; q >= 0 && q > qe - 65; --q)
          if (const auto c = codes_for_q(m, q)) {
            add(*c);
            break;
          }
      }
    // Below the cut, where C's interpolation dips under 0 (clamped to 0; not Blinn's E).
    if (!bl && qc <= q_lim && c_unclamped(m, m.w_cut() - 1) < 0) {
      for (std::int64_t q = qc - 1; q >= 0 && q > qc - (1 << 16); --q) {
        const std::int64_t w = w_r_of_q(m, s2, q);
        if (w >= m.w_cut() || c_unclamped(m, w) >= 0) {
          if (w < m.w_cut() && c_unclamped(m, w) > 0) break;  // above 0 from here down
          continue;
        }
        if (const auto c = codes_for_q(m, q)) {
          add(*c);
          break;
        }
      }
    }
  }
  return out;
}

double Progress::eta_seconds() const {
  if (total == 0 || done == 0 || seconds <= 0) return -1;
  return done >= total ? 0 : static_cast<double>(total - done) / rate();
}

std::string Progress::line() const {
  char b[160];
  const double r = rate();
  const char* unit = r >= 1e6 ? "M" : r >= 1e3 ? "k" : "";
  const double rs = r >= 1e6 ? r / 1e6 : r >= 1e3 ? r / 1e3 : r;
  std::string s = std::to_string(done);
  if (total > 0) {
    std::snprintf(b, sizeof b, " / %llu vectors (%.1f %%)", static_cast<unsigned long long>(total),
                  100.0 * static_cast<double>(done) / static_cast<double>(total));
    s += b;
  } else {
    s += " vectors";
  }
  std::snprintf(b, sizeof b, ", %.3g%s vectors/s", rs, unit);
  s += b;
  const double eta = eta_seconds();
  if (eta >= 0) {
    if (eta < 120) std::snprintf(b, sizeof b, ", ETA %.0f s", eta);
    else std::snprintf(b, sizeof b, ", ETA %.1f min", eta / 60);
    s += b;
  }
  return s;
}

std::uint64_t campaign_blocks(std::uint64_t vectors) { return (vectors + kBlockVectors - 1) / kBlockVectors; }

namespace {

// The driver's seed of block b: the campaign's seed for block 0 (a run of one
// block is the run it always was), a mix of (seed, b) for the others.
std::uint64_t block_seed(std::uint64_t seed, std::uint64_t b) {
  if (b == 0) return seed;
  detail::Rng r(seed ^ (b * 0xd1b54a32d192ed03ULL));
  return r.next();
}

}  // namespace

CosimResult run_cosim(const CosimOptions& o, const Reference* ref) {
  if (o.jobs < 1) throw DomainError("jobs", o.jobs, ">= 1");
  if (!(o.stall >= 0 && o.stall < 1)) throw DomainError("stall", o.stall, "0 <= P < 1");
  if (!(o.gap >= 0 && o.gap < 1)) throw DomainError("gap", o.gap, "0 <= P < 1");
  if (o.shard_count < 1 || o.shard_index >= o.shard_count)
    throw std::invalid_argument("run_cosim: shard " + std::to_string(o.shard_index) + "/" +
                                std::to_string(o.shard_count) + ": the index must be below the count");
  if (!o.model != !o.make_harness) throw std::invalid_argument("run_cosim: model and make_harness go together");
  // Waveform files that cannot be written: an error now, not after the run.
  if (!o.trace_file.empty()) detail::check_creatable(o.trace_file, "trace file");
  if (!o.mismatch_trace.empty()) detail::check_creatable(o.mismatch_trace, "mismatch trace file");
  auto model = o.model ? o.model : golden_model(o.config);
  const std::uint64_t nb = campaign_blocks(o.vectors);
  const std::uint64_t b0 = o.shard_index * nb / o.shard_count, b1 = (o.shard_index + 1) * nb / o.shard_count;
  // The corners go first in block 0, and number every vector after them,
  // whether this shard holds block 0 or not.
  auto corners = std::make_shared<const std::vector<Vector>>(o.directed ? directed_vectors(*model)
                                                                        : std::vector<Vector>{});
  const std::uint64_t d_all = corners->size();
  const std::uint64_t d = b0 == 0 && b1 > 0 ? d_all : 0;  // in this run
  auto gen = std::make_shared<const RandomVectors>(*model, o.seed);
  auto block_source = [&](std::uint64_t b) {
    const std::uint64_t lo = b * kBlockVectors, hi = std::min(o.vectors, lo + kBlockVectors);
    return RandomSource{gen, lo, hi - lo, b == 0 && d > 0 ? corners : nullptr};
  };
  // The campaign's number of a vector at position i of block b.
  auto global_index = [&](std::uint64_t b, std::uint64_t i) { return b == 0 ? i : d_all + b * kBlockVectors + i; };
  const std::string mismatch_trace =
      o.mismatch_trace.empty() ? "lobefx_cosim_" + o.config + "_mismatch.fst" : o.mismatch_trace;

  const std::uint64_t total = (b1 > b0 ? std::min(o.vectors, b1 * kBlockVectors) - b0 * kBlockVectors : 0) + d;
  const int J = static_cast<int>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(o.jobs, b1 - b0)));
  std::vector<RunResult> rs(b1 - b0);
  std::vector<std::string> errors(J);
  std::atomic<std::uint64_t> next{b0};
  const auto t0 = std::chrono::steady_clock::now();
  // Progress: after each block, at most once an interval.
  std::mutex progress_mu;
  std::uint64_t done = 0;
  auto last_progress = t0;
  auto block_done = [&](std::uint64_t vectors) {
    if (!o.progress) return;
    std::lock_guard<std::mutex> lock(progress_mu);
    done += vectors;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() < o.progress_interval) return;
    last_progress = now;
    Progress all;
    all.done = done;
    all.total = total;
    all.seconds = std::chrono::duration<double>(now - t0).count();
    o.progress(all);
  };
  auto options_of = [&](std::uint64_t b) {
    RunOptions ro;
    ro.seed = block_seed(o.seed, b);
    ro.stall = o.stall;
    ro.gap = o.gap;
    ro.rand_reset = o.rand_reset;
    ro.rand_seed = o.rand_seed + static_cast<std::uint32_t>(b);
    return ro;
  };
  auto job = [&](int j) {
    try {
      auto h = o.make_harness ? o.make_harness() : make_harness(o.config);
      for (std::uint64_t b; (b = next++) < b1;) {
        RunOptions ro = options_of(b);
        if (b == b0) ro.trace_file = o.trace_file;
        const VectorSource src = block_source(b);
        rs[b - b0] = ref ? h->run(src, *ref, ro) : h->run(src, ro);
        block_done(rs[b - b0].vectors);
      }
    } catch (const std::exception& e) {
      errors[j] = e.what();
    }
  };
  if (J == 1) {
    job(0);
  } else {
    std::vector<std::thread> ts;
    for (int j = 0; j < J; ++j) ts.emplace_back(job, j);
    for (auto& t : ts) t.join();
  }
  for (const auto& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
  CosimResult c;
  c.config = o.config;
  c.seed = o.seed;
  c.jobs = o.jobs;
  c.random_vectors = o.vectors;
  c.directed_vectors = d;
  c.directed_corners = d_all;
  c.unit_latency = static_cast<std::uint64_t>(model->shape().latency);
  c.directed = o.directed;
  c.stall = o.stall;
  c.gap = o.gap;
  c.shard_index = o.shard_index;
  c.shard_count = o.shard_count;
  c.blocks = nb;
  c.first_block = b0;
  c.end_block = b1;
  bool first_lat = true;
  for (std::uint64_t b = b0; b < b1; ++b) {
    const RunResult& r = rs[b - b0];
    c.vectors += r.vectors;
    c.mismatches += r.mismatches;
    c.lost += r.lost;
    c.extra += r.extra;
    c.cycles += r.cycles;
    c.busy_cycles += r.busy_cycles();
    c.blocked_cycles += r.blocked_cycles;
    if (r.outputs > 0 && (first_lat || r.latency_min < c.latency_cycles)) {
      c.latency_cycles = r.latency_min;
      first_lat = false;
    }
    if (r.first && !c.first) {
      // The first failing block again, now with the waveform around the
      // mismatch and the RTL's stages of the vector (a deterministic replay).
      RunOptions ro = options_of(b);
      ro.mismatch_trace = mismatch_trace;
      auto h = o.make_harness ? o.make_harness() : make_harness(o.config);
      const VectorSource src = block_source(b);
      const RunResult again = ref ? h->run(src, *ref, ro) : h->run(src, ro);
      c.first = again.first ? *again.first : *r.first;
      c.first->index = global_index(b, c.first->index);
      c.first->block = b;
    }
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.throughput = c.cycles ? static_cast<double>(c.vectors) / static_cast<double>(c.cycles) : 0;
  c.vectors_per_second = c.seconds > 0 ? static_cast<double>(c.vectors) / c.seconds : 0;
  return c;
}

}  // namespace lobefx::cosim
