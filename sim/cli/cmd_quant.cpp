// lobefx quant: quantization-error analysis of the fixed-point unit model
// (core/fixed/quant_error.hpp) for one material or over the (n, k) grid.
#include <algorithm>
#include <optional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "bound_json.hpp"
#include "context.hpp"
#include "domain.hpp"
#include "error_bound.hpp"
#include "flag_checks.hpp"
#include "quant_error.hpp"
#include "runtime_verilate.hpp"
#include "tables.hpp"
#include "unit_config.hpp"
#include "unit_model.hpp"

namespace lobefx::cli {
namespace {

struct QuantArgs {
  double n = 0;
  int k = 0;
  bool grid = false;
  std::string mode = "chord";
  std::string lobe = name(Lobe::fmod);
  int input_bits = 0;  // 0: the default configuration's
  std::size_t samples = 100000;
  std::uint64_t seed = 1;
  bool json = false;
  bool exhaustive = false;  // the bounds over every q code beside the samples
  Shard shard;  // --grid: this process's part of the grid points
};

nlohmann::json pair_json(const Worst& w, double n, int k) {
  const auto& v = w.v;
  return {{"nx", v.N.x}, {"ny", v.N.y}, {"nz", v.N.z}, {"hx", v.H.x}, {"hy", v.H.y},
          {"hz", v.H.z}, {"n", n},      {"k", k},      {"ulp", w.ulp}};
}

nlohmann::json stats_json(const QuantStats& s, const UnitConfig& cfg, std::uint64_t seed) {
  return {{"n", s.n},
          {"k", s.k},
          {"mode", name(cfg.mode)},
          {"lobe", name(cfg.lobe)},
          {"input_bits", cfg.input_bits},
          {"y_frac", cfg.y_frac},
          {"samples", s.samples},
          {"seed", seed},
          {"arith_max_ulp", s.arith_max_ulp},
          {"arith_rms_ulp", s.arith_rms_ulp},
          {"datapath_max_ulp", s.datapath_max_ulp},
          {"datapath_rms_ulp", s.datapath_rms_ulp},
          {"e2e_max_ulp", s.e2e_max_ulp},
          {"e2e_rms_ulp", s.e2e_rms_ulp},
          {"model_max_rel", s.model_max_rel},
          {"norm_max_rel", s.norm_max_rel},
          {"norm_max_rel_y", s.norm_max_rel_y},
          {"worst", pair_json(s.worst_e2e, s.n, s.k)},
          {"worst_arith", pair_json(s.worst_arith, s.n, s.k)},
          {"worst_datapath", pair_json(s.worst_datapath, s.n, s.k)}};
}

std::string csv_row(const Worst& w, double n, int k) {
  const auto& v = w.v;
  std::ostringstream o;
  o << format_double(v.N.x) << ',' << format_double(v.N.y) << ',' << format_double(v.N.z) << ','
    << format_double(v.H.x) << ',' << format_double(v.H.y) << ',' << format_double(v.H.z) << ','
    << format_double(n) << ',' << k;
  return o.str();
}

void run_quant(Context& ctx, const QuantArgs& a) {
  UnitConfig cfg = default_config();
  cfg.materials.clear();
  cfg.mode = parse_angle_mode(a.mode);
  cfg.lobe = parse_lobe(a.lobe);
  if (cfg.cos_power()) cfg.k_max = 1;  // no power stage
  if (cfg.table_lobe()) cfg.r_addr_bits = 12;  // 2^12 intervals, the range cut at each n's zero (below)
  if (a.input_bits) cfg.input_bits = a.input_bits;
  cfg.validate();
  if (a.samples < 1) throw DomainError("--samples", static_cast<double>(a.samples), ">= 1");

  std::vector<MaterialSpec> points;
  std::size_t first = 0, grid_points = 0;  // the grid's index of points[0]; its size
  if (a.grid) {
    const std::vector<MaterialSpec> all = quant_grid(cfg.lobe);
    grid_points = all.size();
    if (a.shard.count > grid_points)
      throw FlagError("lobefx quant: --shard = " + std::to_string(a.shard.index) + "/" +
                      std::to_string(a.shard.count) + " is out of range; allowed: N <= " +
                      std::to_string(grid_points) + " (the grid's points)");
    // Shard I of N: points [I P / N, (I+1) P / N), so the shards never overlap and cover the grid.
    first = a.shard.index * grid_points / a.shard.count;
    const std::size_t end = (a.shard.index + 1) * grid_points / a.shard.count;
    points.assign(all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(end));
  } else {
    check_material(cfg, a.n, a.k);
    points = {{a.n, a.k}};
  }
  const UnitModel model(cfg);
  std::vector<QuantStats> stats;
  std::vector<ErrorBound> bounds;  // --exhaustive
  for (const auto& p : points) {
    std::optional<UnitModel> lut_model;
    if (cfg.table_lobe()) {
      // lut: a table per n, over the range where its cos^n is not yet 0.
      UnitConfig c = cfg;
      c.r_range_bits = std::min(lut_range_bits(p.n, c.y_frac), c.q_frac - c.r_addr_bits);
      lut_model.emplace(c);
    }
    const UnitModel& m = lut_model ? *lut_model : model;
    stats.push_back(analyse(m, p.n, p.k, a.samples, a.seed));
    if (a.exhaustive) bounds.push_back(bound_error(m, {p.n, p.k}));
  }
  // The bounds beside the sampled maxima (--exhaustive).
  auto with_bound = [&](nlohmann::json j, std::size_t i) {
    if (i < bounds.size()) {
      j["datapath_max_ulp_bound"] = bounds[i].datapath_max_ulp_bound;
      j["e2e_max_ulp_bound"] = bounds[i].e2e_max_ulp_bound;
      j["bound"] = error_bound_json<nlohmann::json>(bounds[i]);
    }
    return j;
  };

  if (a.json) {
    if (a.grid) {
      nlohmann::json arr = nlohmann::json::array();
      const std::string hash = cosim::unit_hash(model);  // the configuration analysed (lobefx merge compares it)
      for (std::size_t i = 0; i < stats.size(); ++i) {
        nlohmann::json j = with_bound(stats_json(stats[i], cfg, a.seed), i);
        j["grid_index"] = first + i;  // lobefx merge puts the shards' points back in order
        j["grid_points"] = grid_points;
        j["unit_hash"] = hash;
        arr.push_back(std::move(j));
      }
      ctx.out << arr.dump(2) << "\n";
    } else {
      ctx.out << with_bound(stats_json(stats[0], cfg, a.seed), 0).dump(2) << "\n";
    }
    return;
  }
  ctx.out << "lobefx quant: lobe " << name(cfg.lobe) << ", mode " << name(cfg.mode) << ", input " << cfg.input_fmt().str()
          << ", y u" << (cfg.y_frac + 1) << "." << cfg.y_frac << " (errors in ulps of 2^-"
          << cfg.y_frac << "), " << a.samples << " samples per (n,k), seed " << a.seed << "\n";
  if (a.grid && a.shard.count > 1)
    ctx.out << "shard " << a.shard.index << "/" << a.shard.count << ": grid points " << first << ".."
            << first + points.size() - 1 << " of " << grid_points << "\n";
  if (cfg.cos_power())
    ctx.out << "arith: vs cos^n(angle of the quantized vectors); datapath: vs (1 - q/2)^n of the "
               "unit's exact q; e2e: vs cos^n(exact vectors)\n";
  else
    ctx.out << "arith: vs F_mod(angle of the quantized vectors); datapath: vs F_mod(angle of the "
               "unit's exact q); e2e: vs F_mod(exact vectors)\n";
  ctx.out << std::setw(7) << "n" << std::setw(3) << "k" << std::setw(11) << "arith_max"
          << std::setw(11) << "arith_rms" << std::setw(11) << "dpath_max" << std::setw(11)
          << "e2e_max" << std::setw(11) << "e2e_rms" << std::setw(12) << "model_rel"
          << std::setw(12) << "norm_rel" << "\n";
  ctx.out << std::fixed;
  for (const auto& s : stats) {
    ctx.out << std::setw(7) << std::setprecision(0) << s.n << std::setw(3) << s.k
            << std::setprecision(4) << std::setw(11) << s.arith_max_ulp << std::setw(11)
            << s.arith_rms_ulp << std::setw(11) << s.datapath_max_ulp << std::setw(11)
            << s.e2e_max_ulp << std::setw(11) << s.e2e_rms_ulp << std::scientific
            << std::setprecision(3) << std::setw(12) << s.model_max_rel << std::setw(12)
            << s.norm_max_rel << std::fixed << "\n";
  }
  if (!bounds.empty()) {
    ctx.out << "bounds over every q code (exhaustive through the batch path; datapath: + stage 1's rounding "
               "through the lobe's slope, e2e: + the inputs' rounding)\n"
            << std::setw(7) << "n" << std::setw(3) << "k" << std::setw(11) << "codes_max" << std::setw(11)
            << "dpath_bnd" << std::setw(11) << "e2e_bnd" << std::setw(13) << "slope" << std::setw(14)
            << "evaluated" << "  scan\n";
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const ErrorBound& b = bounds[i];
      ctx.out << std::setw(7) << std::setprecision(0) << b.n << std::setw(3) << b.k << std::setprecision(4)
              << std::setw(11) << b.q_codes_max_ulp << std::setw(11) << b.datapath_max_ulp_bound << std::setw(11)
              << b.e2e_max_ulp_bound << std::scientific << std::setprecision(3) << std::setw(13) << b.slope_ulp
              << std::fixed << std::setw(14) << b.evaluated << "  " << name(b.scan) << "\n";
    }
  }
  ctx.out.unsetf(std::ios::floatfield);
  // The worst e2e and arith inputs, replayable through eval --fixed.
  const QuantStats* we = &stats[0];
  const QuantStats* wa = &stats[0];
  for (const auto& s : stats) {
    if (s.worst_e2e.ulp > we->worst_e2e.ulp) we = &s;
    if (s.worst_arith.ulp > wa->worst_arith.ulp) wa = &s;
  }
  ctx.out << "worst e2e " << we->worst_e2e.ulp << " ulp at: " << csv_row(we->worst_e2e, we->n, we->k)
          << "\nworst arith " << wa->worst_arith.ulp
          << " ulp at: " << csv_row(wa->worst_arith, wa->n, wa->k) << "\n"
          << "replay: printf 'nx,ny,nz,hx,hy,hz,n,k\\n" << csv_row(we->worst_e2e, we->n, we->k)
          << "\\n' | lobefx eval --fixed\n";
}

}  // namespace

void register_quant(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "quant", "Quantization error of the fixed-point unit (arith, datapath, e2e, model)");
  auto args = std::make_shared<QuantArgs>();
  auto* on = add_real(cmd, "--n", args->n, "shininess n (with --k)", 1, default_config().n_max);
  auto* ok = add_whole(cmd, "--k", args->k, "power k, 1..k_max (with --n)", 1, default_config().k_max);
  auto* og = cmd->add_flag("--grid", args->grid, "n in 2..1e4 (13 values), k in 1..5");
  on->needs(ok);
  ok->needs(on);
  og->excludes(on);
  og->excludes(ok);
  add_choice(cmd, "--mode", args->mode, "angle stage: chord (default) or dot", {"chord", "dot"});
  // The kinds' names and what each computes (unit_kind.hpp); a cos^n kind's
  // k is 1 (--grid: one point per n), a table kind's tables have 2^12
  // intervals up to where cos^n is 0.
  std::vector<std::string> kinds;
  std::string help;
  for (const Lobe l : all_kinds()) {
    kinds.push_back(name(l));
    help += std::string(help.empty() ? "" : "; ") + name(l) + (args->lobe == name(l) ? " (default)" : "") + ": " +
            kind_row(l).summary;
  }
  add_choice(cmd, "--lobe", args->lobe,
             help + " (cos^n: k = 1, --grid one point per n; a table per n: 2^12 intervals up to where cos^n is 0)",
             kinds);
  add_whole(cmd, "--input-bits", args->input_bits,
            "width B of each N, H component (sB.(B-1)); default 24", 4, 30);
  add_whole(cmd, "--samples", args->samples, "samples per (n, k); default 100000", std::size_t{1},
            FlagLimits::kQuantSamplesMax);
  add_seed(cmd, "--seed", args->seed, "seed of the sample generator; default 1");
  auto* osh = add_shard(cmd, "--shard", args->shard,
                        "with --grid: only part I of N of the grid's points (lobefx merge puts the parts' JSON together)");
  osh->needs(og);
  cmd->add_flag("--exhaustive", args->exhaustive,
                "also the bounds over every q code (datapath_max_ulp_bound, e2e_max_ulp_bound): the unit after "
                "stage 1 evaluated on each code (core/fixed/error_bound.hpp)");
  cmd->add_flag("--json", args->json,
                "JSON: one object, or an array with --grid (each point with grid_index, grid_points, unit_hash)");
  cmd->footer(
      "Errors in ulps of y = c^k (2^-y_frac). arith: against double F_mod of the angle between "
      "the quantized vectors; datapath: of the angle the unit's exact q implies; e2e: of the "
      "exact vectors. model_max_rel: max epicenter |F_mod - F_B| / F_B. worst: the input of "
      "the largest e2e error (worst_arith, worst_datapath likewise), replayable with eval --fixed.");
  cmd->callback([&ctx, args, cmd, on, og] {
    if (!on->count() && !og->count())
      throw CLI::RequiredError("quant needs --n N --k K or --grid");
    (void)cmd;
    try {
      run_quant(ctx, *args);
    } catch (const DomainError& e) {  // n and k together (k < n, n >= k / 0.95)
      ctx.err << "lobefx quant: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
