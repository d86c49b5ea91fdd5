#include "liberty.hpp"

#include <cctype>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "text_cursor.hpp"
#include "text_files.hpp"

namespace lobefx::synth {
namespace {

// A liberty group: name (args) { attributes; groups }.
struct Group {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> attrs;  // simple attributes, in order
  std::vector<std::unique_ptr<Group>> groups;
  int line = 0;
  const std::string* attr(const std::string& n) const {
    for (const auto& [k, v] : attrs)
      if (k == n) return &v;
    return nullptr;
  }
};

class Parser : TextCursor {
 public:
  Parser(std::string text, std::string file) : TextCursor(std::move(text), std::move(file), {"liberty syntax: ", false, true}) {}

  std::unique_ptr<Group> library() {
    auto g = std::make_unique<Group>();
    std::string name;
    if (!word(name) || name != "library") fail("expected 'library (NAME) {'");
    g->name = name;
    g->line = line_;
    group_rest(*g);
    return g;
  }

 private:
  bool punct(char p) {
    skip();
    if (at_ < t_.size() && t_[at_] == p) {
      ++at_;
      return true;
    }
    return false;
  }

  // A word or a quoted string (its quotes dropped).
  bool word(std::string& out) {
    skip();
    if (at_ >= t_.size()) return false;
    if (t_[at_] == '"') {
      const auto end = t_.find('"', at_ + 1);
      if (end == std::string::npos) fail("unterminated string");
      out = t_.substr(at_ + 1, end - at_ - 1);
      for (char c : out) line_ += c == '\n';
      at_ = end + 1;
      return true;
    }
    const std::size_t from = at_;
    while (at_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[at_])) &&
           std::string_view("(){}:;,\"").find(t_[at_]) == std::string_view::npos)
      ++at_;
    out = t_.substr(from, at_ - from);
    return !out.empty();
  }

  // After the group's name: (args) then { body } or ';'.
  void group_rest(Group& g) {
    if (!punct('(')) fail("expected '(' after " + g.name);
    for (std::string a; !punct(')');) {
      if (punct(',')) continue;
      if (!word(a)) fail("unterminated argument list of " + g.name);
      g.args.push_back(a);
    }
    if (!punct('{')) {
      punct(';');
      return;
    }
    while (!punct('}')) {
      std::string name;
      const int line = line_;
      if (!word(name)) fail("unterminated group " + g.name + " (from line " + std::to_string(g.line) + ")");
      if (punct(':')) {
        std::string value;
        if (!word(value)) fail("attribute " + name + " has no value");
        g.attrs.emplace_back(name, value);
        punct(';');
      } else {
        auto child = std::make_unique<Group>();
        child->name = name;
        child->line = line;
        group_rest(*child);
        // A complex attribute (name (args);) is kept as a group without body.
        g.groups.push_back(std::move(child));
      }
    }
  }
};

double number(const std::string& s, const std::string& what, const std::string& file, int line) {
  return parse_finite(s, file + ":" + std::to_string(line) + ": " + what, "a number");
}

// capacitive_load_unit (1, pf) in pF.
double cap_unit_pf(const Group& lib, const std::string& file) {
  for (const auto& g : lib.groups) {
    if (g->name != "capacitive_load_unit") continue;
    if (g->args.size() != 2) break;
    const double k = number(g->args[0], "capacitive_load_unit", file, g->line);
    std::string u = g->args[1];
    for (char& c : u) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (u == "pf") return k;
    if (u == "ff") return k * 1e-3;
    throw std::runtime_error(file + ":" + std::to_string(g->line) + ": capacitive_load_unit " + g->args[1] +
                             ": allowed pf or ff");
  }
  throw std::runtime_error(file + ": no capacitive_load_unit (1, pf) in the library group");
}

}  // namespace

std::vector<std::string> LibertyCell::outputs() const {
  std::vector<std::string> v;
  for (const auto& [n, p] : pins)
    if (p.direction == "output") v.push_back(n);
  return v;
}

const LibertyCell& Liberty::cell(const std::string& name) const {
  const auto it = cells.find(name);
  if (it == cells.end()) throw std::runtime_error(file + ": no cell " + name + " in the library");
  return it->second;
}

Liberty read_liberty(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read the liberty file " + file);
  std::stringstream s;
  s << f.rdbuf();
  const auto lib = Parser(s.str(), file).library();

  Liberty L;
  L.file = file;
  L.name = lib->args.empty() ? "" : lib->args[0];
  if (const auto* v = lib->attr("voltage_unit"); v && *v != "1V")
    throw std::runtime_error(file + ": voltage_unit " + *v + ": only 1V is read");
  if (const auto* v = lib->attr("nom_voltage")) L.nom_voltage = number(*v, "nom_voltage", file, lib->line);
  L.capacitance_unit_pf = cap_unit_pf(*lib, file);
  for (const auto& g : lib->groups) {
    if (g->name != "cell" || g->args.empty()) continue;
    LibertyCell c;
    c.name = g->args[0];
    if (const auto* v = g->attr("area")) c.area = number(*v, c.name + " area", file, g->line);
    if (const auto* v = g->attr("cell_leakage_power")) c.leakage = number(*v, c.name + " cell_leakage_power", file, g->line);
    for (const auto& p : g->groups) {
      if (p->name == "ff" || p->name == "latch") c.sequential = true;
      if (p->name != "pin") continue;
      for (const auto& pin_name : p->args) {  // pin (A, B) declares two alike
        LibertyPin pin;
        pin.name = pin_name;
        if (const auto* v = p->attr("direction")) pin.direction = *v;
        if (const auto* v = p->attr("function")) pin.function = *v;
        if (const auto* v = p->attr("capacitance")) pin.capacitance = number(*v, c.name + "/" + pin_name + " capacitance", file, p->line);
        pin.rise_capacitance = pin.capacitance;
        if (const auto* v = p->attr("rise_capacitance"))
          pin.rise_capacitance = number(*v, c.name + "/" + pin_name + " rise_capacitance", file, p->line);
        if (const auto* v = p->attr("clock")) pin.clock = *v == "true";
        for (const auto& q : p->groups) pin.internal_power = pin.internal_power || q->name == "internal_power";
        c.pins[pin_name] = pin;
      }
    }
    L.cells[c.name] = std::move(c);
  }
  if (L.cells.empty()) throw std::runtime_error(file + ": no cell groups in the library");
  return L;
}

}  // namespace lobefx::synth
