#pragma once
// What every lobefx subcommand receives: its streams and the exit code it sets.
// Streams are injected so that tests run the real command line in-process.
#include <CLI/CLI.hpp>
#include <iosfwd>

namespace lobefx::cli {

struct Context {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
  int exit_code = 0;
};

// Each subcommand lives in its own cmd_*.cpp and registers itself here.
void register_paper(CLI::App& app, Context& ctx);
void register_coef(CLI::App& app, Context& ctx);
void register_eval(CLI::App& app, Context& ctx);
void register_quant(CLI::App& app, Context& ctx);
void register_emit_rtl(CLI::App& app, Context& ctx);  // cmd_emit_rtl.cpp
void register_cosim(CLI::App& app, Context& ctx);     // cmd_cosim.cpp
void register_plan(CLI::App& app, Context& ctx);
void register_run(CLI::App& app, Context& ctx);
void register_synth(CLI::App& app, Context& ctx);   // cmd_synth.cpp
void register_equiv(CLI::App& app, Context& ctx);   // cmd_equiv.cpp
void register_merge(CLI::App& app, Context& ctx);   // cmd_merge.cpp
void register_vectors(CLI::App& app, Context& ctx); // cmd_vectors.cpp
void register_import(CLI::App& app, Context& ctx);  // cmd_import.cpp

// eval --fixed (cmd_eval_fixed.cpp): the bit-accurate unit model on CSV rows
// nx,ny,nz,hx,hy,hz,n,k from ctx.in; sets ctx.exit_code on the first bad row.
void eval_fixed(Context& ctx);

// Parse argv and run the chosen subcommand; returns the process exit code:
// 3 when a write to `out` failed (output lost) and the command did not fail
// otherwise (the reason on `err`).
int run(int argc, const char* const* argv, std::istream& in, std::ostream& out,
        std::ostream& err);

}  // namespace lobefx::cli
