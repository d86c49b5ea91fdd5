#include "hardware_front.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>

#include "domain.hpp"
#include "kind_report.hpp"
#include "models.hpp"
#include "peer_lut.hpp"
#include "quant_error.hpp"
#include "area_model.hpp"
#include "unit_model.hpp"
#include "vec3.hpp"

namespace lobefx {

std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& p) {
  std::vector<bool> on(p.size(), true);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size() && on[i]; ++j)
      if (j != i && p[j].first <= p[i].first && p[j].second <= p[i].second &&
          (p[j].first < p[i].first || p[j].second < p[i].second))
        on[i] = false;
  return on;
}

void mark_hardware_front(std::vector<ErrorRuntimeRow>& rows) {
  std::set<std::string> materials;
  for (const auto& r : rows) materials.insert(r.material);
  auto mark = [&](const std::string& m, double ErrorRuntimeRow::*x, bool ErrorRuntimeRow::*flag) {
    std::vector<ErrorRuntimeRow*> in;
    std::vector<std::pair<double, double>> pts;
    for (auto& r : rows)
      if (r.material == m && r.cycles_per_eval > 0 && r.*x > 0) {
        in.push_back(&r);
        pts.emplace_back(r.*x, r.max_err_blinn);
      }
    const auto on = pareto_front(pts);
    for (std::size_t i = 0; i < in.size(); ++i) in[i]->*flag = on[i];
  };
  for (const auto& m : materials) {
    mark(m, &ErrorRuntimeRow::area_um2, &ErrorRuntimeRow::hw_pareto);
    mark(m, &ErrorRuntimeRow::hw_frame_ms, &ErrorRuntimeRow::hw_pareto_frame);
  }
}

PeerEstimate estimate_peer_lut(int entries, int entry_bits, int input_bits, std::size_t tables,
                               const TargetModel& t) {
  const double B = input_bits, W = entry_bits, T = 24;  // T: t's and the weight's fraction bits
  const double ibits = std::max(1.0, std::ceil(std::log2(std::max(2, entries - 1) + 1.0)));
  const double A = std::max(1.0, std::ceil(std::log2(static_cast<double>(entries) * static_cast<double>(tables))));
  auto smul_area = [&](double a, double b) { return std::max(0.0, t.smul_a2 * a * b + t.smul_a1 * (a + b)); };
  auto mul_area = [&](double a, double b) { return std::max(0.0, t.mul_a2 * a * b + t.mul_a1 * (a + b)); };
  auto smul_ns = [&](double a, double b) { return t.smul_c0 + t.smul_c1 * std::log2(std::sqrt(a * b)); };
  auto mul_ns = [&](double a, double b) { return t.mul_c0 + t.mul_c1 * std::log2(std::sqrt(a * b)); };
  auto add_ns = [&](double w) { return t.add_c0 + t.add_c1 * std::log2(w); };
  // Each kind of block scaled by its fitted factor, as area_model.cpp does.
  auto f = [&](AreaKind k) { return t.area_factor[static_cast<int>(k)]; };
  const double mul = 3 * smul_area(B, B) * f(AreaKind::smul) + mul_area(T + 1, ibits) * f(AreaKind::mul) +
                     smul_area(W + 1, T) * f(AreaKind::interp);
  // Two reads (T[i] and T[i + 1]) of one table holding every material's entries.
  const double tab = 2 * t.rom_a0 * std::pow(std::ldexp(1.0, static_cast<int>(A)), t.rom_ae) * std::pow(W, t.rom_ad);
  const double adds = (2 * B + 1) + (2 * B + 2) + (T + 1) + (W + 1) + (W + T) + W;
  const double cmps = (T + 1) + W;
  const double add_area = t.add_a1 * adds * f(AreaKind::adder) + t.cmpc_a1 * cmps * f(AreaKind::compare);
  // A register after every block: the inputs, the products, their sum, t,
  // the index and weight, the two entries, the difference, the product, y.
  const double regs = 6 * B + 3 * 2 * B + (2 * B + 2) + (T + 1) + (ibits + T) + (2 * W + T) + (2 * W + 1 + T) +
                      (2 * W + T + 1) + W;
  PeerEstimate e;
  e.area_um2 = (mul + tab * f(AreaKind::table) + add_area + t.flop_area * regs * f(AreaKind::reg)) * t.area_scale;
  const double stages[] = {smul_ns(B, B),
                           2 * add_ns(2 * B + 2) - t.t_reg,  // the three products' sum
                           add_ns(T + 1),                    // rounding and clamp of t
                           mul_ns(T + 1, ibits),
                           t.rom_c0 + t.rom_ca * A + t.rom_cd * std::log2(W),
                           add_ns(W + 1),
                           smul_ns(W + 1, T),
                           add_ns(W + T)};
  e.latency_cycles = static_cast<int>(std::size(stages));
  if (t.fpga_resources) {
    // The same blocks as LUTs and DSPs: the products by mul2dsp's cuts, the
    // adders and comparisons a LUT a bit, the two reads of the table.
    Ice40Logic l;
    Ice40Resources r;
    const int b = static_cast<int>(B), w = static_cast<int>(W), tt = static_cast<int>(T);
    r.mac16 = 3 * ice40_mac16(b, b, l) + ice40_mac16(tt + 1, static_cast<int>(ibits), l) + ice40_mac16(w + 1, tt, l);
    l.adder_bits = adds + cmps;
    l.table_luts = 2 * std::ldexp(1.0, static_cast<int>(A)) * W / 16;
    r.lut4 = l.lut4();
    r.dff = static_cast<long long>(regs);
    e.ice40 = r;
  }
  e.fmax_mhz = 1e3 / (*std::max_element(std::begin(stages), std::end(stages)) * t.delay_scale);
  return e;
}

namespace {

// A unit the bit-accurate model stands for: its configuration from the
// plan's (nullopt: not a distinct candidate for this plan; with why set:
// not a candidate, and why).
struct ModelCandidateSpec {
  const char* unit;
  const char* description;
  std::function<std::optional<UnitConfig>(const Plan&, std::string& why)> config;
};

std::optional<UnitConfig> replanned_config(const Replanned& r, std::string& why) {
  if (!r.plan) {
    why = r.why;
    return std::nullopt;
  }
  return r.plan->cfg;
}

bool any_tuned(const Plan& p) {
  return std::any_of(p.cfg.materials.begin(), p.cfg.materials.end(),
                     [](const MaterialSpec& m) { return m.scale != kModA; });
}

// The whole units a scene could be built with, one line each, in their
// ranks' order (kind_report.hpp).
const std::vector<ModelCandidateSpec>& model_candidates() {
  static const std::vector<ModelCandidateSpec> c = [] {
    // The paper kind's unit at its scales; cos^n kinds have no angle scale.
    std::vector<std::pair<int, ModelCandidateSpec>> v = {
        {0,
         {"F_mod a=0.95", "the plan's unit at the paper's scale a = 0.95 for every material",
          [](const Plan& p, std::string&) -> std::optional<UnitConfig> {
            if (p.cfg.cos_power()) return std::nullopt;  // the plan's unit is a kind's candidate
            UnitConfig c = p.cfg;
            for (auto& m : c.materials) m.scale = kModA;
            return c;
          }}},
        {1,
         {"F(a) tuned", "the plan's unit at its tuned scales",
          [](const Plan& p, std::string&) -> std::optional<UnitConfig> {
            if (p.cfg.cos_power() || !any_tuned(p)) return std::nullopt;  // the same unit as the paper's
            return p.cfg;
          }}},
        {kMinimaxRank,
         {"F(a) minimax", "the scene planned with scale = \"minimax\" for every material (fitted against Blinn)",
          [](const Plan& p, std::string& why) -> std::optional<UnitConfig> {
            if (p.cfg.cos_power() || all_minimax(p.scene)) return std::nullopt;  // none, or F(a) tuned is it
            return replanned_config(replan_minimax(p), why);
          }}},
    };
    for (const Lobe l : all_kinds()) {
      const KindCandidate& k = kind_candidate(l);
      if (!k.unit) continue;
      v.push_back({k.rank,
                   {k.unit, k.description, [l](const Plan& p, std::string& why) -> std::optional<UnitConfig> {
                      if (p.cfg.lobe == l) return p.cfg;
                      return replanned_config(replan_kind(p, l), why);
                    }}});
    }
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<ModelCandidateSpec> out;
    for (auto& [rank, spec] : v) out.push_back(std::move(spec));
    return out;
  }();
  return c;
}

// The table peers, one table per material: (entries, entry bits) for a
// plan; error_runtime's two, as shipped and with as many entries as the
// unit's R and C tables have bits.
std::vector<std::pair<int, int>> peer_candidates(const Plan& p) {
  const long long unit_bits = p.cost.r_table_bits + p.cost.c_table_bits;
  return {{256, 12}, {static_cast<int>(std::max<long long>(2, unit_bits / 12)), 12}};
}

double frame_ms(const Plan& p, const CandidateOptions& opt, double clock_mhz, int latency) {
  if (clock_mhz <= 0) return 0;
  const double evals = opt.frame_evaluations > 0 ? static_cast<double>(opt.frame_evaluations)
                                                 : static_cast<double>(p.scene.width) * p.scene.height * p.scene.lights;
  return (evals + latency) / (clock_mhz * 1e3);
}

}  // namespace

std::vector<UnitCandidate> unit_candidates(const Plan& plan, const CandidateOptions& opt,
                                           std::vector<std::string>* refused) {
  const TargetModel& tm = target_model(plan.timing.target);
  const double base_clock =
      opt.clock_mhz > 0 ? opt.clock_mhz : (plan.pipeline ? plan.pipeline->clock_mhz : plan.timing.fmax_mhz);
  auto clock_of = [&](double fmax) { return fmax > 0 && fmax < base_clock ? fmax : base_clock; };
  // The samples of every material, as error_runtime draws them.
  std::vector<std::vector<VectorPair>> pairs;
  std::vector<std::vector<double>> fb;
  for (std::size_t mi = 0; mi < plan.materials.size(); ++mi) {
    pairs.push_back(judged_pairs(plan, mi, opt.pairs, opt.samples));
    fb.emplace_back();
    for (const auto& p : pairs.back()) fb.back().push_back(blinn(angle_between(p.N, p.H), plan.materials[mi].n));
  }
  auto worst = [&](UnitCandidate& c, const std::function<double(std::size_t, const VectorPair&)>& value) {
    for (std::size_t mi = 0; mi < plan.materials.size(); ++mi) {
      double e = 0;
      for (std::size_t i = 0; i < pairs[mi].size(); ++i) e = std::max(e, std::abs(value(mi, pairs[mi][i]) - fb[mi][i]));
      c.max_err_blinn_by_material.push_back(e);
      if (mi == 0 || e > c.max_err_blinn) c.max_err_blinn = e, c.worst_material = plan.materials[mi].name;
    }
  };
  const std::string plan_desc = plan.cfg.describe();
  const auto planned = std::make_shared<const UnitModel>(plan.cfg);
  std::vector<UnitCandidate> out;
  for (const auto& spec : model_candidates()) {
    std::string why;
    const auto cfg = spec.config(plan, why);
    if (!cfg) {
      if (refused && !why.empty()) refused->push_back(std::string(spec.unit) + ": " + why);
      continue;
    }
    UnitCandidate c;
    c.unit = spec.unit;
    c.description = spec.description;
    c.plan_unit = cfg->describe() == plan_desc;
    std::shared_ptr<const UnitModel> u = planned;
    if (!c.plan_unit) try {
        u = std::make_shared<const UnitModel>(*cfg);
      } catch (const std::exception& e) {  // e.g. a scale the plan's widths were not sized for
        if (refused) refused->push_back(c.unit + ": " + e.what());
        continue;
      }
    worst(c, [&](std::size_t mi, const VectorPair& p) {
      const auto& m = plan.materials[mi];
      const std::int64_t nc = m.per_pixel ? u->quantize_n(m.n) : 0;
      return u->y_value(u->eval(u->quantize(p.N, p.H), static_cast<std::uint32_t>(mi), nc).y);
    });
    int latency = plan.cost.latency_cycles;
    if (c.plan_unit && opt.flow_area_um2 > 0) {
      c.area_um2 = opt.flow_area_um2, c.fmax_mhz = opt.flow_fmax_mhz, c.area_from = "flow";
    } else if (c.plan_unit) {
      c.area_um2 = plan.timing.area_um2, c.fmax_mhz = plan.timing.fmax_mhz, c.area_from = "model";
      c.ice40 = plan.timing.ice40;
    } else {
      const TimingEstimate e = estimate_timing(*cfg, plan.materials.size(), tm);
      c.area_um2 = e.area_um2, c.fmax_mhz = e.fmax_mhz, c.area_from = "model";
      c.ice40 = e.ice40;
      latency = e.latency_cycles;
    }
    c.clock_mhz = clock_of(c.fmax_mhz);
    c.frame_ms = frame_ms(plan, opt, c.clock_mhz, latency);
    out.push_back(std::move(c));
  }
  const auto per_pixel = std::find_if(plan.materials.begin(), plan.materials.end(),
                                      [](const PlannedMaterial& m) { return m.per_pixel; });
  // The estimated peer is the same table architecture as the lut unit, with a
  // hand-written area and fmax: where the lut unit is a candidate, its
  // planned, model-measured figures stand for the table and the estimate is
  // no candidate (so a budget never picks a guess over the measured unit).
  const bool lut_unit = std::any_of(out.begin(), out.end(), [](const UnitCandidate& c) { return c.unit == "lut unit"; });
  for (auto [entries, bits] : peer_candidates(plan)) {
    UnitCandidate c;
    c.unit = "lut " + std::to_string(entries) + "x" + std::to_string(bits);
    if (lut_unit) {
      if (refused)
        refused->push_back(c.unit + ": an estimate of the table peer only (no RTL); the lut unit is it, planned and measured");
      continue;
    }
    if (per_pixel != plan.materials.end()) {  // its rows are at one n: no whole unit for the scene
      if (refused)
        refused->push_back(c.unit + ": material '" + per_pixel->name +
                           "' has a per-pixel n, and the peer has a table per fixed n only");
      continue;
    }
    c.description = "a cos^n table by N.H per material, " + std::to_string(entries) + " entries of " +
                    std::to_string(bits) + " bits, interpolated (no RTL: area estimated from its table bits and multipliers)";
    std::vector<CosPowerLut> luts;
    for (const auto& m : plan.materials) luts.emplace_back(m.n, entries, bits, plan.cfg.input_bits);
    worst(c, [&](std::size_t mi, const VectorPair& p) {
      return luts[mi].value(luts[mi].eval(planned->quantize(p.N, p.H)));
    });
    const PeerEstimate e = estimate_peer_lut(entries, bits, plan.cfg.input_bits, plan.materials.size(), tm);
    c.area_um2 = e.area_um2, c.fmax_mhz = e.fmax_mhz, c.area_from = "table-bits";
    c.ice40 = e.ice40;
    c.clock_mhz = clock_of(c.fmax_mhz);
    c.frame_ms = frame_ms(plan, opt, c.clock_mhz, e.latency_cycles);
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

std::string figures(const UnitCandidate& c) {
  char b[200];
  if (c.ice40)
    std::snprintf(b, sizeof b, "%s (%.0f LUT4, %lld SB_MAC16: %.2f of a UP5K, worst |value - Blinn| %.3g on %s)",
                  c.unit.c_str(), c.ice40->lut4, c.ice40->mac16, up5k_share(*c.ice40), c.max_err_blinn,
                  c.worst_material.c_str());
  else
    std::snprintf(b, sizeof b, "%s (%.4f mm2, worst |value - Blinn| %.3g on %s)", c.unit.c_str(), c.area_um2 * 1e-6,
                  c.max_err_blinn, c.worst_material.c_str());
  return b;
}

}  // namespace

double cost_of(const UnitCandidate& c) { return c.ice40 ? up5k_share(*c.ice40) : c.area_um2; }

Recommendation recommend(std::vector<UnitCandidate> cands, std::optional<double> budget) {
  Recommendation r;
  r.budget = budget;
  std::vector<std::pair<double, double>> pts;
  for (const auto& c : cands) pts.emplace_back(cost_of(c), c.max_err_blinn);
  const auto on = pareto_front(pts);
  for (std::size_t i = 0; i < cands.size(); ++i) {
    cands[i].on_front = on[i];
    cands[i].meets = budget && cands[i].max_err_blinn <= *budget;
  }
  std::vector<const UnitCandidate*> front;
  for (const auto& c : cands)
    if (c.on_front) front.push_back(&c);
  std::sort(front.begin(), front.end(), [](const UnitCandidate* a, const UnitCandidate* b) {
    return cost_of(*a) < cost_of(*b) || (cost_of(*a) == cost_of(*b) && a->max_err_blinn < b->max_err_blinn);
  });
  for (const auto* c : front) r.front.push_back(c->unit);
  auto choose = [&r](const UnitCandidate& c) {
    r.unit = c.unit, r.area_um2 = c.area_um2, r.max_err_blinn = c.max_err_blinn, r.meets = c.meets;
    r.ice40 = c.ice40;
  };
  if (cands.empty()) {
    r.reason = "no candidate unit";
  } else if (budget) {
    const UnitCandidate* best = nullptr;
    for (const auto& c : cands)
      if (c.meets && (!best || cost_of(c) < cost_of(*best) ||
                      (cost_of(c) == cost_of(*best) && c.max_err_blinn < best->max_err_blinn)))
        best = &c;
    const std::string want = "[unit] max_err_blinn = " + format_double(*budget);
    if (best) {
      choose(*best);
      std::size_t meeting = 0;
      for (const auto& c : cands) meeting += c.meets;
      r.reason = "the cheapest of the " + std::to_string(meeting) + " of " + std::to_string(cands.size()) +
                 " candidates within " + want + ": " + figures(*best);
    } else {
      const UnitCandidate* closest = &cands.front();
      for (const auto& c : cands)
        if (c.max_err_blinn < closest->max_err_blinn ||
            (c.max_err_blinn == closest->max_err_blinn && cost_of(c) < cost_of(*closest)))
          closest = &c;
      choose(*closest);
      r.reason = "none of the " + std::to_string(cands.size()) + " candidates meets " + want +
                 "; the closest is " + figures(*closest);
    }
  } else {
    choose(*front.front());
    std::string list;
    for (const auto* c : front) list += (list.empty() ? "" : ", ") + figures(*c);
    r.reason = "no [unit] max_err_blinn: the front of area against error is " + list +
               "; the cheapest is named; set max_err_blinn to choose";
  }
  r.candidates = std::move(cands);
  return r;
}

Recommendation recommend(const Plan& plan, const CandidateOptions& opt) {
  std::vector<std::string> refused;
  auto cands = unit_candidates(plan, opt, &refused);
  Recommendation r = recommend(std::move(cands), plan.scene.max_err_blinn);
  r.refused = std::move(refused);
  return r;
}

nlohmann::ordered_json recommendation_json(const Recommendation& r) {
  nlohmann::ordered_json j;
  j["unit"] = r.unit;
  j["reason"] = r.reason;
  j["area_um2"] = r.area_um2;
  j["max_err_blinn"] = r.max_err_blinn;
  // Without a budget there is nothing to meet.
  j["meets"] = r.budget ? nlohmann::ordered_json(r.meets) : nlohmann::ordered_json(nullptr);
  j["budget_max_err_blinn"] = r.budget ? nlohmann::ordered_json(*r.budget) : nlohmann::ordered_json(nullptr);
  j["front"] = r.front;
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& c : r.candidates)
    a.push_back({{"unit", c.unit}, {"description", c.description}, {"max_err_blinn", c.max_err_blinn},
                 {"max_err_blinn_by_material", c.max_err_blinn_by_material}, {"worst_material", c.worst_material},
                 {"area_um2", c.area_um2}, {"area_from", c.area_from}, {"fmax_mhz", c.fmax_mhz},
                 {"clock_mhz", c.clock_mhz}, {"frame_ms", c.frame_ms}, {"on_front", c.on_front},
                 {"meets", c.meets}, {"plan_unit", c.plan_unit}});
  // On an FPGA target: LUTs and DSPs, and the share of a UP5K they are compared by.
  auto resources = [](const std::optional<Ice40Resources>& x) {
    if (!x) return nlohmann::ordered_json(nullptr);
    return nlohmann::ordered_json{{"lut4", x->lut4}, {"mac16", x->mac16}, {"dff", x->dff}, {"up5k_share", up5k_share(*x)}};
  };
  for (std::size_t i = 0; i < r.candidates.size(); ++i) a[i]["ice40"] = resources(r.candidates[i].ice40);
  j["candidates"] = a;
  j["refused"] = r.refused;
  j["compared_by"] = r.ice40 ? "up5k_share" : "area_um2";
  j["ice40"] = resources(r.ice40);
  return j;
}

std::string recommendation_text(const Recommendation& r) {
  std::ostringstream o;
  char b[256];
  o << "Recommendation (whole units for the scene's materials; worst max |value - Blinn| over them"
    << (r.budget ? ", [unit] max_err_blinn = " + format_double(*r.budget) : std::string(", no [unit] max_err_blinn"))
    << ")\n";
  // On an FPGA target the area is LUTs and DSPs, compared by the share of a UP5K.
  const bool fpga = r.ice40.has_value();
  o << (fpga ? "  unit           worst err  on                  LUT4  MAC16  of UP5K  from        fmax MHz  frame ms  front"
             : "  unit           worst err  on               area mm2  from        fmax MHz  frame ms  front")
    << (r.budget ? "  meets" : "") << "\n";
  for (const auto& c : r.candidates) {
    if (c.ice40)
      std::snprintf(b, sizeof b, "  %-13s %10.4g  %-14s %9.0f %6lld %8.2f  %-10s %9.1f %9.3f  %-5s", c.unit.c_str(),
                    c.max_err_blinn, c.worst_material.c_str(), c.ice40->lut4, c.ice40->mac16, up5k_share(*c.ice40),
                    c.area_from.c_str(), c.fmax_mhz, c.frame_ms, c.on_front ? "yes" : "no");
    else
      std::snprintf(b, sizeof b, "  %-13s %10.4g  %-14s %10.4f  %-10s %9.1f %9.3f  %-5s", c.unit.c_str(), c.max_err_blinn,
                    c.worst_material.c_str(), c.area_um2 * 1e-6, c.area_from.c_str(), c.fmax_mhz, c.frame_ms,
                    c.on_front ? "yes" : "no");
    o << b << (r.budget ? (c.meets ? "  yes" : "  no") : "") << "\n";
  }
  for (const auto& x : r.refused) o << "  not a candidate: " << x << "\n";
  o << "  -> " << (r.unit.empty() ? "none" : r.unit) << ": " << r.reason << "\n";
  return o.str();
}

void write_hardware_front_gnuplot(std::ostream& os, const std::string& csv_file, const std::string& png_file,
                                  const std::vector<ErrorRuntimeRow>& rows, FrontAxis axis) {
  // CSV columns (write_error_runtime_csv): 13 hw_frame_ms, 15 area_um2,
  // 18 hw_pareto, 19 hw_pareto_frame.
  const bool area = axis == FrontAxis::area;
  write_error_plot_gnuplot(
      os, csv_file, png_file, rows,
      {area ? "$15" : "$13", area ? "$18" : "$19",
       area ? "area (um^2; the flow where it ran, else the delay and area model)"
            : "hardware time per frame (ms) at the plan clock",
       std::string("Error against ") + (area ? "area" : "frame time") + " of the hardware rows", "1300,800", true,
       true});
}

}  // namespace lobefx
