#include <exception>
#include <ostream>

#include "context.hpp"

namespace lobefx::cli {

int run(int argc, const char* const* argv, std::istream& in, std::ostream& out,
        std::ostream& err) {
  Context ctx{in, out, err};
  CLI::App app{"lobefx: reference, fixed-point model and RTL of an angle-based specular unit"};
  app.require_subcommand(1);
  register_paper(app, ctx);
  register_coef(app, ctx);
  register_eval(app, ctx);
  register_quant(app, ctx);
  register_emit_rtl(app, ctx);
  register_cosim(app, ctx);
  register_plan(app, ctx);
  register_run(app, ctx);
  register_synth(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 writes help to out and errors to err; keep its exit codes.
    return app.exit(e, out, err);
  } catch (const std::exception& e) {
    err << "lobefx: error: " << e.what() << "\n";
    return 1;
  }
  return ctx.exit_code;
}

}  // namespace lobefx::cli
