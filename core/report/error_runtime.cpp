#include "error_runtime.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>

#include "domain.hpp"
#include "hardware_front.hpp"
#include "models.hpp"
#include "peer_lut.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

namespace lobefx {
namespace {

volatile double g_sink;  // keeps timed results alive

template <class F>
double ns_per_eval(std::size_t evals, std::size_t period, F f) {
  double acc = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < evals; ++i) acc += f(i % period);
  const auto t1 = std::chrono::steady_clock::now();
  g_sink = acc;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(evals);
}

// The unit's CPU time on the model's batch path (eval_batch, as a caller with
// many samples runs it; the scalar eval gives the same bits, slower): every
// code as material mat at n code nc, the whole batch again until evals are
// timed; the median of five such timings, as one lasts well under a time
// slice, so that a single preemption on a shared machine would dominate it.
double batch_ns_per_eval(const UnitModel& u, const std::vector<InputCodes>& codes, std::uint32_t mat,
                         std::int64_t nc, std::size_t evals) {
  const std::size_t len = codes.size();
  if (len == 0) return 0;
  std::vector<std::int32_t> c[6];
  for (const InputCodes& x : codes)
    for (int j = 0; j < 6; ++j) c[j].push_back(static_cast<std::int32_t>(x[j]));
  const std::vector<std::uint16_t> mats(len, static_cast<std::uint16_t>(mat));
  const std::vector<std::uint32_t> n_codes(len, static_cast<std::uint32_t>(nc));
  const InputBatch b{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(),
                     c[5].data(), mats.data(), len,         n_codes.data()};
  std::vector<std::int64_t> y(len);
  const std::size_t rounds = std::max<std::size_t>(1, (evals + len - 1) / len);
  double acc = 0;
  std::array<double, 5> ns{};
  for (double& t : ns) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < rounds; ++r) {
      u.eval_batch(b, y.data());
      acc += u.y_value(y[r % len]);
    }
    const auto t1 = std::chrono::steady_clock::now();
    t = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(rounds * len);
  }
  g_sink = acc;
  std::nth_element(ns.begin(), ns.begin() + 2, ns.end());
  return ns[2];
}

constexpr std::uint64_t kSampleSeed = kErrorRuntimeSeed;

// The n input of the plan's unit for material m's rows (labelled with m.n):
// its code for a per-pixel material, else unused.
std::int64_t n_code_of(const UnitModel& planned, const PlannedMaterial& m) {
  return m.per_pixel ? planned.quantize_n(m.n) : 0;
}

// Runs f for material m; an error from it names the material.
template <class F>
void naming(const PlannedMaterial& m, F f) {
  try {
    f();
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error("material '" + m.name + "': " + e.what());
  }
}

}  // namespace

std::vector<VectorPair> judged_pairs(const Plan& plan, std::size_t mi,
                                     const std::vector<std::vector<VectorPair>>& given, std::size_t samples) {
  if (mi < given.size() && !given[mi].empty()) return given[mi];
  const PlannedMaterial& m = plan.materials.at(mi);
  return lobe_samples(m.n, m.k, samples, kSampleSeed, m.scale);
}

std::vector<ErrorRuntimeSample> error_runtime_samples(const Plan& plan, const UnitModel& planned,
                                                      const ErrorRuntimeOptions& opt) {
  std::vector<ErrorRuntimeSample> out;
  for (std::size_t mi = 0; mi < plan.materials.size(); ++mi) {
    const PlannedMaterial& m = plan.materials[mi];
    naming(m, [&] {
      const std::int64_t nc = n_code_of(planned, m);
      for (const auto& p : judged_pairs(plan, mi, opt.pairs, opt.samples))
        out.push_back({planned.quantize(p.N, p.H), static_cast<std::uint32_t>(mi), nc});
    });
  }
  return out;
}

std::vector<ErrorRuntimeRow> error_runtime(const Plan& plan, const ErrorRuntimeOptions& opt) {
  std::vector<ErrorRuntimeRow> rows;
  const UnitCost cost = plan.cost;
  const UnitModel planned(plan.cfg);  // built once: its tables take MPFR time
  const TargetModel& tm = target_model(plan.timing.target);
  // Each hardware row's own pipeline latency, by row index (the frame's fill
  // at its clock, as the candidates count it; the plan's where none is known).
  std::map<std::size_t, int> latency_of;
  auto hw = [&](double area, double fmax, const char* from, int latency) {
    ErrorRuntimeRow& r = rows.back();
    r.area_um2 = area, r.fmax_mhz = fmax, r.area_from = area > 0 ? from : "";
    latency_of[rows.size() - 1] = latency;
  };
  // The plan's unit at other widths (all its materials), once per (mode,
  // input bits): a pipeline is cut for one unit's widths (its slices split
  // the operands of that width), so each variant is pipelined to the plan's
  // clock on its own; the model's figures none (0) where it refuses it.
  struct Variant {
    UnitConfig cfg;
    TimingEstimate timing;
  };
  std::map<std::pair<int, int>, Variant> variants;
  auto variant = [&](AngleMode mode, int b) -> const Variant& {
    const auto key = std::pair{static_cast<int>(mode), b};
    auto it = variants.find(key);
    if (it != variants.end()) return it->second;
    Variant v{plan.cfg, {}};
    v.cfg.mode = mode;
    v.cfg.input_bits = b;
    v.cfg.pipeline = PipelineConfig{};
    try {
      if (plan.pipeline) v.cfg.pipeline = plan_pipeline(v.cfg, plan.materials.size(), tm, plan.pipeline->clock_mhz).pipeline;
      v.timing = estimate_timing(v.cfg, plan.materials.size(), tm);
    } catch (const std::exception&) {
      v.timing = TimingEstimate{};
    }
    return variants.emplace(key, v).first->second;
  };
  // The plan's unit at the paper's scale, beside the tuned one (F_mod at
  // both): only when some material is tuned.
  std::unique_ptr<const UnitModel> paper;
  TimingEstimate paper_timing;
  if (std::any_of(plan.cfg.materials.begin(), plan.cfg.materials.end(),
                  [](const MaterialSpec& s) { return s.scale != kModA; })) {
    UnitConfig c = plan.cfg;
    for (auto& s : c.materials) s.scale = kModA;
    try {
      paper = std::make_unique<const UnitModel>(c);
      paper_timing = estimate_timing(c, plan.materials.size(), tm);
    } catch (const std::exception&) {  // widths sized for the tuned scales only: no such row
      paper.reset();
    }
  }
  // The scene planned as a Blinn unit, at the minimax scale and as a lut unit (the
  // recommendation's candidates, hardware_front.hpp), where they are other
  // units than the plan's: their rows beside the plan's, with their own
  // widths, input quantization and the model's area and fmax.
  struct Replan {
    std::string variant;
    std::unique_ptr<const UnitModel> unit;
    TimingEstimate timing;
    long long table_bits;
  };
  std::vector<Replan> replans;
  for (const Replanned& r : lobefx::replans(plan)) {
    if (!r.plan) continue;
    const UnitConfig& c = r.plan->cfg;
    replans.push_back({"plan " + std::string(name(c.mode)) + " B=" + std::to_string(c.input_bits) + " " + r.variant,
                       std::make_unique<const UnitModel>(c), r.plan->timing,
                       r.plan->cost.r_table_bits + r.plan->cost.c_table_bits});
  }
  const bool flow = opt.flow_area_um2 > 0;
  for (std::size_t mi = 0; mi < plan.materials.size(); ++mi) naming(plan.materials[mi], [&] {
    const PlannedMaterial& m = plan.materials[mi];
    const auto pairs = judged_pairs(plan, mi, opt.pairs, opt.samples);
    std::vector<double> xs, fb, fm;
    for (const auto& p : pairs) {
      xs.push_back(angle_between(p.N, p.H));
      fb.push_back(blinn(xs.back(), m.n));
      fm.push_back(angle_based(xs.back(), m.n, m.k, m.scale));  // the material's lobe F(a)
    }
    // timed: the row's CPU time per evaluation, where f's own is not it.
    auto row = [&](std::string ev, std::string variant, const std::function<double(std::size_t)>& f,
                   double cycles, long long bits, const std::function<double()>& timed = nullptr) {
      if (opt.cancelled && opt.cancelled()) throw Cancelled();
      ErrorRuntimeRow r;
      r.material = m.name;
      r.n = m.n;
      r.k = m.k;
      r.evaluator = std::move(ev);
      r.variant = std::move(variant);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const double v = f(i);
        r.max_err_blinn = std::max(r.max_err_blinn, std::abs(v - fb[i]));
        r.max_err_fmod = std::max(r.max_err_fmod, std::abs(v - fm[i]));
      }
      r.cpu_ns = timed ? timed() : ns_per_eval(opt.timing_evals, xs.size(), f);
      r.cycles_per_eval = cycles;
      r.table_bits = bits;
      rows.push_back(std::move(r));
    };
    const double n = m.n;
    const int k = m.k;
    row("blinn", "double", [&](std::size_t i) { return blinn(xs[i], n); }, 0, 0);
    row("F_ar", "double", [&](std::size_t i) { return f_ar(xs[i], n, k); }, 0, 0);
    row("F_mod", "double", [&](std::size_t i) { return f_mod(xs[i], n, k); }, 0, 0);
    if (m.scale != kModA) {  // the material's own scale beside the paper's
      const double a = m.scale;
      row("F(a)", "double a=" + format_double(a), [&](std::size_t i) { return angle_based(xs[i], n, k, a); }, 0, 0);
    }
    row("schlick", "double", [&](std::size_t i) { return schlick(std::cos(xs[i]), n); }, 0, 0);

    // The unit at the plan's internal widths, several input widths, both
    // modes; the material as the plan has it (its normalise switch, its n
    // range), so that a variant never quantizes a coef the plan's unit has not.
    for (AngleMode mode : {AngleMode::chord, AngleMode::dot})
      for (int b : opt.input_bits) {
        const Variant& v = variant(mode, b);
        UnitConfig c = v.cfg;
        c.materials = {m.spec()};
        const UnitModel unit(c);
        const std::int64_t vnc = n_code_of(unit, m);
        std::vector<InputCodes> codes;
        for (const auto& p : pairs) codes.push_back(unit.quantize(p.N, p.H));
        row("fixed", std::string(name(mode)) + " B=" + std::to_string(b),
            [&](std::size_t i) { return unit.y_value(unit.eval(codes[i], 0, vnc).y); }, 1,
            cost.r_table_bits + cost.c_table_bits,
            [&] { return batch_ns_per_eval(unit, codes, 0, vnc, opt.timing_evals); });
        const TimingEstimate& e = v.timing;
        hw(e.area_um2, e.fmax_mhz, "model", e.latency_cycles);
      }

    // The peer: cos^n by N.H with 12-bit entries, as shipped (256 entries) and
    // with as many entries as the unit's R and C tables have bits.
    const long long unit_bits = cost.r_table_bits + cost.c_table_bits;
    const int equal = static_cast<int>(std::max<long long>(2, unit_bits / 12));
    std::vector<InputCodes> codes;  // the plan's input quantization, as the unit gets it
    for (const auto& p : pairs) codes.push_back(planned.quantize(p.N, p.H));
    for (auto [e, w] : {std::pair{256, 12}, std::pair{equal, 12}}) {
      const CosPowerLut lut(n, e, w, plan.cfg.input_bits);
      row("lut", std::to_string(e) + "x" + std::to_string(w) + " by N.H",
          [&](std::size_t i) { return lut.value(lut.eval(codes[i])); }, 1, lut.table_bits());
      const PeerEstimate pe = estimate_peer_lut(e, w, plan.cfg.input_bits, 1, tm);
      hw(pe.area_um2, pe.fmax_mhz, "table-bits", pe.latency_cycles);
    }

    // The plan's own unit (its material table, this material's slot), and
    // the RTL of it: the same bits, at the simulator's speed.
    const auto mat = static_cast<std::uint32_t>(mi);
    const std::int64_t nc = n_code_of(planned, m);
    row("fixed", "plan " + std::string(name(plan.cfg.mode)) + " B=" + std::to_string(plan.cfg.input_bits),
        [&](std::size_t i) { return planned.y_value(planned.eval(codes[i], mat, nc).y); }, 1, unit_bits,
        [&] { return batch_ns_per_eval(planned, codes, mat, nc, opt.timing_evals); });
    if (flow)
      hw(opt.flow_area_um2, opt.flow_fmax_mhz, "flow", opt.latency_cycles);
    else
      hw(plan.timing.area_um2, plan.timing.fmax_mhz, "model", opt.latency_cycles);
    if (opt.rtl_ns_per_eval > 0) {
      ErrorRuntimeRow r = rows.back();
      r.evaluator = "rtl";
      r.variant = "verilated plan (bit-exact)";  // no comma: a CSV field
      r.cpu_ns = opt.rtl_ns_per_eval;
      rows.push_back(r);
      latency_of[rows.size() - 1] = latency_of[rows.size() - 2];
    }
    if (paper) {  // the same unit at a = 0.95 (its own input codes: the same quantizer)
      const std::int64_t pnc = n_code_of(*paper, m);
      row("fixed", "plan " + std::string(name(plan.cfg.mode)) + " B=" + std::to_string(plan.cfg.input_bits) + " a=0.95",
          [&](std::size_t i) { return paper->y_value(paper->eval(codes[i], mat, pnc).y); }, 1, unit_bits,
          [&] { return batch_ns_per_eval(*paper, codes, mat, pnc, opt.timing_evals); });
      hw(paper_timing.area_um2, paper_timing.fmax_mhz, "model", paper_timing.latency_cycles);
    }
    for (const Replan& rp : replans) {
      const UnitModel& u = *rp.unit;
      std::vector<InputCodes> rcodes;
      for (const auto& p : pairs) rcodes.push_back(u.quantize(p.N, p.H));
      const std::int64_t rnc = n_code_of(u, m);
      row("fixed", rp.variant, [&](std::size_t i) { return u.y_value(u.eval(rcodes[i], mat, rnc).y); }, 1,
          rp.table_bits, [&] { return batch_ns_per_eval(u, rcodes, mat, rnc, opt.timing_evals); });
      hw(rp.timing.area_um2, rp.timing.fmax_mhz, "model", rp.timing.latency_cycles);
    }
  });
  // The hardware rows at the estimated clock (one result per cycle), or at
  // the row's own fmax where that is lower: a unit cannot run faster than
  // it closes timing (as the candidates, unit_candidates, count it).
  if (opt.clock_mhz > 0)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ErrorRuntimeRow& r = rows[i];
      if (r.cycles_per_eval <= 0) continue;
      const bool own = r.fmax_mhz > 0 && r.fmax_mhz < opt.clock_mhz;
      const double mhz = own ? r.fmax_mhz : opt.clock_mhz;
      const auto l = latency_of.find(i);
      const int latency = l != latency_of.end() && l->second > 0 ? l->second : opt.latency_cycles;
      r.hw_ns = r.cycles_per_eval * 1e3 / mhz;
      r.hw_frame_ms = (r.cycles_per_eval * static_cast<double>(opt.frame_evaluations) + latency) / (mhz * 1e3);
      r.hw_clock = own ? "its own fmax (" + r.area_from + (r.area_from == "flow" ? "" : "; estimated") +
                             "), lower than " + opt.clock_from
                       : opt.clock_from;
    }
  // Pareto front per material: no other row both faster and more accurate.
  for (auto& r : rows) {
    r.pareto = std::none_of(rows.begin(), rows.end(), [&](const ErrorRuntimeRow& o) {
      return o.material == r.material && &o != &r && o.cpu_ns <= r.cpu_ns &&
             o.max_err_blinn <= r.max_err_blinn &&
             (o.cpu_ns < r.cpu_ns || o.max_err_blinn < r.max_err_blinn);
    });
  }
  mark_hardware_front(rows);
  return rows;
}

// A field with no comma: the clock's source is prose ("(estimated, no
// synthesis)"), and a comma in it would shift every column after it.
static std::string csv_field(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  return s;
}

void write_error_runtime_csv(std::ostream& os, const std::vector<ErrorRuntimeRow>& rows) {
  os << "material,n,k,evaluator,variant,max_err_blinn,max_err_fmod,cpu_ns,cycles_per_eval,"
        "table_bits,pareto,hw_ns,hw_frame_ms,hw_clock,area_um2,area_from,fmax_mhz,hw_pareto,hw_pareto_frame\n";
  for (const auto& r : rows)
    os << r.material << ',' << format_double(r.n) << ',' << r.k << ',' << r.evaluator << ','
       << r.variant << ',' << format_double(r.max_err_blinn) << ','
       << format_double(r.max_err_fmod) << ',' << format_double(r.cpu_ns) << ','
       << format_double(r.cycles_per_eval) << ',' << r.table_bits << ',' << r.pareto << ','
       << format_double(r.hw_ns) << ',' << format_double(r.hw_frame_ms) << ',' << csv_field(r.hw_clock) << ','
       << format_double(r.area_um2) << ',' << r.area_from << ',' << format_double(r.fmax_mhz) << ','
       << r.hw_pareto << ',' << r.hw_pareto_frame << '\n';
}

void write_error_runtime_json(std::ostream& os, const std::vector<ErrorRuntimeRow>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& r : rows)
    a.push_back({{"material", r.material}, {"n", r.n}, {"k", r.k}, {"evaluator", r.evaluator},
                 {"variant", r.variant}, {"max_err_blinn", r.max_err_blinn},
                 {"max_err_fmod", r.max_err_fmod}, {"cpu_ns", r.cpu_ns},
                 {"cycles_per_eval", r.cycles_per_eval}, {"table_bits", r.table_bits},
                 {"pareto", r.pareto}, {"hw_ns", r.hw_ns}, {"hw_frame_ms", r.hw_frame_ms},
                 {"hw_clock", r.hw_clock}, {"area_um2", r.area_um2}, {"area_from", r.area_from},
                 {"fmax_mhz", r.fmax_mhz}, {"hw_pareto", r.hw_pareto}, {"hw_pareto_frame", r.hw_pareto_frame}});
  os << a.dump(2) << "\n";
}

void write_error_plot_gnuplot(std::ostream& os, const std::string& csv_file, const std::string& png_file,
                              const std::vector<ErrorRuntimeRow>& rows, const ErrorPlotSpec& p) {
  std::set<std::string> materials;
  for (const auto& r : rows) materials.insert(r.material);
  os << "set terminal pngcairo size " << p.size << "\nset output '" << png_file << "'\n"
     << "set datafile separator ','\nset logscale xy\nset grid\n"
     << "set xlabel '" << p.xlabel << "'\n"
     << "set ylabel 'max |value - Blinn| (lobe units)'\n"
     << "set title '" << p.title << "; filled = Pareto front of its material'\n"
     << "set key outside right\n";
  os << "plot ";
  bool first = true;
  int i = 1;
  for (const auto& m : materials) {
    if (!first) os << ", \\\n     ";
    first = false;
    // Column 6 is the error, floored at 1e-7 so that Blinn itself (error 0)
    // shows on the log axis; the front is filled.
    const std::string sel = "(strcol(1) eq '" + m + "'" + (p.x_positive_only ? " && " + p.x_col + " > 0" : "");
    const std::string y = "($6 > 1e-7 ? $6 : 1e-7)";
    os << "'" << csv_file << "' using (" << sel << " ? " << p.x_col << " : 1/0)):" << y << " with points pt 6 lc "
       << i << " title '" << m << "', \\\n     '" << csv_file << "' using (" << sel << " && " << p.front_col
       << " == 1 ? " << p.x_col << " : 1/0)):" << y << " with points pt 7 ps 1.5 lc " << i << " notitle";
    if (p.labels)
      os << ", \\\n     '" << csv_file << "' using (" << sel << " ? " << p.x_col << " : 1/0)):" << y
         << ":(strcol(4).' '.strcol(5)) with labels font ',7' left offset char 0.6,0.4 tc lt " << i << " notitle";
    ++i;
  }
  os << "\n";
}

void write_error_runtime_gnuplot(std::ostream& os, const std::string& csv_file,
                                 const std::string& png_file,
                                 const std::vector<ErrorRuntimeRow>& rows) {
  // Column 8 is cpu_ns, 11 the Pareto flag.
  write_error_plot_gnuplot(os, csv_file, png_file, rows,
                           {"$8", "$11", "CPU time per evaluation (ns), this machine", "Error against run time",
                            "1100,700", false, false});
}

}  // namespace lobefx
