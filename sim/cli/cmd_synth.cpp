// lobefx synth [SCENE] [--config NAME] [--out DIR] [--json] [--no-pnr]: emit
// the unit's RTL into DIR, synthesise it (sim/synth: Yosys coarse cells,
// synth_ice40, nextpnr-ice40 where it fits) and print the cost model's
// figures beside Yosys's, the iCE40 counts, fmax and the time per evaluation
// and per frame at that clock.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "context.hpp"
#include "cost_model.hpp"
#include "flag_checks.hpp"
#include "plan_report.hpp"
#include "rtl_emit.hpp"
#include "synth_report.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {
namespace {

using nlohmann::ordered_json;

std::string width_key(int a, int b) { return std::to_string(std::max(a, b)) + "x" + std::to_string(std::min(a, b)); }

// The model's multipliers by the widths synthesis is left with (cost_model.hpp
// synth_a_bits, synth_b_bits), to set beside Yosys's.
std::map<std::string, int> model_synth_widths(const UnitCost& c) {
  std::map<std::string, int> m;
  for (const auto& x : c.multipliers) ++m[width_key(x.synth_a_bits, x.synth_b_bits)];
  return m;
}

ordered_json report_json(const ChosenUnit& u, const UnitCost& cost, const synth::SynthReport& r,
                         const synth::SynthOptions& opt) {
  ordered_json j;
  j["unit"] = u.name;
  j["scene"] = u.scene ? ordered_json(u.scene->file) : ordered_json(nullptr);
  j["rtl_dir"] = r.rtl_dir;
  j["work_dir"] = r.work_dir;
  j["cost_model"] = cost_json(cost);
  for (const auto& [w, n] : model_synth_widths(cost)) j["cost_model"]["multipliers_by_synth_width"][w] = n;
  ordered_json y;
  std::map<std::string, int> yw;
  for (const auto& m : r.coarse.multipliers) ++yw[width_key(m.a_bits, m.b_bits)];
  y["multipliers"] = r.coarse.multipliers.size();
  y["multipliers_by_width"] = ordered_json::object();
  for (const auto& [w, n] : yw) y["multipliers_by_width"][w] = n;
  for (const auto& m : r.coarse.multipliers)
    y["multiplier_list"].push_back({{"a_bits", m.a_bits}, {"b_bits", m.b_bits}, {"signed", m.is_signed}, {"src", m.src}});
  y["table_bits"] = r.coarse.table_bits();
  for (const auto& m : r.coarse.memories)
    y["memories"].push_back({{"name", m.name}, {"size", m.size}, {"width", m.width}, {"bits", m.bits()}});
  y["register_bits"] = r.coarse.register_bits;
  j["yosys"] = y;
  ordered_json ice;
  ice["lut4"] = r.ice40.lut4;
  ice["carry"] = r.ice40.carry;
  ice["dff"] = r.ice40.dff;
  ice["mac16"] = r.ice40.mac16;
  ice["ram40_4k"] = r.ice40.ram40;
  for (const auto& [t, n] : r.ice40.cells) ice["cells"][t] = n;
  j["ice40"] = ice;
  const auto& p = r.pnr;
  ordered_json pj{{"status", p.status}, {"device", p.device}, {"package", p.package}, {"seed", opt.seed},
                  {"reason", p.reason},   {"log", p.log},       {"report", p.report}};
  if (p.status == "placed") {
    pj["fmax_mhz"] = p.fmax_mhz;
    pj["ns_per_evaluation"] = 1e3 / p.fmax_mhz;
  }
  pj["lc_used"] = p.lc_used;
  pj["lc_available"] = p.lc_available;
  pj["dsp_used"] = p.dsp_used;
  pj["dsp_available"] = p.dsp_available;
  pj["ram_used"] = p.ram_used;
  pj["ram_available"] = p.ram_available;
  pj["io_used"] = p.io_used;
  j["pnr"] = pj;
  if (u.scene) {
    const long long ev = static_cast<long long>(u.scene->width) * u.scene->height * u.scene->lights;
    ordered_json f{{"width", u.scene->width}, {"height", u.scene->height}, {"lights", u.scene->lights},
                   {"evaluations", ev}, {"cycles", cost.cycles_for(ev)}};
    if (p.status == "placed") f["seconds"] = static_cast<double>(cost.cycles_for(ev)) / (p.fmax_mhz * 1e6);
    j["frame"] = f;
  }
  return j;
}

void print_text(const ordered_json& j, std::ostream& o) {
  char b[512];
  const auto &c = j["cost_model"], &y = j["yosys"], &ice = j["ice40"], &p = j["pnr"];
  o << "lobefx synth: " << (j["scene"].is_null() ? "config " + j["unit"].get<std::string>() : j["scene"].get<std::string>())
    << " -> " << j["rtl_dir"].get<std::string>() << " (logs in " << j["work_dir"].get<std::string>() << ")\n\n";
  o << "                              cost model        yosys\n";
  std::snprintf(b, sizeof b, "  multipliers               %10d   %10d\n", c["multipliers"].get<int>(), y["multipliers"].get<int>());
  o << b;
  std::map<std::string, std::pair<int, int>> w;
  for (const auto& [k, n] : c["multipliers_by_synth_width"].items()) w[k].first = n.get<int>();
  for (const auto& [k, n] : y["multipliers_by_width"].items()) w[k].second = n.get<int>();
  for (const auto& [k, n] : w) {
    std::snprintf(b, sizeof b, "    %-22s  %10d   %10d\n", k.c_str(), n.first, n.second);
    o << b;
  }
  std::snprintf(b, sizeof b,
                "  table bits (as declared)  %10lld\n  table bits (stored)       %10lld   %10lld\n"
                "  register bits             %10lld   %10lld\n"
                "  latency (cycles)          %10d\n  initiation interval       %10d\n",
                c["table_bits"].get<long long>(), c["table_stored_bits"].get<long long>(),
                y["table_bits"].get<long long>(), c["register_bits"].get<long long>(),
                y["register_bits"].get<long long>(),
                c["latency_cycles"].get<int>(),
                c["initiation_interval"].get<int>());
  o << b;
  std::snprintf(b, sizeof b,
                "\nice40 (synth_ice40 -dsp, lobefx_top): SB_LUT4 %lld, SB_CARRY %lld, flip-flops %lld, "
                "SB_MAC16 %lld, SB_RAM40_4K %lld\n",
                ice["lut4"].get<long long>(), ice["carry"].get<long long>(), ice["dff"].get<long long>(),
                ice["mac16"].get<long long>(), ice["ram40_4k"].get<long long>());
  o << b;
  const std::string st = p["status"].get<std::string>();
  if (st == "placed") {
    std::snprintf(b, sizeof b,
                  "nextpnr-ice40 %s %s (seed %d, with the 4-pin wrapper): fmax %.2f MHz; LCs %lld/%lld, "
                  "DSP %lld/%lld, BRAM %lld/%lld\n"
                  "time per evaluation at fmax (II = 1): %.2f ns\n",
                  p["device"].get<std::string>().c_str(), p["package"].get<std::string>().c_str(),
                  p["seed"].get<int>(), p["fmax_mhz"].get<double>(), p["lc_used"].get<long long>(),
                  p["lc_available"].get<long long>(), p["dsp_used"].get<long long>(),
                  p["dsp_available"].get<long long>(), p["ram_used"].get<long long>(),
                  p["ram_available"].get<long long>(), p["ns_per_evaluation"].get<double>());
    o << b;
  } else if (st == "skipped") {
    o << "nextpnr-ice40: not run (--no-pnr)\n";
  } else {
    o << "nextpnr-ice40 " << p["device"].get<std::string>() << ": " << (st == "timeout" ? "timed out" : "does not fit")
      << ": " << p["reason"].get<std::string>() << "\n";
  }
  if (j.contains("frame")) {
    const auto& f = j["frame"];
    std::snprintf(b, sizeof b, "frame: %dx%d x %d lights = %lld evaluations, %lld cycles",
                  f["width"].get<int>(), f["height"].get<int>(), f["lights"].get<int>(),
                  f["evaluations"].get<long long>(), f["cycles"].get<long long>());
    o << b;
    if (f.contains("seconds")) {
      std::snprintf(b, sizeof b, " = %.2f ms at fmax", f["seconds"].get<double>() * 1e3);
      o << b;
    }
    o << "\n";
  }
}

}  // namespace

void register_synth(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "synth", "emit a unit's RTL, synthesise it (Yosys, nextpnr-ice40) and compare with the cost model");
  struct Args {
    std::string scene, config, out = "synth";
    bool json = false, no_pnr = false;
    synth::SynthOptions opt;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "scene file (TOML); the built-in scene if omitted");
  add_choice(cmd, "--config", a->config, "a named configuration instead: default | narrow | minimal",
             rtl_config_names());
  add_out_dir(cmd, "--out", a->out, "RTL directory (created if missing; tool files in DIR/synth)")->capture_default_str();
  cmd->add_flag("--json", a->json, "JSON output");
  cmd->add_flag("--no-pnr", a->no_pnr, "skip nextpnr-ice40");
  add_whole(cmd, "--seed", a->opt.seed, "nextpnr seed", 0, FlagLimits::kNextpnrSeedMax);
  add_whole(cmd, "--pnr-timeout", a->opt.pnr_timeout_s, "seconds before nextpnr is stopped", 1,
            FlagLimits::kPnrTimeoutMax);
  cmd->add_option("--yosys", a->opt.yosys, "the Yosys program");
  cmd->add_option("--nextpnr", a->opt.nextpnr, "the nextpnr-ice40 program");
  cmd->callback([&ctx, a] {
    try {
      const ChosenUnit u = choose_unit(a->scene, a->config);
      write_rtl_dir(u, a->out);
      a->opt.pnr = !a->no_pnr;
      const auto r = synth::synthesise(a->out, (std::filesystem::path(a->out) / "synth").string(), a->opt);
      const auto j = report_json(u, unit_cost(u.cfg, u.materials), r, a->opt);
      if (a->json)
        ctx.out << j.dump(2) << "\n";
      else
        print_text(j, ctx.out);
    } catch (const std::exception& e) {
      ctx.err << "lobefx synth: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
