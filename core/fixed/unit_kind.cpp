// The registry's lookups: a kind by its name, the list of names.
#include "unit_kind.hpp"

#include "domain.hpp"

namespace lobefx {

const char* name(Lobe l) { return kind_row(l).name; }

std::vector<Lobe> all_kinds() {
  std::vector<Lobe> v;
  for (int i = 0; i < kKindCount; ++i) v.push_back(static_cast<Lobe>(i));
  return v;
}

namespace {

std::string names_but(bool quote, int except) {
  std::vector<const char*> names;
  for (int i = 0; i < kKindCount; ++i)
    if (i != except) names.push_back(kKinds[i].name);
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    if (quote) s.push_back('"');
    s.append(names[i]);
    if (quote) s.push_back('"');
  }
  return s;
}

}  // namespace

std::string kind_names(bool quote) { return names_but(quote, -1); }
std::string kind_names(bool quote, Lobe except) { return names_but(quote, static_cast<int>(except)); }

Lobe parse_lobe(const std::string& s) {
  for (int i = 0; i < kKindCount; ++i)
    if (s == kKinds[i].name) return static_cast<Lobe>(i);
  throw DomainError("lobe", std::string_view(s), kind_names());
}

}  // namespace lobefx
