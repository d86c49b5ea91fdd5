// lobefx emit-rtl: write the generated SystemVerilog package and the $readmemh
// tables of a named configuration (core/rtl_emit.hpp) for hdl/.
#include <memory>
#include <ostream>
#include <string>

#include "context.hpp"
#include "rtl_emit.hpp"

namespace lobefx::cli {

void register_emit_rtl(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("emit-rtl", "write lobefx_cfg_pkg.sv and the .memh tables of a configuration");
  auto config = std::make_shared<std::string>("default");
  auto out = std::make_shared<std::string>();
  cmd->add_option("--config", *config, "configuration: default | narrow | minimal")
      ->capture_default_str();
  cmd->add_option("--out", *out, "output directory (created if missing)")->required();
  cmd->callback([&ctx, config, out] {
    const UnitModel model(rtl_config(*config));
    const RtlFiles f = emit_rtl(model, *config, *out);
    ctx.out << f.package << "\n" << f.r_memh << "\n" << f.c_memh << "\n" << f.mat_memh << "\n";
  });
}

}  // namespace lobefx::cli
