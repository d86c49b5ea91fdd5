// lobefx-emit: the build-time generator of the RTL's package and tables
// (core/rtl_emit.hpp). CMake runs it before Verilator; `lobefx emit-rtl` is
// the same generator on the user's command line.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "rtl_emit.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lobefx-emit: write lobefx_cfg_pkg.sv and the .memh tables of a configuration"};
  std::string config = "default", out;
  app.add_option("--config", config, "default | narrow | minimal");
  app.add_option("--out", out, "output directory")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const lobefx::UnitModel model(lobefx::rtl_config(config));
    const auto f = lobefx::emit_rtl(model, config, out);
    std::cout << f.package << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lobefx-emit: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
