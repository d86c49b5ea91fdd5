#include "stability.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <ostream>

#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "plan.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSweep = 2000;

// Extended-precision forms of the double models, as their references.
double blinn_ld(double x, double n) {
  if (x >= kPi / 2) return 0;
  return static_cast<double>(std::pow(std::cos(static_cast<long double>(x)), (long double)n));
}
double angle_ld(double x, double n, int k, double a) {
  const long double u = std::sqrt((long double)a * n / k) * x;
  if (u >= std::acos(-1.0L) / 2) return 0;
  return static_cast<double>(std::pow(std::cos(u), (long double)k));
}

// N tilted off the axes (an axis-aligned +1 saturates to 1 - ulp), H rotated
// from it by x in the plane x = 0.
constexpr double kTilt = 0.6435011087932844;  // atan2(0.6, 0.8)
Vec3 normal() { return {0, std::sin(kTilt), std::cos(kTilt)}; }
Vec3 half(double x) { return {0, std::sin(kTilt + x), std::cos(kTilt + x)}; }

struct Evaluator {
  std::string name;
  std::function<double(double x, double n, int k)> eval;  // throws DomainError off its domain
  std::function<double(double x, double n, int k)> reference;
  std::string against;
  bool angle_model;  // zero at and past its cutoff
};

struct Sweep {
  bool finite = true, monotone = true, no_wrap = true;
  double worst_rise = 0;  // largest increase between neighbours
};

Sweep sweep(const Evaluator& e, double n, int k) {
  Sweep s;
  const double g = gran(n, k);
  double prev = INFINITY;
  bool zero_seen = false;
  for (int i = 0; i <= kSweep; ++i) {
    const double x = std::min(1.2 * g, kPi) * i / kSweep;
    const double v = e.eval(x, n, k);
    if (!std::isfinite(v)) s.finite = false;
    if (v > prev) s.monotone = false, s.worst_rise = std::max(s.worst_rise, v - prev);
    // A wrap-around shows as a value out of [0, 1] or a jump up by half the range.
    if (v < 0 || v > 1 || v - prev > 0.5) s.no_wrap = false;
    // Past the cutoff an angle model is 0 and must stay 0: part of monotone.
    if (e.angle_model && zero_seen && v != 0) s.monotone = false;
    if (e.angle_model && x >= g) zero_seen = zero_seen || v == 0;
    prev = v;
  }
  return s;
}

std::vector<std::pair<double, int>> cases_nk(int k_max) {
  std::vector<std::pair<double, int>> v;
  for (double n : {2.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6})
    for (int k = 1; k <= k_max && k < n && kModA * n >= k; ++k) v.push_back({n, k});
  for (double n : {3.0, 4.0, 6.0})  // k = n - 1 for small n
    if (n - 1 <= k_max) v.push_back({n, static_cast<int>(n) - 1});
  return v;
}

StabilityRow row(std::string evaluator, std::string case_name, double n, int k, double x) {
  StabilityRow r;
  r.evaluator = std::move(evaluator);
  r.case_name = std::move(case_name);
  r.n = n;
  r.k = k;
  r.x = x;
  return r;
}

}  // namespace

std::vector<StabilityRow> stability_table(int k_max, int output_bits) {
  std::vector<StabilityRow> rows;

  // The fixed-point unit, sized for the whole n range of the table.
  std::vector<std::unique_ptr<UnitModel>> units;
  std::vector<std::map<std::pair<double, int>, std::uint32_t>> mat(2);
  for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
    units.push_back(std::make_unique<UnitModel>(
        sized_config(output_bits, 4, 24, mode, k_max, true, 1e6, coef(1e6, 1) * 1.01)));
  auto material = [&](int u, double n, int k) {
    auto [it, added] = mat[u].try_emplace({n, k}, 0);
    if (added) it->second = units[u]->add_material(n, k);
    return it->second;
  };
  auto fixed_eval = [&](int u) {
    return [&, u](double x, double n, int k) {
      const UnitModel& m = *units[u];
      return m.y_value(m.eval(m.quantize(normal(), half(x)), material(u, n, k)).y);
    };
  };

  const std::vector<Evaluator> evaluators = {
      {"blinn", [](double x, double n, int) { return blinn(x, n); },
       [](double x, double n, int) { return blinn_ld(x, n); }, "cos^n in long double", false},
      {"schlick", [](double x, double n, int) { return schlick(std::cos(x), n); },
       [](double x, double n, int) { return blinn(x, n); }, "Blinn (model error)", false},
      {"F_ar", [](double x, double n, int k) { return f_ar(x, n, k); },
       [](double x, double n, int k) { return angle_ld(x, n, k, kArA); }, "F_ar in long double",
       true},
      {"F_mod", [](double x, double n, int k) { return f_mod(x, n, k); },
       [](double x, double n, int k) { return angle_ld(x, n, k, kModA); },
       "F_mod in long double", true},
      {"fixed-chord", fixed_eval(0), [](double x, double n, int k) { return f_mod(x, n, k); },
       "F_mod of the exact angle", true},
      {"fixed-dot", fixed_eval(1), [](double x, double n, int k) { return f_mod(x, n, k); },
       "F_mod of the exact angle", true},
  };

  for (const Evaluator& e : evaluators)
    for (auto [n, k] : cases_nk(k_max)) {
      const Sweep s = sweep(e, n, k);
      const double g = gran(n, k);
      const std::pair<const char*, double> xs[] = {
          {"x = 0", 0},
          {"x just above 0", 1e-9},
          {"epicenter edge", epicenter_bound(n)},
          {"cutoff", g},
          {"past cutoff", std::min(1.01 * g, kPi)},
          {"t <= 0 (x = pi/2)", kPi / 2},
          {"t < 0 (x = 2.5)", 2.5},
      };
      for (const auto& [cname, x] : xs) {
        StabilityRow r = row(e.name, cname, n, k, x);
        const double v = e.eval(x, n, k);
        r.reference = e.reference(x, n, k);
        r.result = format_double(v);
        r.against = e.against;
        r.error = std::abs(v - r.reference);
        r.finite = s.finite && std::isfinite(v);
        r.monotone = s.monotone;
        r.no_wrap = s.no_wrap;
        if (!r.monotone && e.name == "fixed-dot")
          r.note = "dot mode: q = 2 - 2 N.H carries the inputs' length error, which is not "
                   "monotone in x as quantized H rotates (largest rise " +
                   format_double(s.worst_rise) + ")";
        else if (!r.monotone && e.name == "fixed-chord")
          r.note = "chord mode: |N-H|^2 of separately rounded components can step back by an "
                   "output ulp as H rotates (largest rise " + format_double(s.worst_rise) + ")";
        rows.push_back(std::move(r));
      }
    }

  // Inputs a few ulps off unit length: the unit assumes unit vectors.
  for (int u = 0; u < 2; ++u) {
    const UnitModel& m = *units[u];
    const double ulp = std::ldexp(1.0, -(m.config().input_bits - 1));
    for (double n : {100.0, 1e4, 1e6})
      for (int off : {-3, 3}) {
        const double x = 0.5 * gran(n, 1);
        const Vec3 N = (1 + off * ulp) * normal();
        StabilityRow r = row(u ? "fixed-dot" : "fixed-chord",
                       std::string("N ") + (off > 0 ? "3 ulps long" : "3 ulps short"), n, 1, x);
        const double v = m.y_value(m.eval(m.quantize(N, half(x)), material(u, n, 1)).y);
        r.result = format_double(v);
        r.reference = f_mod(x, n, 1);
        r.against = "F_mod of the exact angle";
        r.error = std::abs(v - r.reference);
        r.finite = std::isfinite(v);
        r.no_wrap = v >= 0 && v <= 1;
        rows.push_back(std::move(r));
      }
    // A zero N: the unit cannot tell; q = |H|^2 = 1 reads as a 60 degree angle.
    StabilityRow z = row(u ? "fixed-dot" : "fixed-chord", "zero N (all codes 0)", 100, 1, 0);
    const double v = m.y_value(m.eval(m.quantize({0, 0, 0}, half(0)), material(u, 100, 1)).y);
    z.result = format_double(v);
    z.against = "0 (far past the cutoff)";
    z.error = v;
    z.no_wrap = v >= 0 && v <= 1;
    z.note = "defined, not detected: a zero vector must be caught upstream";
    rows.push_back(std::move(z));
    // Normalise at y = 1 with the largest coef in the table: out must equal coef.
    StabilityRow o = row(u ? "fixed-dot" : "fixed-chord", "normalise at y = 1, largest coef", 1e6, 1, 0);
    const auto res = m.eval(m.quantize(normal(), half(0)), material(u, 1e6, 1));
    o.result = format_double(m.out_value(res.out));
    o.reference = coef(1e6, 1);
    o.against = "coef(n, k)";
    o.error = std::abs(m.out_value(res.out) - o.reference) / o.reference;
    o.no_wrap = res.out >= 0 && res.out <= m.config().out_fmt().max_raw();
    rows.push_back(std::move(o));
  }

  // Bad input to the double API: a defined error, never a NaN.
  const Vec3 up{0, 0, 1}, zero{0, 0, 0}, nan{std::numeric_limits<double>::quiet_NaN(), 0, 1};
  const std::pair<const char*, std::function<void()>> bad[] = {
      {"zero N vector", [&] { blinn(zero, up, up, 100); }},
      {"NaN V vector", [&] { blinn(up, up, nan, 100); }},
      {"opposite L and V", [&] { blinn(up, up, Vec3{0, 0, -1}, 100); }},
      {"x = NaN", [&] { f_mod(std::numeric_limits<double>::quiet_NaN(), 100, 2); }},
      {"n = inf", [&] { blinn(0.1, std::numeric_limits<double>::infinity()); }},
      {"k = n", [&] { f_mod(0.1, 5, 5); }},
  };
  for (const auto& [cname, f] : bad) {
    StabilityRow r = row("double API", cname, 0, 0, 0);
    r.against = "error expected";
    try {
      f();
      r.result = "no error";
      r.finite = false;
      r.note = "";
    } catch (const DomainError& e) {
      r.result = std::string("DomainError: ") + e.what();
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

void write_stability_csv(std::ostream& os, const std::vector<StabilityRow>& rows) {
  auto quote = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  os << "evaluator,case,n,k,x,result,reference,against,error,finite,monotone,no_wrap,passed,note\n";
  for (const auto& r : rows)
    os << r.evaluator << ',' << quote(r.case_name) << ',' << format_double(r.n) << ',' << r.k
       << ',' << format_double(r.x) << ',' << quote(r.result) << ',' << format_double(r.reference)
       << ',' << quote(r.against) << ',' << format_double(r.error) << ',' << r.finite << ','
       << r.monotone << ',' << r.no_wrap << ',' << r.passed() << ',' << quote(r.note) << '\n';
}

}  // namespace lobefx
