// lobefx eval: the double reference on CSV rows n,k,x from standard input.
#include <memory>
#include <ostream>

#include "context.hpp"
#include "csv_input.hpp"
#include "domain.hpp"
#include "models.hpp"
#include "normalisation.hpp"

namespace lobefx::cli {
namespace {

void eval_double(Context& ctx) {
  CsvInput csv(ctx.in, {"n", "k", "x"});
  ctx.out << "n,k,x,blinn,schlick,far,fmod,coef,fmod_norm\n";
  for_each_row(csv, [&] {
    const double n = csv.number(0), k = csv.number(1), x = csv.number(2);
    check_n(n);
    check_k(k, n);
    check_x(x);
    const int ki = static_cast<int>(k);
    const double fmod = f_mod(x, n, ki), c = coef(n, ki);
    const double t = std::cos(x);
    ctx.out << format_double(n) << ',' << ki << ',' << format_double(x) << ','
            << format_double(blinn(x, n)) << ',' << format_double(schlick(t, n)) << ','
            << format_double(f_ar(x, n, ki)) << ',' << format_double(fmod) << ','
            << format_double(c) << ',' << format_double(c * fmod) << '\n';
  });
}

}  // namespace

void register_eval(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("eval", "Evaluate the models on CSV rows from standard input");
  cmd->footer(
      "Double mode: header n,k,x (x in radians); writes "
      "n,k,x,blinn,schlick,far,fmod,coef,fmod_norm.\n"
      "The first bad row stops the run with an error naming it; rows before it are kept.");
  auto fixed = std::make_shared<bool>(false);
  cmd->add_flag("--fixed", *fixed,
                "Bit-accurate fixed-point unit (default configuration): header "
                "nx,ny,nz,hx,hy,hz,n,k; writes nx,ny,nz,hx,hy,hz,n,k,x,fmod_exact,fixed,fixed_raw");
  cmd->callback([&ctx, fixed] {
    if (*fixed) return eval_fixed(ctx);
    try {
      eval_double(ctx);
    } catch (const RowError& e) {
      ctx.out.flush();
      ctx.err << "lobefx eval: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace lobefx::cli
