// lobefx synth [SCENE] [--config NAME] [--out DIR] [--json] [--target T]:
// emit the unit's RTL into DIR and synthesise it (sim/synth).
//   --target ice40-up5k (default): Yosys coarse cells, synth_ice40,
//     nextpnr-ice40 where it fits; the cost model's figures beside Yosys's,
//     the iCE40 counts, fmax and the time per evaluation and per frame.
//   --target asic-osu018 | asic-osu035 | asic-osu050: Yosys onto the
//     standard cells, OpenSTA: area per stage and in all, the critical path,
//     fmax, the slack at --clock-mhz, each stage's worst register delay;
//     --gate-level: the mapped netlist simulated against the model (the
//     scene's frame, --vectors N or --vectors-dir DIR); --power: its
//     activity through OpenSTA's power model (gate_power.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "asic_flow.hpp"
#include "context.hpp"
#include "cost_model.hpp"
#include "flag_checks.hpp"
#include "gate_power.hpp"
#include "plan_report.hpp"
#include "rtl_emit.hpp"
#include "synth_closure.hpp"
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

ordered_json frame_json(const ChosenUnit& u, const UnitCost& cost, double clock_mhz) {
  const long long ev = static_cast<long long>(u.scene->width) * u.scene->height * u.scene->lights;
  ordered_json f{{"width", u.scene->width}, {"height", u.scene->height}, {"lights", u.scene->lights},
                 {"evaluations", ev}, {"cycles", cost.cycles_for(ev)}};
  if (clock_mhz > 0) f["seconds"] = static_cast<double>(cost.cycles_for(ev)) / (clock_mhz * 1e6);
  return f;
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
  ice["mac16_unclocked"] = r.ice40.mac16_unclocked;  // timed apart from clk by nextpnr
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
  if (u.scene) j["frame"] = frame_json(u, cost, p.status == "placed" ? p.fmax_mhz : 0);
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

ordered_json asic_json(const ChosenUnit& u, const UnitCost& cost, const synth::AsicReport& r) {
  ordered_json j;
  j["unit"] = u.name;
  j["scene"] = u.scene ? ordered_json(u.scene->file) : ordered_json(nullptr);
  j["rtl_dir"] = r.rtl_dir;
  j["work_dir"] = r.work_dir;
  const ordered_json a = synth::to_json(r);
  for (auto it = a.begin(); it != a.end(); ++it) j[it.key()] = it.value();
  // The hardware runs at the requested clock or at fmax, whichever is lower.
  if (u.scene) j["frame"] = frame_json(u, cost, r.clock_mhz ? std::min(*r.clock_mhz, r.fmax_mhz) : r.fmax_mhz);
  j["model"] = timing_json(u.timing);
  j["pipeline"] = u.pipeline ? pipeline_json(*u.pipeline, u.cfg) : ordered_json(nullptr);
  return j;
}

// The delay and area model's estimate (plan's, no synthesis) beside what the
// flow measured: the stages' delays, fmax and area, each with its error.
void print_model_beside(const ordered_json& j, std::ostream& o) {
  const auto& m = j["model"];
  if (m.is_null() || m["target"].get<std::string>() != j["target"].get<std::string>()) return;
  char b[512];
  if (!j["pipeline"].is_null()) {
    const auto& p = j["pipeline"];
    std::snprintf(b, sizeof b, "\npipelined to %.1f MHz: +%d cycles (%s)\n", p["clock_mhz"].get<double>(),
                  p["extra_cycles"].get<int>(),
                  p["met"].get<bool>() ? "the model meets it" : ("the model misses: " + p["miss"].get<std::string>()).c_str());
    o << b;
  }
  o << "\n                     model    measured   error\n";
  auto row = [&](const char* what, double est, double meas, const char* unit) {
    std::snprintf(b, sizeof b, "  %-14s %10.3f %10.3f %+6.1f %%  %s\n", what, est, meas, meas ? 100 * (est - meas) / meas : 0.0, unit);
    o << b;
  };
  for (const auto& s : j["stages"]) {
    if (s["delay_ns"].is_null()) continue;
    const std::string n = s["name"].get<std::string>();
    for (const auto& e : m["stages"])
      if (model_stage_is(e["name"].get<std::string>(), n)) row(n.c_str(), e["delay_ns"].get<double>(), s["delay_ns"].get<double>(), "ns");
  }
  row("fmax", m["fmax_mhz"].get<double>(), j["fmax_mhz"].get<double>(), "MHz");
  row("area", m["area_um2"].get<double>() * 1e-6, j["area_um2"].get<double>() * 1e-6, "mm2");
}

void print_asic(const ordered_json& j, std::ostream& o) {
  char b[1024];
  const auto& lib = synth::asic_library(j["target"].get<std::string>());
  o << "lobefx synth: " << (j["scene"].is_null() ? "config " + j["unit"].get<std::string>() : j["scene"].get<std::string>())
    << " -> " << j["rtl_dir"].get<std::string>() << " (logs in " << j["work_dir"].get<std::string>() << ")\n";
  std::snprintf(b, sizeof b,
                "%s: %s, %s\nYosys, one module per stage (ABC &nf, -D %d ps), %lld cells, %lld registers; "
                "OpenSTA pre-layout (no wire load, ideal clock)\n\n",
                lib.target.c_str(), lib.description.c_str(), j["liberty"].get<std::string>().c_str(),
                j["flow"]["abc_delay_target_ps"].get<int>(), j["cells"].get<long long>(),
                j["registers"].get<long long>());
  o << b;
  // The stage that limits the clock: the worst register delay.
  double worst = 0;
  for (const auto& s : j["stages"])
    if (!s["delay_ns"].is_null()) worst = std::max(worst, s["delay_ns"].get<double>());
  std::snprintf(b, sizeof b, "  %-10s %-20s %5s %9s %9s %12s  %s\n", "stage", "module", "regs", "delay ns", "fmax MHz",
                "area um2", "worst path into its registers");
  o << b;
  for (const auto& s : j["stages"]) {
    const bool timed = !s["delay_ns"].is_null();
    const double d = timed ? s["delay_ns"].get<double>() : 0;
    char dl[32] = "-", fm[32] = "-";
    if (timed) {
      std::snprintf(dl, sizeof dl, "%.3f", d);
      std::snprintf(fm, sizeof fm, "%.1f", 1e3 / d);
    }
    std::snprintf(b, sizeof b, "%c %-10s %-20s %5lld %9s %9s %12.0f  %s\n", timed && d == worst ? '*' : ' ',
                  s["name"].get<std::string>().c_str(), s["module"].get<std::string>().c_str(),
                  s["registers"].get<long long>(), dl, fm, s["area_um2"].get<double>(),
                  timed ? (s["from"].get<std::string>() + " -> " + s["to"].get<std::string>()).c_str() : "");
    o << b;
  }
  std::snprintf(b, sizeof b, "  %-10s %-20s %5lld %9.3f %9.1f %12.0f  (%.3f mm2)\n", "unit", "lobefx_top",
                j["registers"].get<long long>(), j["critical_path_ns"].get<double>(), j["fmax_mhz"].get<double>(),
                j["area_um2"].get<double>(), j["area_um2"].get<double>() * 1e-6);
  o << b;
  if (!j["outputs"].is_null()) {
    const auto& p = j["outputs"];
    std::snprintf(b, sizeof b, "  to the outputs: %.3f ns (%s -> %s)\n", p["delay_ns"].get<double>(),
                  p["from"].get<std::string>().c_str(), p["to"].get<std::string>().c_str());
    o << b;
  }
  const auto& c = j["critical_path"];
  std::snprintf(b, sizeof b, "\ncritical path %.3f ns: %s -> %s; fmax %.2f MHz\n", c["delay_ns"].get<double>(),
                c["from"].get<std::string>().c_str(), c["to"].get<std::string>().c_str(), j["fmax_mhz"].get<double>());
  o << b;
  if (!j["clock_mhz"].is_null()) {
    const double s = j["slack_ns"].get<double>();
    std::snprintf(b, sizeof b, "clock %.2f MHz (%.3f ns): worst slack %.3f ns (%s)\n", j["clock_mhz"].get<double>(),
                  1e3 / j["clock_mhz"].get<double>(), s, s >= 0 ? "met" : "violated");
    o << b;
  } else {
    o << "slack: no clock asked for (--clock-mhz F)\n";
  }
  const char* at = j["clock_mhz"].is_null() ? "fmax" : "the clock";
  std::snprintf(b, sizeof b, "latency %d cycles = %.1f ns at %s; %.2f ns per evaluation (one per clock)\n",
                j["latency_cycles"].get<int>(), j["latency_ns"].get<double>(), at, j["ns_per_evaluation"].get<double>());
  o << b;
  if (j.contains("frame")) {
    const auto& f = j["frame"];
    std::snprintf(b, sizeof b, "frame: %dx%d x %d lights = %lld evaluations, %lld cycles = %.2f ms at %s\n",
                  f["width"].get<int>(), f["height"].get<int>(), f["lights"].get<int>(),
                  f["evaluations"].get<long long>(), f["cycles"].get<long long>(), f["seconds"].get<double>() * 1e3, at);
    o << b;
  }
  std::snprintf(b, sizeof b, "yosys %.1f s, sta %.1f s (wall)\n", j["flow"]["yosys_seconds"].get<double>(),
                j["flow"]["sta_seconds"].get<double>());
  o << b;
  print_model_beside(j, o);
}

}  // namespace

void register_synth(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "synth",
      "emit a unit's RTL and synthesise it: Yosys and nextpnr-ice40 beside the cost model (ice40-up5k), or "
      "Yosys and OpenSTA on standard cells (asic-osu018 ...)");
  struct Args {
    std::string scene, config, out = "synth", target;  // target "": the scene's, else ice40-up5k
    bool json = false, no_pnr = false, no_closure = false;
    double clock_mhz = 0;
    synth::SynthOptions opt;
    synth::AsicOptions asic;
    GatePowerArgs gate;
  };
  auto a = std::make_shared<Args>();
  std::vector<std::string> targets = {"ice40-up5k"};
  for (const auto& l : synth::asic_libraries()) targets.push_back(l.target);
  add_path(cmd, "scene", a->scene, "scene file (TOML); the built-in scene if omitted",
           "a scene file (TOML); leave the argument out for the built-in scene");
  add_choice(cmd, "--config", a->config, "a named configuration instead: default | narrow | minimal",
             rtl_config_names());
  add_out_dir(cmd, "--out", a->out, "RTL directory (created if missing; tool files in DIR/synth)")->capture_default_str();
  cmd->add_flag("--json", a->json, "JSON output");
  add_choice(cmd, "--target", a->target,
             "ice40-up5k: Yosys, nextpnr-ice40 on an iCE40UP5K; asic-osu018 | asic-osu035 | asic-osu050: "
             "Yosys onto that standard-cell library, OpenSTA (default: the scene's [unit] target, else ice40-up5k)",
             targets);
  add_real(cmd, "--clock-mhz", a->clock_mhz,
           "pipeline the unit to this clock with the target's delay model; asic targets: close timing at it "
           "(re-cut a stage that misses with its measured delay, until met or no cut is left) and report the "
           "worst slack (default: the scene's clock_mhz, else none: the natural depth, fmax only)",
           SceneLimits::kClockMhzMin, SceneLimits::kClockMhzMax);
  cmd->add_flag("--no-pnr", a->no_pnr, "ice40-up5k: skip nextpnr-ice40");
  cmd->add_flag("--no-closure", a->no_closure,
                "asic targets: map the delay model's plan for the clock once, without re-cutting a stage that misses");
  add_whole(cmd, "--seed", a->opt.seed, "ice40-up5k: nextpnr seed", 0, FlagLimits::kNextpnrSeedMax);
  add_whole(cmd, "--pnr-timeout", a->opt.pnr_timeout_s, "ice40-up5k: seconds before nextpnr is stopped", 1,
            FlagLimits::kPnrTimeoutMax);
  add_path(cmd, "--yosys", a->opt.yosys, "the Yosys program", "a program");
  add_path(cmd, "--nextpnr", a->opt.nextpnr, "ice40-up5k: the nextpnr-ice40 program", "a program");
  add_path(cmd, "--sta", a->asic.sta, "asic targets: the OpenSTA program", "a program")->capture_default_str();
  add_path(cmd, "--liberty", a->asic.liberty, "asic targets: a liberty file instead of the target's",
           "a liberty file (leave the flag out for the target's)");
  add_gate_power_flags(cmd, a->gate);
  cmd->callback([&ctx, a, cmd] {
    try {
      // The flag's target, else the scene's [unit] target, else the iCE40 flow.
      if (a->target.empty()) {
        a->target = "ice40-up5k";
        if (a->config.empty() && !a->scene.empty()) {
          const Scene s = load_scene(a->scene);
          if (s.target_given) a->target = s.target;
        }
      }
      const bool asic = synth::is_asic_target(a->target);
      // A flag of the other flow would be silently ignored: refuse it.
      for (const char* f : asic ? std::vector<const char*>{"--no-pnr", "--seed", "--pnr-timeout", "--nextpnr"}
                                : std::vector<const char*>{"--sta", "--liberty", "--no-closure", "--gate-level",
                                                           "--power", "--vectors",
                                                           "--vectors-seed", "--vectors-dir", "--frame-sample",
                                                           "--gate-sim", "--iverilog", "--verilator"})
        if (cmd->count(f) > 0)
          throw std::invalid_argument(std::string(f) + " does not apply to --target " + a->target +
                                      (asic ? " (it is for ice40-up5k)" : " (it is for the asic-* targets)"));
      ChosenUnit u = choose_unit(a->scene, a->config, {a->clock_mhz, a->target});
      if (asic) check_gate_power_flags(cmd, a->gate, u.scene.has_value());
      const Scene* scene = u.scene ? &*u.scene : nullptr;
      // The slack at the clock the unit was pipelined to (the flag's or the scene's).
      const double clock = a->clock_mhz > 0 ? a->clock_mhz : (u.pipeline ? u.pipeline->clock_mhz : 0);
      if (asic) {
        a->asic.yosys = a->opt.yosys;
        synth::check_asic_tools(a->target, a->asic);  // before any file is written
        // The gate-level run's programs and stimulus, before the long synthesis.
        std::optional<UnitModel> model;
        std::optional<Stimulus> stimulus;
        if (a->gate.enabled()) {
          check_gate_power_tools(a->gate, a->asic,
                                 a->asic.liberty.empty() ? synth::asic_library(a->target).liberty : a->asic.liberty);
          model.emplace(u.cfg);
          stimulus = choose_stimulus(*model, scene, a->gate);
        }
        ClosedSynth closed = synthesise_closed(std::move(u), a->out,
                                               (std::filesystem::path(a->out) / "synth" / a->target).string(),
                                               a->target, clock, a->asic, !a->no_closure);
        u = std::move(closed.unit);
        if (model) model.emplace(u.cfg);  // the pipeline closure chose
        const auto& r = closed.report;
        const UnitCost cost = unit_cost(u.cfg, u.materials);
        auto j = asic_json(u, cost, r);
        if (closed.closure) {
          j["closure"] = closure_json(*closed.closure);
          j["closure_met"] = closed.closure->met;
          j["closure_limit"] = closed.closure->met ? ordered_json(nullptr) : ordered_json(closed.closure->limit);
        }
        std::optional<GatePower> g;
        if (a->gate.enabled()) {
          // The hardware runs at the requested clock or at fmax, whichever is lower.
          const double at = clock > 0 ? std::min(clock, r.fmax_mhz) : r.fmax_mhz;
          g = run_gate_power(*model, scene, *stimulus, cost.initiation_interval, r, a->gate, at, a->asic);
          j["gate_level"] = g->gate_json();
          j["power"] = g->power_json();
        }
        if (a->json) {
          ctx.out << j.dump(2) << "\n";
        } else {
          print_asic(j, ctx.out);
          if (closed.closure) print_closure(*closed.closure, clock, ctx.out);
        }
        if (closed.closure && !closed.closure->met)
          ctx.err << "lobefx synth: the clock is not met: " << closed.closure->limit << "\n";
        if (g) {
          if (!a->json) print_gate_power(*g, ctx.out);
          if (!g->gate.ok()) {
            ctx.err << "lobefx synth: the gate-level netlist differs from the model: " << g->gate.mismatches
                    << " mismatches, " << g->gate.missing << " results missing (log " << g->gate.log << ")\n";
            if (g->gate.first) ctx.err << g->gate.first->report();
            ctx.exit_code = 1;
          }
        }
        return;
      }
      write_rtl_dir(u, a->out);
      a->opt.pnr = !a->no_pnr;
      a->opt.freq_mhz = clock;  // nextpnr's placement target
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
