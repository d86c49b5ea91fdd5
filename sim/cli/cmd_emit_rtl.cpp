// lobefx emit-rtl [SCENE] [--config NAME] --out DIR: write the RTL (hdl/*.sv),
// the generated SystemVerilog package and the $readmemh tables
// (core/rtl/rtl_emit.hpp) of the unit planned for a scene (the built-in scene when
// none is given), or of a named configuration, for a user's own flow.
#include <memory>
#include <ostream>
#include <string>

#include "context.hpp"
#include "flag_checks.hpp"
#include "rtl_emit.hpp"
#include "unit_rtl.hpp"

namespace lobefx::cli {

void register_emit_rtl(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "emit-rtl", "write the RTL, lobefx_cfg_pkg.sv and the .memh tables of a scene's unit");
  auto scene = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  add_path(cmd, "scene", *scene, "scene file (TOML); the built-in scene if omitted",
           "a scene file (TOML); leave the argument out for the built-in scene");
  add_choice(cmd, "--config", *config, "a named configuration instead: default | narrow | minimal",
             rtl_config_names());
  add_out_dir(cmd, "--out", *out, "output directory (created if missing)")->required();
  auto pipe = std::make_shared<PipelineRequest>();
  add_pipeline_flags(cmd, *pipe);
  cmd->callback([&ctx, scene, config, out, pipe] {
    try {
      const RtlFiles f = write_rtl_dir(choose_unit(*scene, *config, *pipe), *out);
      ctx.out << f.package << "\n" << f.r_memh << "\n" << f.c_memh << "\n" << f.mat_memh << "\n";
    } catch (const std::exception& e) {
      ctx.err << "lobefx emit-rtl: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
