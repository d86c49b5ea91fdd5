#include <exception>
#include <ostream>
#include <string>
#include <utility>

#include "context.hpp"
#include "domain.hpp"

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
  register_merge(app, ctx);
  register_vectors(app, ctx);
  register_import(app, ctx);
  std::string names;
  bool known = false;
  const std::string first = argc > 1 ? argv[1] : "";
  for (const CLI::App* sub : std::as_const(app).get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == first;
  }
  try {
    // CLI11 answers a missing or unknown subcommand with "A subcommand is
    // required"; name the word it did not know and list the subcommands.
    if (first.empty() || first[0] != '-') {
      if (argc < 2) throw CLI::ParseError("lobefx: give a subcommand: " + names, CLI::ExitCodes::RequiredError);
      if (!known)
        throw CLI::ParseError("lobefx: unknown subcommand '" + echo(first) + "'; the subcommands: " + names,
                              CLI::ExitCodes::ExtrasError);
    }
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
