// lobefx plan [SCENE]: the unit built for a scene, what it left out and what it costs.
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "flag_checks.hpp"
#include "hardware_front.hpp"
#include "plan_report.hpp"
#include "plan.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {
namespace {

void print_text(const nlohmann::ordered_json& j, std::ostream& o) {
  char b[256];
  const KindRow& kind = kind_row(parse_lobe(j.value("lobe", std::string(name(Lobe::fmod)))));
  o << "Plan for " << j["scene"].get<std::string>() << "  (lobe " << kind.name << ": " << kind.summary << ")\n";
  if (!j["scene_defaults"].empty()) {
    o << "  defaults taken for what the scene leaves out:";
    const char* sep = " ";
    for (const auto& d : j["scene_defaults"]) o << sep << d.get<std::string>(), sep = ", ";
    o << "\n";
  }
  o << "\nMaterials\n";
  o << "  name              n    k      F(a) delta   datapath ulp  arith ulp  e2e ulp   bound: datapath  e2e\n";
  for (const auto& m : j["materials"]) {
    char n[32];  // a per-pixel n as its range
    if (m["per_pixel"].get<bool>())
      std::snprintf(n, sizeof n, "%g-%g", m["n_lo"].get<double>(), m["n"].get<double>());
    else
      std::snprintf(n, sizeof n, "%g", m["n"].get<double>());
    std::snprintf(b, sizeof b, "  %-12s %8s %4d%-5s %11.4f %13.3f %10.3f %8.3f",
                  m["name"].get<std::string>().c_str(), n, m["k"].get<int>(),
                  m["k_auto"].get<bool>() ? " auto" : "", m["model_max_delta"].get<double>(),
                  m["datapath_max_ulp"].get<double>(), m["arith_max_ulp"].get<double>(), m["e2e_max_ulp"].get<double>());
    o << b;
    if (m.contains("datapath_max_ulp_bound")) {
      std::snprintf(b, sizeof b, " %17.3f %8.3f", m["datapath_max_ulp_bound"].get<double>(),
                    m["e2e_max_ulp_bound"].get<double>());
      o << b;
    } else if (m.contains("bound_not_computed")) {
      o << "       (no bound: " << m["bound_not_computed"].get<std::string>() << ")";
    }
    o << "\n";
  }
  if (kind.datapath.cos_power)
    o << "\n(lobe = " << kind.name << ": the unit computes cos^n itself; its datapath error is against cos^n, its F(a) delta 0)\n";
  else
    o << "\nLobe against Blinn (max |F(a) - cos^n| over the whole lobe, lobe units)\n";
  if (!kind.datapath.cos_power) o << "  name          scale a  chosen by   at a        at a = 0.95\n";
  for (const auto& m : j["materials"]) {
    if (kind.datapath.cos_power) break;
    std::snprintf(b, sizeof b, "  %-12s %8.4f  %-10s %9.4g  %11.4g\n", m["name"].get<std::string>().c_str(),
                  m["scale"].get<double>(), m["scale_fit"].get<std::string>().c_str(),
                  m["max_err_blinn"].get<double>(), m["max_err_blinn_paper"].get<double>());
    o << b;
  }
  o << "\nStages\n";
  for (const auto& s : j["stages"])
    o << "  " << (s["kept"].get<bool>() ? "kept      " : "left out  ") << s["stage"].get<std::string>()
      << ": " << s["why"].get<std::string>() << "\n";
  std::snprintf(b, sizeof b,
                "\nK_MAX = %d, largest q reached = %.6g (of 4): R table cut to q < 2^%d "
                "(%d intervals), input_bits = %d, output_bits = %d, guard bits = %d\n",
                j["k_max"].get<int>(), j["q_max"].get<double>(), 1 - j["r_range_bits"].get<int>(),
                1 << j["r_addr_bits"].get<int>(), j["input_bits"].get<int>(),
                j["output_bits"].get<int>(), j["guard_bits"].get<int>());
  o << b << "\nCost                 this plan   default unit\n";
  const auto &c = j["cost"], &d = j["default_unit_cost"];
  std::snprintf(b, sizeof b,
                "  multipliers        %9d   %12d\n  table bits         %9lld   %12lld\n"
                "  latency (cycles)   %9d   %12d\n",
                c["multipliers"].get<int>(), d["multipliers"].get<int>(),
                c["table_bits"].get<long long>(), d["table_bits"].get<long long>(),
                c["latency_cycles"].get<int>(), d["latency_cycles"].get<int>());
  o << b << "  multipliers by width (this plan):";
  for (const auto& [w, n] : c["multipliers_by_width"].items()) o << " " << n.get<int>() << "@" << w;
  o << "\n";
  const auto& t = j["timing"];
  std::snprintf(b, sizeof b, "\nTiming and area on %s (estimated by the delay and area model, no synthesis)\n",
                t["target"].get<std::string>().c_str());
  o << b;
  if (!j["pipeline"].is_null()) {
    const auto& p = j["pipeline"];
    std::snprintf(b, sizeof b, "  pipelined to %.1f MHz (%.3f ns): %s, +%d cycles\n", p["clock_mhz"].get<double>(),
                  1e3 / p["clock_mhz"].get<double>(), p["met"].get<bool>() ? "met" : "missed",
                  p["extra_cycles"].get<int>());
    o << b;
    if (!p["met"].get<bool>()) o << "  misses: " << p["miss"].get<std::string>() << "\n";
  }
  o << "  stage    delay ns  pieces\n";
  for (const auto& s : t["stages"]) {
    std::snprintf(b, sizeof b, "  %-7s %9.3f  %zu\n", s["name"].get<std::string>().c_str(), s["delay_ns"].get<double>(),
                  s["pieces"].size());
    o << b;
  }
  std::snprintf(b, sizeof b, "  ready chain %d registers: %.3f ns\n  critical %s %.3f ns: fmax %.1f MHz\n",
                t["ready_chain"]["registers"].get<int>(), t["ready_chain"]["delay_ns"].get<double>(),
                t["critical"].get<std::string>().c_str(), t["critical_path_ns"].get<double>(),
                t["fmax_mhz"].get<double>());
  o << b;
  if (const auto& f = t["ice40"]; !f.is_null())
    std::snprintf(b, sizeof b, "  area %.0f LUT4 (estimated), %lld SB_MAC16, %lld flip-flops: %.2f of an iCE40UP5K\n",
                  f["lut4"].get<double>(), f["mac16"].get<long long>(), f["dff"].get<long long>(),
                  f["up5k_share"].get<double>());
  else
    std::snprintf(b, sizeof b, "  area %.0f um2 (%.3f mm2): multipliers %.0f, tables %.0f, registers %.0f, adders %.0f\n",
                  t["area_um2"].get<double>(), t["area_um2"].get<double>() * 1e-6,
                  t["area_by_kind_um2"]["multipliers"].get<double>(), t["area_by_kind_um2"]["tables"].get<double>(),
                  t["area_by_kind_um2"]["registers"].get<double>(), t["area_by_kind_um2"]["adders"].get<double>());
  o << b;
  std::snprintf(b, sizeof b, "  latency %d cycles\n", t["latency_cycles"].get<int>());
  o << b;
  o << "\nConfiguration\n" << j["config"].get<std::string>();
}

}  // namespace

void register_plan(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("plan", "Derive the unit for a scene: stages, widths, cost");
  struct Args {
    std::string scene;
    bool json = false;
    std::size_t samples = 2000;
    PipelineRequest pipe;
  };
  auto args = std::make_shared<Args>();
  add_path(cmd, "scene", args->scene, "scene file (TOML); the built-in scene if omitted",
           "a scene file (TOML); leave the argument out for the built-in scene");
  add_whole(cmd, "--samples", args->samples, "samples per material in the width search",
            FlagLimits::kPlanSamplesMin, FlagLimits::kPlanSamplesMax);
  cmd->add_flag("--json", args->json, "JSON output");
  add_pipeline_flags(cmd, args->pipe);
  cmd->callback([&ctx, args] {
    try {
      Scene s = args->scene.empty() ? default_scene() : load_scene(args->scene);
      apply_pipeline_flags(s, args->pipe);
      PlanOptions po{args->samples, 1};
      po.bounds = true;
      const Plan p = derive_plan(s, po);
      for (const auto& w : p.warnings) ctx.err << "lobefx plan: warning: " << s.file << ": " << w.text() << "\n";
      auto j = plan_json(p);
      j["scene_defaults"] = s.defaults;
      const Recommendation rec = recommend(p);
      j["recommendation"] = recommendation_json(rec);
      if (args->json) {
        ctx.out << j.dump(2) << "\n";
      } else {
        print_text(j, ctx.out);
        ctx.out << "\n" << recommendation_text(rec);
      }
    } catch (const std::exception& e) {  // a bad or unplannable scene
      ctx.err << "lobefx plan: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
