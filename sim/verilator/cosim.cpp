#include "cosim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "cosim_impl.hpp"
#include "domain.hpp"
#include "rtl_emit.hpp"

namespace lobefx::cosim {

// One per verilated configuration (cosim_<name>.cpp).
std::unique_ptr<Harness> make_harness_default(std::shared_ptr<const UnitModel> m);
std::unique_ptr<Harness> make_harness_narrow(std::shared_ptr<const UnitModel> m);
std::unique_ptr<Harness> make_harness_minimal(std::shared_ptr<const UnitModel> m);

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

std::unique_ptr<Harness> make_harness(const std::string& config) {
  auto m = golden_model(config);  // throws for an unknown name
  if (config == "default") return make_harness_default(m);
  if (config == "narrow") return make_harness_narrow(m);
  return make_harness_minimal(m);
}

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
    << "--- model stages (core/unit_model.hpp names) ---\n"
    << model_stages;
  if (!rtl_stages.empty()) o << "--- rtl stage outputs (lobefx_top q1 z1 t2 w3 z3 c4 y5) ---\n" << rtl_stages;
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
double cutoff_angle(const MaterialConsts& m) { return cutoff_angle(m.per_pixel ? m.n_lo : m.n, m.k); }

}  // namespace

Vector random_vector(const UnitModel& m, std::uint64_t seed, std::uint64_t i) {
  detail::Rng seeder(seed);
  detail::Rng r(seeder.next() ^ (i * 0xd1342543de82ef95ULL));
  r.next();
  Vector v;
  const auto& mats = m.materials();
  v.material = static_cast<std::uint32_t>(r.next() % mats.size());
  const unsigned kind = static_cast<unsigned>(r.next() % 100);
  const fx::Format f = m.config().input_fmt();
  const MaterialConsts& mc = mats[v.material];
  double n_px = mc.n;  // a per-pixel material: n anywhere in its range
  if (mc.per_pixel) {
    const std::int64_t lo = m.quantize_n(mc.n_lo), hi = m.quantize_n(mc.n);
    v.n = static_cast<std::uint32_t>(lo + static_cast<std::int64_t>(r.next() % static_cast<std::uint64_t>(hi - lo + 1)));
    n_px = m.n_value(v.n);
  }
  if (kind < 10) {  // raw codes: anything, including non-unit vectors
    const std::uint64_t span = static_cast<std::uint64_t>(f.max_raw() - f.min_raw() + 1);
    for (auto& c : v.in) c = f.min_raw() + static_cast<std::int64_t>(r.next() % span);
    return v;
  }
  const Vec3 n = unit_vector(r), a = unit_vector(r);
  double x;
  const double g = cutoff_angle(n_px, mc.k);
  if (kind < 25) x = M_PI * uniform(r);               // any angle
  else if (kind < 30) x = g * 1e-3 * uniform(r);      // very near x = 0
  else x = 1.25 * g * uniform(r);                     // the lobe and its cutoff
  // Upstream quantization, half-up and saturating like UnitModel::quantize
  // (a cheaper form of it: these are test inputs, any code is a valid one).
  const Vec3 h = rotate_towards(n, a, x);
  const double sc = std::ldexp(1.0, f.frac);
  const double comps[6] = {n.x, n.y, n.z, h.x, h.y, h.z};
  for (int j = 0; j < 6; ++j) {
    const double t = std::floor(comps[j] * sc + 0.5);
    v.in[j] = t >= static_cast<double>(f.max_raw()) ? f.max_raw()
              : t <= static_cast<double>(f.min_raw()) ? f.min_raw()
                                                        : static_cast<std::int64_t>(t);
  }
  return v;
}

VectorSource random_source(const UnitModel& m, std::uint64_t seed, std::uint64_t count) {
  const UnitModel* mp = &m;
  return [mp, seed, count](std::uint64_t i, Vector& v) {
    if (i >= count) return false;
    v = random_vector(*mp, seed, i);
    return true;
  };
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
  for (std::uint32_t mi = 0; mi < m.materials().size(); ++mi) {
    const MaterialConsts& mc = m.materials()[mi];
    if (!mc.per_pixel) {
      cases.push_back({mi, 0, cutoff_angle(mc)});
      continue;
    }
    for (double nv : {mc.n_lo, mc.n}) {
      const auto code = static_cast<std::uint32_t>(m.quantize_n(nv));
      cases.push_back({mi, code, cutoff_angle(m.n_value(code), mc.k)});
    }
    const auto top = static_cast<std::uint32_t>(m.config().n_fmt().max_raw());
    cases.push_back({mi, top, cutoff_angle(m.n_value(top), mc.k)});
    cases.push_back({mi, 0, cutoff_angle(mc.n, mc.k)});  // n = 0: s2 = 0, coef = the offset
  }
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
  }
  return out;
}

CosimResult run_cosim(const CosimOptions& o, const Reference* ref) {
  if (o.jobs < 1) throw DomainError("jobs", o.jobs, ">= 1");
  if (!(o.stall >= 0 && o.stall < 1)) throw DomainError("stall", o.stall, "0 <= P < 1");
  if (!(o.gap >= 0 && o.gap < 1)) throw DomainError("gap", o.gap, "0 <= P < 1");
  if (!o.model != !o.make_harness) throw std::invalid_argument("run_cosim: model and make_harness go together");
  auto model = o.model ? o.model : golden_model(o.config);
  const std::vector<Vector> corners = o.directed ? directed_vectors(*model) : std::vector<Vector>{};
  const int J = o.jobs;
  std::vector<RunResult> rs(J);
  std::vector<std::string> errors(J);
  const auto t0 = std::chrono::steady_clock::now();
  auto job = [&](int j) {
    try {
      auto h = o.make_harness ? o.make_harness() : make_harness(o.config);
      const std::uint64_t n = o.vectors / J + (static_cast<std::uint64_t>(j) < o.vectors % J ? 1 : 0);
      RunOptions ro;
      ro.seed = o.seed + j;
      ro.stall = o.stall;
      ro.gap = o.gap;
      ro.rand_reset = o.rand_reset;
      ro.rand_seed = o.rand_seed + j;
      if (j == 0) ro.trace_file = o.trace_file;
      ro.mismatch_trace = o.mismatch_trace.empty()
                              ? "lobefx_cosim_" + o.config + "_mismatch.fst"
                              : o.mismatch_trace;
      if (j > 0) ro.mismatch_trace += ".job" + std::to_string(j) + ".fst";
      VectorSource src = random_source(*model, o.seed + j, n);
      if (j == 0 && !corners.empty()) {
        const std::uint64_t d = corners.size();
        src = [&corners, d, rnd = std::move(src)](std::uint64_t i, Vector& v) {
          if (i < d) {
            v = corners[i];
            return true;
          }
          return rnd(i - d, v);
        };
      }
      rs[j] = ref ? h->run(src, *ref, ro) : h->run(src, ro);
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
  c.jobs = J;
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bool first_lat = true;
  for (const auto& r : rs) {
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
    if (r.first && !c.first) c.first = r.first;
  }
  c.throughput = c.cycles ? static_cast<double>(c.vectors) / static_cast<double>(c.cycles) : 0;
  c.vectors_per_second = c.seconds > 0 ? static_cast<double>(c.vectors) / c.seconds : 0;
  return c;
}

}  // namespace lobefx::cosim
