// lobefx equiv [SCENE] [--config NAME] --clock-mhz F [--out DIR] [--json]:
// the unit pipelined to F MHz proven equivalent to its natural depth with
// Yosys (sim/synth/equiv.hpp). Exit 0 when proven, 1 when not (or on an error).
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "context.hpp"
#include "equiv.hpp"
#include "flag_checks.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {

void register_equiv(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "equiv", "prove a unit pipelined to a clock equivalent to its natural depth (Yosys: a base case from reset "
               "and equiv_induct), outputs always taken");
  struct Args {
    std::string scene, config, out = "equiv";
    bool json = false;
    PipelineRequest pipe;
    synth::EquivOptions opt;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "scene file (TOML); the built-in scene if omitted");
  add_choice(cmd, "--config", a->config, "a named configuration instead: default | narrow | minimal",
             rtl_config_names());
  add_pipeline_flags(cmd, a->pipe);
  add_out_dir(cmd, "--out", a->out, "directory of the two RTL folders (natural/, pipelined/) and the proof")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "JSON output");
  cmd->add_option("--yosys", a->opt.yosys, "the Yosys program")->capture_default_str();
  add_whole(cmd, "--timeout", a->opt.timeout_s, "seconds before Yosys is stopped", 1, 86400)->capture_default_str();
  cmd->footer(
      "The pipelined unit's outputs are compared with the natural depth's delayed by the cycles the cuts add, "
      "with out_ready held high: the data path and the valid bits; the stall handshake is cosim's.");
  cmd->callback([&ctx, a] {
    try {
      ChosenUnit u = choose_unit(a->scene, a->config, a->pipe);
      if (!u.pipeline || u.cfg.pipeline.natural())
        throw std::invalid_argument("the unit is at its natural depth (no --clock-mhz, or one it meets uncut): "
                                    "nothing to compare");
      ChosenUnit natural = u;
      natural.cfg.pipeline = {};
      const std::filesystem::path out(a->out);
      write_rtl_dir(natural, (out / "natural").string());
      write_rtl_dir(u, (out / "pipelined").string());
      const synth::EquivResult r =
          synth::prove_equivalent((out / "natural").string(), (out / "pipelined").string(), a->out, a->opt);
      if (a->json) {
        nlohmann::ordered_json j{{"unit", u.name},
                                 {"scene", u.scene ? nlohmann::ordered_json(u.scene->file) : nlohmann::ordered_json(nullptr)},
                                 {"clock_mhz", u.pipeline->clock_mhz},
                                 {"natural_latency", r.natural_latency},
                                 {"pipelined_latency", r.pipelined_latency},
                                 {"depth", r.depth},
                                 {"equivalent", r.equivalent},
                                 {"base_holds", r.base_holds},
                                 {"equiv_cells", r.equiv_cells},
                                 {"proven", r.proven},
                                 {"unproven", r.unproven},
                                 {"script", r.script},
                                 {"log", r.log},
                                 {"seconds", r.seconds}};
        ctx.out << j.dump(2) << "\n";
      } else {
        ctx.out << "lobefx equiv: " << (u.scene ? u.scene->file : "config " + u.name) << " at "
                << u.pipeline->clock_mhz << " MHz: latency " << r.pipelined_latency << " against "
                << r.natural_latency << " at the natural depth\n"
                << "  base (" << r.depth << " cycles from reset): " << (r.base_holds ? "holds" : "FAILS") << "\n"
                << "  step (equiv_induct -seq " << r.depth << "): " << r.proven << " of " << r.equiv_cells
                << " output bits proven\n";
        for (const auto& s : r.unproven) ctx.out << "  unproven: " << s << "\n";
        ctx.out << (r.equivalent ? "equivalent" : "NOT equivalent") << " (script " << r.script << ", log " << r.log
                << ")\n";
      }
      if (!r.equivalent) ctx.exit_code = 1;
    } catch (const std::exception& e) {
      ctx.err << "lobefx equiv: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
