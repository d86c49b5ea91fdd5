#include "plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "domain.hpp"
#include "kind_plan.hpp"
#include "models.hpp"
#include "normalisation.hpp"
#include "scale_fit.hpp"
#include "unit_model.hpp"
#include "width_search.hpp"

namespace lobefx {
namespace {


int bits_for(double v) {  // integer bits so that v < 2^bits
  int b = 1;
  while (std::ldexp(1.0, b) <= v) ++b;
  return b;
}

}  // namespace

int auto_k(double n, double max_delta, const std::string& material) {
  double best = INFINITY;
  for (int k = 1; k <= 15 && k < n && kModA * n >= k; ++k) {
    const double d = max_epicenter_delta(n, k, kModA).delta;
    if (d <= max_delta) return k;
    best = std::min(best, d);
  }
  throw PlanError("material \"" + material + "\": no k in 1..15 meets max_delta = " +
                  format_double(max_delta) + " at n = " + format_double(n) +
                  " (best F_mod epicenter delta " + format_double(best) + ")");
}

UnitConfig sized_config(int output_bits, int guard, int input_bits, AngleMode mode, int k_max,
                        bool normalise, double n_max, double coef_max, double s2_max, Lobe lobe) {
  UnitConfig c;
  c.lobe = lobe;
  c.input_bits = input_bits;
  c.mode = mode;
  c.k_max = k_max;
  c.normalise = normalise;
  c.n_max = n_max;
  c.y_frac = output_bits;
  const int f = output_bits + guard;  // precision carried through the datapath
  // The exp stage: s2 = n, and w = n L magnifies L's rounding by n as s2 does theta2's.
  c.s2_int = datapath_of(lobe).exp_stage ? bits_for(n_max) : bits_for(std::max(kModA * n_max, s2_max));
  // w = s2 * theta2 magnifies theta2's rounding by s2: carry log2(s2) more bits.
  c.w_frac = f;
  c.theta2_frac = f + c.s2_int;
  c.q_frac = c.theta2_frac;
  c.r_frac = f + 2;
  c.s2_frac = f + 2;  // s2 >= 1: relative precision 2^-(f+2) at the smallest s2
  c.c_frac = std::min(30, f);
  c.r_addr_bits = std::clamp((f + 3) / 2, 4, 12);  // linear interpolation: error ~ step^2
  c.c_addr_bits = std::clamp((f + 5) / 2, 5, 12);
  c.coef_int = bits_for(coef_max);
  c.coef_frac = std::max(1, std::min(62 - c.coef_int, f + 2));
  c.out_frac = output_bits;
  return c;
}

namespace {

// The scale of material sm at k: its number, or the fit it names (per
// pixel: over its n range).
double scale_of(const SceneMaterial& sm, int k) {
  if (sm.scale_fit.empty()) return sm.scale;
  const bool minimax = sm.scale_fit == "minimax";
  if (sm.per_pixel)
    return (minimax ? minimax_scale_over_n(sm.n_lo, sm.n, k) : epicenter_scale_over_n(sm.n_lo, sm.n, k)).a;
  return (minimax ? minimax_scale(sm.n, k) : epicenter_scale(sm.n, k)).a;
}

// The largest F(a) epicenter delta at the ends of sm's n range.
double epicenter_delta_of(const SceneMaterial& sm, int k, double a) {
  double d = max_epicenter_delta(sm.n, k, a).delta;
  if (sm.per_pixel) d = std::max(d, max_epicenter_delta(sm.n_lo, k, a).delta);
  return d;
}

// k = "auto": the smallest k whose lobe, at the scale the material asks for,
// meets max_delta at both ends of its n range.
int auto_k_scaled(const SceneMaterial& sm) {
  double best = INFINITY;
  for (int k = 1; k <= 15 && k < sm.n_lo; ++k) {
    const double a = scale_of(sm, k);
    if (a * sm.n_lo < k) continue;
    const double d = epicenter_delta_of(sm, k, a);
    if (d <= sm.max_delta) return k;
    best = std::min(best, d);
  }
  throw PlanError("material \"" + sm.name + "\": no k in 1..15 meets max_delta = " +
                  format_double(sm.max_delta) + " at n = " + format_double(sm.n_lo) +
                  (sm.per_pixel ? ".." + format_double(sm.n) : std::string()) + " (best F(a) epicenter delta " +
                  format_double(best) + ")");
}

// The largest |F(a) - cos^n| over the whole lobe, over sm's n range.
double blinn_error_of(const SceneMaterial& sm, int k, double a) {
  if (!sm.per_pixel) return max_blinn_error(sm.n, k, a).err;
  double e = 0;
  for (int i = 0; i < 5; ++i)
    e = std::max(e, max_blinn_error(sm.n_lo * std::pow(sm.n / sm.n_lo, i / 4.0), k, a).err);
  return e;
}

std::string fmt_g(double v) {  // 3 digits, whole numbers of ulps in full
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 1000 && std::abs(v) < 1e9 ? "%.0f" : "%.3g", v);
  return b;
}

// "material 'name': " before a message that does not name the material yet.
std::string for_material(const std::string& name, const char* what) {
  return "material '" + name + "': " + what;
}

}  // namespace

std::string PlanWarning::text() const {
  std::string s = "material '" + material + "': end-to-end error " + fmt_g(e2e_max_ulp) +
                  " ulp" + (e2e_max_ulp >= range_ulp ? " (the whole output range)" : "") + ", more than " + fmt_g(2 * limit_ulp / goal_ulp) + " x accuracy_ulps = " + fmt_g(limit_ulp) +
                  " ulp; cause: " + cause + "; fix: ";
  if (fix_input_bits > 0)
    s += fix + " (end-to-end " + fmt_g(fix_e2e_max_ulp) + " ulp, within 2 x accuracy_ulps = " +
         fmt_g(goal_ulp) + ")";
  else
    s += "none found: no input_bits <= 30 brings it within " + fmt_g(goal_ulp) + " ulp (the least: " +
         (std::isfinite(fix_e2e_max_ulp) ? fmt_g(fix_e2e_max_ulp) + " ulp in " + fix_angle + " mode)"
                                         : "no plan meets accuracy_ulps)");
  return s;
}

Plan derive_plan(const Scene& scene, const PlanOptions& opt) {
  Plan p;
  p.scene = scene;
  const AngleMode mode = parse_angle_mode(scene.angle);
  const Lobe lobe = scene.lobe;
  // cos^n (k = 1, coef (n + 2)/(2 pi)); a table per material.
  const bool cp = datapath_of(lobe).cos_power, lut = datapath_of(lobe).table_lobe;
  int k_max = 1;
  bool any_normalise = false;
  double n_max = 2, coef_max = 1, s2_max = 0;
  double n_pp_max = 0;  // the largest per-pixel n (0: none)
  for (const SceneMaterial& sm : scene.materials) {
    PlannedMaterial m;
    m.name = sm.name;
    m.n = sm.n;
    m.per_pixel = sm.per_pixel;
    m.n_lo = sm.per_pixel ? sm.n_lo : sm.n;
    m.k_auto = !cp && sm.k == 0;
    // Per pixel: the k that meets max_delta at both ends of the n range.
    try {
      if (cp)
        m.k = 1;  // cos^n: no power stage
      else if (!m.k_auto)
        m.k = sm.k;
      else if (sm.scale_fit.empty() && sm.scale == kModA)
        m.k = std::max(auto_k(sm.n, sm.max_delta, sm.name), auto_k(m.n_lo, sm.max_delta, sm.name));
      else
        m.k = auto_k_scaled(sm);
      m.scale = cp ? kModA : scale_of(sm, m.k);
    } catch (const PlanError&) {
      throw;
    } catch (const std::exception& e) {  // a fit outside its domain
      throw PlanError(scene.file + ":" + std::to_string(sm.line) + ": " + for_material(sm.name, e.what()));
    }
    m.scale_fit = cp ? "" : sm.scale_fit;
    if (!cp && m.scale * m.n_lo < m.k) {
      const std::string a = format_double(m.scale);
      throw PlanError(scene.file + ":" + std::to_string(sm.line) + ": material \"" + sm.name +
                      "\": n = " + format_double(m.n_lo) + " with k = " + std::to_string(m.k) + " has " + a +
                      " n < k; allowed: n >= k / " + a);
    }
    // A Blinn unit's lobe is cos^n itself: no model error; its "cutoff" is
    // where cos^n of its widest lobe falls to 2^-(output_bits + 2) (the zero cut).
    m.model_max_delta = cp ? 0 : epicenter_delta_of(sm, m.k, m.scale);
    m.max_err_blinn = cp ? 0 : blinn_error_of(sm, m.k, m.scale);
    m.max_err_blinn_paper = cp || m.scale == kModA ? m.max_err_blinn : blinn_error_of(sm, m.k, kModA);
    m.normalise = sm.normalise;
    m.gran = cp ? blinn_zero_angle(m.n_lo, scene.output_bits) : gran(m.n_lo, m.k, m.scale);
    const double h = std::sin(std::min(m.gran, std::acos(-1.0) / 2) / 2);
    m.q_max = 4 * h * h;
    k_max = std::max(k_max, m.k);
    any_normalise |= m.normalise;
    n_max = std::max(n_max, m.n);
    s2_max = std::max(s2_max, cp ? m.n : m.scale * m.n / m.k);
    // Every material gets a coef slot: its coef, or 1 when it is not normalised;
    // per pixel, the top of its fitted line too.
    coef_max = std::max(coef_max, m.normalise ? (cp ? blinn_coef(m.n) : coef(m.n, m.k, m.scale)) : 1.0);
    if (m.per_pixel && cp) {
      n_pp_max = std::max(n_pp_max, m.n);  // coef = (n + 2) / (2 pi) is a line: no fit error
    } else if (m.per_pixel) {
      n_pp_max = std::max(n_pp_max, m.n);
      if (m.normalise) {
        const LinearCoefFit f = fit_coef_linear(m.k, m.n_lo, m.n, m.scale);
        m.fit_max_rel = f.max_rel;
        coef_max = std::max(coef_max, f.slope * m.n + f.offset);
      }
    }
    p.q_max = std::max(p.q_max, m.q_max);
    p.materials.push_back(m);
  }

  // Width search (width_search.hpp): the widths whose datapath error meets
  // accuracy_ulps for every material, with the input width free also the
  // narrowest input within twice it end to end.
  const double target = scene.accuracy_ulps;
  // The R table's range cut to the largest q any material reaches (with 5 %
  // to spare: past it every lobe is well beyond its cutoff): q < 2^(1-e).
  int r_range = 0;
  while (std::ldexp(1.0, -r_range) >= 1.05 * p.q_max) ++r_range;  // 2^(1-(e+1)) still covers
  auto config_for = [&](const Widths& w) {
    UnitConfig c = sized_config(scene.output_bits, w.guard, w.in_bits, mode, k_max,
                                any_normalise, n_max, coef_max, s2_max, lobe);
    c.r_range_bits = std::min(r_range, c.q_frac - c.r_addr_bits);
    if (n_pp_max > 0) {  // the n input: integers up to the largest per-pixel n
      c.per_pixel_n = true;
      c.n_int_bits = bits_for(n_pp_max + 1);
      c.n_frac_bits = 0;
    }
    if (lut) {
      // The table peer: entries at the datapath's precision, as many as
      // linear interpolation of the narrowest lobe over the range needs (the
      // search shrinks them), the table base in s2's field.
      c.r_addr_bits = std::min(16, c.q_frac - c.r_range_bits);
      c.c_addr_bits = 3;
      c.r_frac = std::max(c.r_frac, c.y_frac);
    }
    if (w.wide && !lut) {  // the most address bits the model takes
      c.r_addr_bits = std::min(16, c.q_frac - c.r_range_bits);
      c.c_addr_bits = std::min(16, c.exp_stage() ? c.w_frac : c.w_frac + 1);
    }
    if (w.r_addr > 0) c.r_addr_bits = w.r_addr;
    if (w.c_addr > 0) c.c_addr_bits = w.c_addr;
    if (lut) {
      const long long entries = static_cast<long long>(scene.materials.size()) * ((1LL << c.r_addr_bits) + 1);
      int b = 1;
      while ((1LL << b) < entries) ++b;
      c.s2_frac = 4;
      c.s2_int = std::max(1, b - c.s2_frac);
    }
    return c;
  };
  auto poll = [&] {
    if (opt.cancelled && opt.cancelled()) throw Cancelled();
  };
  // Material m alone on model, on its samples; a failure names the material.
  auto analyse_at = [&](const PlannedMaterial& m, const UnitModel& model, SampleSet& set) {
    try {
      return analyse(model, set);
    } catch (const std::exception& e) {
      throw PlanError(scene.file + ": " + for_material(m.name, e.what()));
    }
  };
  WidthSearch found;
  try {
    found = search_widths(scene, p.materials, config_for, opt);
  } catch (const PlanError& e) {
    if (!lut) throw;
    // A lut unit's tables share one range, the widest lobe's, in at most
    // 2^16 intervals: linear interpolation of (1 - q/2)^n errs by up to
    // h^2 n (n - 1) / 32, which the narrowest lobe may not allow.
    double n_hi = 0, n_lo = INFINITY;
    for (const auto& m : p.materials) n_hi = std::max(n_hi, m.n), n_lo = std::min(n_lo, m.n);
    const double h = std::ldexp(1.0, 1 - r_range - 16);
    const double err = h * h * n_hi * (n_hi - 1) / 32 * std::ldexp(1.0, scene.output_bits);
    if (!(err > target - 0.5)) throw;  // 0.5: the output's rounding
    throw PlanError(std::string(e.what()) + "; lobe = \"" + name(lobe) + "\": every material's table spans the widest lobe's range (n = " +
                    format_double(n_lo) + ": q < 2^" + std::to_string(1 - r_range) + ") in at most 2^16 intervals, "
                    "where linear interpolation of cos^n at n = " + format_double(n_hi) + " errs by up to " + fmt_g(err) +
                    " ulp; allowed: " +
                    (n_hi > n_lo ? std::string("materials whose n lie closer together (one range for all their tables)")
                                 : "accuracy_ulps of at least 0.5 + that") +
                    ", or lobe = " + kind_names(true, lobe));
  }
  const Widths w = found.widths;
  p.trials = std::move(found.trials);
  p.stats = std::move(found.stats);
  const int guard = w.guard;
  p.guard_bits = guard;
  p.cfg = config_for(w);
  // Each material's constants in the final unit, checked one by one so that
  // a failure names the material.
  for (const auto& m : p.materials) {
    try {
      quantize_material(p.cfg, m.spec());
    } catch (const std::exception& e) {
      throw PlanError(scene.file + ": " + for_material(m.name, e.what()));
    }
    p.cfg.materials.push_back(m.spec());
  }
  p.cfg.validate();
  if (opt.bounds) {
    // The bounds over every q code, each material alone as in its stats.
    UnitConfig bare = p.cfg;
    bare.materials.clear();
    const UnitModel model(bare);
    for (const auto& m : p.materials) {
      poll();
      const MaterialSpec spec = m.spec();
      if (const std::uint64_t codes = bound_n_codes(model, spec); codes > opt.bound_max_n_codes) {
        ErrorBound b;
        b.n = spec.n;
        b.k = spec.k;
        b.n_codes = codes;
        b.not_computed = "per-pixel n over " + std::to_string(codes) + " n codes, past the plan's budget of " +
                         std::to_string(opt.bound_max_n_codes) + " (one scan of the q codes each)";
        p.bounds.push_back(std::move(b));
        continue;
      }
      p.bounds.push_back(bound_error(model, spec));
    }
  }
  {
    // The pipeline changes the RTL's depth, not its arithmetic.
    const TargetModel& tm = target_model(scene.target);
    if (scene.clock_mhz) {
      p.pipeline = plan_pipeline(p.cfg, p.materials.size(), tm, *scene.clock_mhz);
      p.cfg.pipeline = p.pipeline->pipeline;
    }
    p.timing = estimate_timing(p.cfg, p.materials.size(), tm);
  }
  p.cost = unit_cost(p.cfg, p.materials.size());

  // Materials the plan does not serve, their cause and the cheapest fix,
  // measured with the model: the end-to-end error at other input widths and,
  // for dot mode, in chord mode, each with the smallest guard that meets the
  // datapath target there (the search's samples, a seed of their own); the
  // fix found is confirmed by planning the scene with it.
  if (opt.warnings) {
    // Where no input width met the search's end-to-end goal, a material
    // past the goal itself is one the plan does not serve as asked.
    const double goal = 2 * target, limit = found.e2e_unmet ? goal : kWarnFactor * target;
    constexpr int kInputBitsTop = 30;  // UnitConfig's limit
    // Each material's samples for these trials, drawn when first asked for.
    std::vector<std::optional<SampleSet>> warn_sets(p.materials.size());
    auto e2e_at = [&](const PlannedMaterial& m, AngleMode md, int bits) {
      const std::size_t mi = static_cast<std::size_t>(&m - p.materials.data());
      if (!warn_sets[mi]) warn_sets[mi].emplace(m.spec(), opt.samples, opt.seed + 2);
      for (int g = 0; g <= kGuardMax; ++g) {
        poll();
        UnitConfig c = config_for({bits, g, 0, 0});
        c.mode = md;
        std::optional<UnitModel> model;
        try {
          model.emplace(c);
        } catch (const DomainError&) {  // widths the model cannot build: a miss
          continue;
        }
        const QuantStats s = analyse_at(m, *model, *warn_sets[mi]);
        if (s.datapath_max_ulp <= target) return s.e2e_max_ulp;
      }
      return double(INFINITY);
    };
    // The narrowest input in [lo, 30] that meets the goal in mode md (the
    // error falls with every input bit: a bisection), 0 when even 30 bits do
    // not; e2e gets the error there (or at 30 bits).
    auto narrowest = [&](const PlannedMaterial& m, AngleMode md, int lo, double& e2e) {
      e2e = e2e_at(m, md, kInputBitsTop);
      if (!(e2e <= goal)) return 0;
      int hi = kInputBitsTop;
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        const double e = e2e_at(m, md, mid);
        if (e <= goal)
          hi = mid, e2e = e;
        else
          lo = mid + 1;
      }
      return hi;
    };
    // Material i's end-to-end error in the plan of the scene with the fix
    // (its own search and confirmation), +inf if that scene cannot be planned.
    auto planned_with = [&](std::size_t i, AngleMode md, int bits) {
      Scene s = scene;
      s.angle = name(md);
      s.input_bits = bits;
      PlanOptions o = opt;
      o.warnings = false;
      o.bounds = false;
      try {
        return derive_plan(s, o).stats.at(i).e2e_max_ulp;
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception&) {  // no plan with this fix
        return double(INFINITY);
      }
    };
    for (std::size_t i = 0; i < p.materials.size(); ++i) {
      const PlannedMaterial& m = p.materials[i];
      if (!(p.stats[i].e2e_max_ulp > limit)) continue;
      PlanWarning wn;
      wn.material = m.name;
      wn.e2e_max_ulp = p.stats[i].e2e_max_ulp;
      wn.limit_ulp = limit;
      wn.goal_ulp = goal;
      wn.range_ulp = std::ldexp(1.0, scene.output_bits);
      const int bits = p.cfg.input_bits;
      const std::string narrow = "input_bits = " + std::to_string(bits) + " is too narrow for n = " +
                                 format_double(m.n);
      const bool dot = mode == AngleMode::dot;
      const double chord_same = dot ? e2e_at(m, AngleMode::chord, bits) : wn.e2e_max_ulp;
      if (dot && 2 * chord_same < wn.e2e_max_ulp) {
        wn.cause = "dot mode's length error (2 - 2 N.H carries the quantized inputs' length error "
                   "into q; chord mode at the same input_bits: " + fmt_g(chord_same) + " ulp)";
        if (chord_same > goal) wn.cause += ", and the input width (" + narrow + " in chord mode too)";
      } else {
        wn.cause = "the input width (" + narrow +
                   ": the quantized inputs' direction error; the datapath itself is within " +
                   fmt_g(p.stats[i].datapath_max_ulp) + " ulp)";
      }
      // The cheapest fix: the fewest input bits; at equal width the scene's
      // own mode. Planned with it, a bit more where the plan's smaller
      // tables or its fresh samples still miss the goal.
      double e_same = 0, e_chord = 0;
      std::vector<std::pair<int, AngleMode>> fixes;  // (input bits, mode), cheapest first
      if (const int b = narrowest(m, mode, bits + 1, e_same)) fixes.push_back({b, mode});
      if (dot)
        if (const int b = narrowest(m, AngleMode::chord, bits, e_chord)) fixes.push_back({b, AngleMode::chord});
      std::stable_sort(fixes.begin(), fixes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      // None found: the smallest error seen (planned where a plan was tried).
      double best = dot && e_chord < e_same ? e_chord : e_same;
      AngleMode best_mode = dot && e_chord < e_same ? AngleMode::chord : mode;
      if (!fixes.empty()) best = INFINITY;
      for (auto [b, md] : fixes) {
        double e = planned_with(i, md, b);
        while (!(e <= goal) && b < kInputBitsTop) e = planned_with(i, md, ++b);
        if (e < best) best = e, best_mode = md;
        if (!(e <= goal)) continue;
        wn.fix_angle = name(md);
        wn.fix_input_bits = b;
        wn.fix_e2e_max_ulp = e;
        wn.fix = (md != mode ? "angle = \"" + std::string(name(md)) + "\", " : std::string()) +
                 "input_bits = " + std::to_string(b);
        break;
      }
      if (wn.fix_input_bits == 0) {
        wn.fix_angle = name(best_mode);
        wn.fix_e2e_max_ulp = best;
      }
      p.warnings.push_back(std::move(wn));
    }
  }

  p.stages = kind_stages(p.cfg.lobe, {p, mode, k_max, any_normalise, n_pp_max});
  return p;
}

}  // namespace lobefx
