#include <exception>
#include <ostream>
#include <string>
#include <utility>

#include "context.hpp"
#include "domain.hpp"
#include "output_file.hpp"
#include "version.hpp"

namespace lobefx::cli {
namespace {

// Output lost is a failure: a write to standard output that failed (a full
// disk, a closed descriptor) is exit 3 with the reason, unless the command
// already failed for a reason of its own.
int checked_exit(int code, std::ostream& out, std::ostream& err, const std::string& who) {
  std::string why;
  if (auto* f = dynamic_cast<OutputFile*>(&out)) {
    why = f->flush_error();
  } else {
    out.flush();
    if (!out) why = "the stream failed";
  }
  if (why.empty()) return code;
  err << who << ": cannot write standard output: " << why << "\n";
  return code == 0 ? 3 : code;
}

int run_parsed(int argc, const char* const* argv, std::istream& in, std::ostream& out, std::ostream& err) {
  Context ctx{in, out, err};
  CLI::App app{"lobefx: reference, fixed-point model and RTL of an angle-based specular unit"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return version_text(); },
                       "this build's version and git revision, and the versions of the tools found");
  register_paper(app, ctx);
  register_coef(app, ctx);
  register_eval(app, ctx);
  register_quant(app, ctx);
  register_emit_rtl(app, ctx);
  register_cosim(app, ctx);
  register_plan(app, ctx);
  register_run(app, ctx);
  register_synth(app, ctx);
  register_equiv(app, ctx);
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

}  // namespace

int run(int argc, const char* const* argv, std::istream& in, std::ostream& out, std::ostream& err) {
  const int code = run_parsed(argc, argv, in, out, err);
  const std::string first = argc > 1 ? argv[1] : "";
  const bool word =
      !first.empty() && first[0] != '-' && first.find_first_not_of("abcdefghijklmnopqrstuvwxyz-") == std::string::npos;
  return checked_exit(code, out, err, word ? "lobefx " + first : "lobefx");
}

}  // namespace lobefx::cli
