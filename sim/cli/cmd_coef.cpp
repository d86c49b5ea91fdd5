// lobefx coef: Int(n,k), the exact normalising coefficient, each fit and its Delta.
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>

#include "context.hpp"
#include "domain.hpp"
#include "flag_checks.hpp"
#include "normalisation.hpp"

namespace lobefx::cli {
namespace {

// Every figure is finite for every (n, k) the checks let through; should one
// not be, it is an error rather than an "inf" or a JSON null in its place.
void check_finite(const nlohmann::ordered_json& j, const std::string& path) {
  if (j.is_structured()) {
    for (const auto& [key, v] : j.items()) check_finite(v, path.empty() ? key : path + "." + key);
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    throw std::runtime_error(path + " is not a finite number at this n and k");
  }
}

}  // namespace

void register_coef(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("coef", "Normalising coefficient of F_mod for one (n, k)");
  struct Args {
    double n = 0;
    int k = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  add_real(cmd, "--n", args->n, "shininess n (finite, >= 1)", 1,
           std::numeric_limits<double>::max())
      ->required();
  add_whole(cmd, "--k", args->k, "power k (whole, 1 <= k < n)", 1, static_cast<int>(kKMax))
      ->required();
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
    const int k = args->k;
    const double integral = lobe_integral(n, k), exact = coef(n, k);
    nlohmann::ordered_json j{{"n", n}, {"k", k}, {"int", integral}, {"coef", exact}};
    for (CoefFit fit : {CoefFit::published, CoefFit::unrounded})
      j["fits"][std::string(name(fit))] = {{"coef", coef_fit(fit, n, k)},
                                           {"delta", fit_delta(fit, n, k)}};
    j["peers"] = {{"phong", coef_phong(n)},
                  {"blinn_phong_exact", coef_blinn_phong_exact(n)},
                  {"blinn_phong_approx", coef_blinn_phong_approx(n)}};
    try {
      check_finite(j, "");
    } catch (const std::exception& e) {
      ctx.err << "lobefx coef: " << e.what() << "\n";
      ctx.exit_code = 1;
      return;
    }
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
