// lobefx paper: the whole reproduction of the paper, side by side with it.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "context.hpp"
#include "paper.hpp"

namespace lobefx::cli {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct Range {
  const char* name;
  int k_hi;
};
constexpr Range kFitRanges[] = {{"k1-999", 999}, {"k1-5", 5}};
constexpr CoefFit kFits[] = {CoefFit::published, CoefFit::unrounded};
constexpr double kClaimedDelta = 2e-2;  // the paper's claim for its fit

nlohmann::ordered_json reproduce(std::ostream& progress) {
  nlohmann::ordered_json j;

  progress << "lobefx paper: searching a (ErrorWithBlinn) ...\n";
  const paper::ASearch s6 = paper::search_a(6, 1000), s2 = paper::search_a(2, 1000);
  auto& as = j["a_search"];
  as["best_a"] = s6.best_a;
  as["best_sum"] = s6.best_sum;
  as["n_range"] = {6, 1000};
  for (const auto& p : s6.points) as["points"].push_back({{"a", p.a}, {"sum", p.sum}});
  as["best_a_n2_1000"] = s2.best_a;

  for (const auto& p : paper::fig6()) {
    const double c = coef(p.n, p.k);
    j["coef_table"].push_back({{"n", p.n},
                               {"k", p.k},
                               {"published", p.coef},
                               {"computed", c},
                               {"match", std::round(c * 1000) / 1000 == p.coef}});
  }

  progress << "lobefx paper: fitted forms over k in [1, 999], n in [k+1, 1000] ...\n";
  for (const auto& r : kFitRanges)
    for (const MaxFitDelta& m : max_fit_delta(kFits, 1, r.k_hi, 1000))
      j["fits"].push_back({{"name", name(m.fit)},
                           {"range", r.name},
                           {"max_delta", m.delta},
                           {"n", m.n},
                           {"k", m.k},
                           {"claim_holds", m.delta <= kClaimedDelta}});

  progress << "lobefx paper: epicenter delta over n in [6, 1000] ...\n";
  for (const auto& [model, a] : {std::pair{"F_ar", kArA}, std::pair{"F_mod", kModA}})
    for (int k = 1; k <= 5; ++k) {
      const auto m = paper::max_epicenter_delta_over_n(a, k, 6, 1000);
      j["epicenter"].push_back(
          {{"model", model}, {"k", k}, {"max_delta_pct", 100 * m.delta}, {"n", m.n}, {"x", m.x}});
    }

  // The paper reports a variant with 0.8 % at k = 3 without its a: the a
  // that minimises the worst epicenter delta, per k, answers which.
  progress << "lobefx paper: best a per k for the epicenter delta ...\n";
  for (const paper::BestA& b : paper::best_a_per_k(5, 6, 1000))
    j["best_a_per_k"].push_back(
        {{"k", b.k}, {"a", b.a}, {"max_delta_pct", 100 * b.at.delta}, {"n", b.at.n}, {"x", b.at.x}});
  return j;
}

void print_text(const nlohmann::ordered_json& j, std::ostream& o) {
  const auto& as = j["a_search"];
  const double best = as["best_a"];
  o << "Choice of a (ErrorWithBlinn over n in [6, 1000], k in 1..5; paper: 0.95)\n";
  for (const auto& p : as["points"])
    if (std::abs(p["a"].get<double>() - best) < 0.11)
      o << "  a = " << fmt("%.2f", p["a"]) << "   sum = " << fmt("%.1f", p["sum"])
        << (p["a"] == as["best_a"] ? "   <- best" : "") << "\n";
  o << "  best a over n in [2, 1000]: " << fmt("%.2f", as["best_a_n2_1000"]) << "\n\n";

  o << "Normalising coefficient coef(n,k) = 1/(2 pi Int) (paper's Fig. 6)\n"
    << "     n    k  published   computed  match\n";
  for (const auto& r : j["coef_table"])
    o << fmt("%6.0f", r["n"]) << fmt("%5.0f", r["k"]) << fmt("%11.3f", r["published"])
      << fmt("%11.5f", r["computed"]) << (r["match"].get<bool>() ? "  yes" : "  NO") << "\n";

  o << "\nFitted forms: max Delta = |coef_fit 2 pi Int - 1| over n in [k+1, 1000] "
       "(paper claims <= 2e-2 for k in [1, 999])\n"
    << "  form       range    max Delta     n    k  <= 2e-2\n";
  for (const auto& f : j["fits"])
    o << "  " << f["name"].get<std::string>()
      << std::string(11 - f["name"].get<std::string>().size(), ' ')
      << f["range"].get<std::string>() << std::string(9 - f["range"].get<std::string>().size(), ' ')
      << fmt("%9.4g", f["max_delta"]) << fmt("%6.0f", f["n"]) << fmt("%5.0f", f["k"])
      << (f["claim_holds"].get<bool>() ? "  yes" : "  no") << "\n";

  o << "\nEpicenter delta = |F - F_B| / F_B, max over x in [0, atan(1/sqrt(n-1))] and n in "
       "[6, 1000] (paper: F_ar best at k = 5, 1.7 %)\n"
    << "  model  k  max delta %     n\n";
  for (const auto& e : j["epicenter"])
    o << "  " << e["model"].get<std::string>()
      << std::string(7 - e["model"].get<std::string>().size(), ' ') << fmt("%.0f", e["k"])
      << fmt("%13.3f", e["max_delta_pct"]) << fmt("%6.0f", e["n"]) << "\n";

  o << "\nBest a per k: the a of F(a) whose max epicenter delta over n in [6, 1000] is least\n"
    << "  k       a  max delta %     n\n";
  for (const auto& b : j["best_a_per_k"])
    o << "  " << fmt("%.0f", b["k"]) << fmt("%8.4f", b["a"]) << fmt("%13.3f", b["max_delta_pct"])
      << fmt("%6.0f", b["n"]) << "\n";
}

}  // namespace

void register_paper(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("paper", "Reproduce the paper's published numbers");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "JSON output");
  cmd->callback([&ctx, json] {
    const auto j = reproduce(ctx.err);
    if (*json)
      ctx.out << j.dump(2) << "\n";
    else
      print_text(j, ctx.out);
  });
}

}  // namespace lobefx::cli
