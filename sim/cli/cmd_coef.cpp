// lobefx coef: Int(n,k), the exact normalising coefficient, each fit and its Delta.
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "domain.hpp"
#include "normalisation.hpp"

namespace lobefx::cli {

void register_coef(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("coef", "Normalising coefficient of F_mod for one (n, k)");
  struct Args {
    double n = 0, k = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--n", args->n, "shininess n (finite, >= 1)")->required();
  cmd->add_option("--k", args->k, "power k (whole, 1 <= k < n)")->required();
  cmd->add_flag("--json", args->json, "JSON output");
  cmd->callback([&ctx, args] {
    const double n = args->n;
    try {
      check_n(n);
      check_k(args->k, n);
    } catch (const DomainError& e) {
      ctx.err << "lobefx coef: " << e.what() << "\n";
      ctx.exit_code = 1;
      return;
    }
    const int k = static_cast<int>(args->k);
    const double integral = lobe_integral(n, k), exact = coef(n, k);
    nlohmann::ordered_json j{{"n", n}, {"k", k}, {"int", integral}, {"coef", exact}};
    for (CoefFit fit : {CoefFit::published, CoefFit::unrounded})
      j["fits"][std::string(name(fit))] = {{"coef", coef_fit(fit, n, k)},
                                           {"delta", fit_delta(fit, n, k)}};
    j["peers"] = {{"phong", coef_phong(n)},
                  {"blinn_phong_exact", coef_blinn_phong_exact(n)},
                  {"blinn_phong_approx", coef_blinn_phong_approx(n)}};
    if (args->json) {
      ctx.out << j.dump(2) << "\n";
      return;
    }
    auto& o = ctx.out;
    o << std::setprecision(10);
    o << "n = " << n << ", k = " << k << "\n"
      << "Int(n,k)          = " << integral << "\n"
      << "coef (exact)      = " << exact << "   (1 / (2 pi Int))\n";
    for (CoefFit fit : {CoefFit::published, CoefFit::unrounded})
      o << "coef " << std::left << std::setw(12) << name(fit) << " = " << coef_fit(fit, n, k)
        << "   Delta = |coef_fit 2 pi Int - 1| = " << fit_delta(fit, n, k) << "\n";
    o << "peers (not normalising F_mod): Phong (n+2)/2pi = " << coef_phong(n)
      << ", Blinn-Phong exact = " << coef_blinn_phong_exact(n)
      << ", (n+8)/8pi = " << coef_blinn_phong_approx(n) << "\n";
  });
}

}  // namespace lobefx::cli
