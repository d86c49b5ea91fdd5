// lobefx eval: the double reference on CSV rows n,k,x from standard input.
#include <charconv>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
    const int ki = static_cast<int>(k);  // check_k bounds k to kKMax
    const double fmod = f_mod(x, n, ki), c = coef(n, ki);
    const double t = std::cos(x);
    const std::pair<const char*, double> cols[] = {{"blinn", blinn(x, n)},
                                                   {"schlick", schlick(t, n)},
                                                   {"far", f_ar(x, n, ki)},
                                                   {"fmod", fmod},
                                                   {"coef", c},
                                                   {"fmod_norm", c * fmod}};
    for (const auto& [name, v] : cols)  // never an inf or a nan in a number's place
      if (!std::isfinite(v)) csv.fail_result(name, v);
    ctx.out << format_double(n) << ',' << ki << ',' << format_double(x);
    for (const auto& col : cols) ctx.out << ',' << format_double(col.second);
    ctx.out << '\n';
  });
}

// CSV text with a header line into [{column: number}...].
nlohmann::ordered_json csv_to_json(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  auto fields = [](const std::string& l) {
    std::vector<std::string> v;
    std::istringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (std::getline(in, line)) header = fields(line);
  while (std::getline(in, line)) {
    const auto v = fields(line);
    nlohmann::ordered_json row;
    // from_chars, not stod: stod throws on a subnormal such as blinn = 2.6e-309.
    for (std::size_t i = 0; i < header.size() && i < v.size(); ++i) {
      double d = 0;
      std::from_chars(v[i].data(), v[i].data() + v[i].size(), d);
      row[header[i]] = d;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

void register_eval(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("eval", "Evaluate the models on CSV rows from standard input");
  cmd->footer(
      "Double mode: header n,k,x (x in radians); writes "
      "n,k,x,blinn,schlick,far,fmod,coef,fmod_norm.\n"
      "The first bad row stops the run with an error naming it; rows before it are kept.\n"
      "Input: lines of at most " + std::to_string(CsvLimits::kLineBytesMax) + " bytes, at most " +
      std::to_string(CsvLimits::kInputBytesMax >> 30) +
      " GiB in all; a UTF-8 byte-order mark is skipped.");
  auto fixed = std::make_shared<bool>(false);
  cmd->add_flag("--fixed", *fixed,
                "Bit-accurate fixed-point unit (default configuration): header "
                "nx,ny,nz,hx,hy,hz,n,k; writes nx,ny,nz,hx,hy,hz,n,k,x,fmod_exact,fixed,fixed_raw");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json,
                "JSON array of row objects (the CSV columns as keys) instead of CSV");
  cmd->callback([&ctx, fixed, json] {
    // --json: the same rows as CSV, converted once the run ends, so that the
    // good rows before a bad one are still written.
    std::ostringstream csv;
    Context inner{ctx.in, *json ? csv : ctx.out, ctx.err};
    if (*fixed) {
      eval_fixed(inner);
    } else {
      try {
        eval_double(inner);
      } catch (const RowError& e) {
        inner.out.flush();
        ctx.err << "lobefx eval: " << e.what() << "\n";
        inner.exit_code = 1;
      }
    }
    ctx.exit_code = inner.exit_code;
    if (*json) ctx.out << csv_to_json(csv.str()).dump(2) << "\n";
  });
}

}  // namespace lobefx::cli
