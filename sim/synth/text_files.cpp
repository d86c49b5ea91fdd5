#include "text_files.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace lobefx::synth {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double parse_finite(const std::string& s, const std::string& where, const char* what) {
  try {
    std::size_t n = 0;
    const double d = std::stod(s, &n);
    if (n == s.size() && std::isfinite(d)) return d;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(where + ": not " + what + ": '" + s + "'");
}

std::string fill_template(std::string t, const std::map<std::string, std::string>& fields) {
  for (const auto& [k, v] : fields) {
    const std::string key = "{{" + k + "}}";
    for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + v.size()))
      t.replace(at, key.size(), v);
  }
  static const std::regex unfilled(R"(\{\{[A-Z_]+\}\})");
  std::smatch m;
  if (std::regex_search(t, m, unfilled)) throw std::logic_error("template: unfilled field " + m.str());
  return t;
}

}  // namespace lobefx::synth
