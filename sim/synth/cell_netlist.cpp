#include "cell_netlist.hpp"

#include <cctype>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "text_cursor.hpp"

namespace lobefx::synth {
namespace {

struct Token {
  enum Kind { ident, number, punct } kind = punct;
  std::string text;
  int line = 0;
};

class Lexer : TextCursor {
 public:
  Lexer(std::string text, std::string file) : TextCursor(std::move(text), std::move(file), {"", true, false}) {}

  std::vector<Token> all() {
    std::vector<Token> v;
    for (Token k; next(k);) v.push_back(k);
    return v;
  }

 private:
  bool next(Token& k) {
    skip();
    if (at_ >= t_.size()) return false;
    k.line = line_;
    const char c = t_[at_];
    const std::size_t from = at_;
    if (c == '\\') {  // an escaped identifier runs to the next blank
      ++at_;
      while (at_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[at_]))) ++at_;
      k.kind = Token::ident;
      k.text = t_.substr(from + 1, at_ - from - 1);
      if (k.text.empty()) fail("empty escaped identifier");
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (at_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[at_])) || t_[at_] == '_' || t_[at_] == '$'))
        ++at_;
      k.kind = Token::ident;
      k.text = t_.substr(from, at_ - from);
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '\'') {
      while (at_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[at_])) || t_[at_] == '\'' || t_[at_] == '_'))
        ++at_;
      k.kind = Token::number;
      k.text = t_.substr(from, at_ - from);
    } else if (std::string_view("()[]{},;.:=#-+~!&|^?").find(c) != std::string_view::npos) {
      ++at_;
      k.kind = Token::punct;
      k.text = std::string(1, c);
    } else {
      fail(std::string("unexpected character '") + c + "'");
    }
    return true;
  }
};

struct Instance {
  std::string type, name;
  int line = 0;
  std::vector<std::pair<std::string, std::vector<Token>>> conns;  // .PIN(tokens)
};

struct Module {
  std::string name;
  std::vector<Instance> instances;
};

class Reader {
 public:
  Reader(std::vector<Token> toks, std::string file) : k_(std::move(toks)), file_(std::move(file)) {}

  std::map<std::string, Module> modules() {
    std::map<std::string, Module> mods;
    while (at_ < k_.size()) {
      if (!is("module")) fail(k_[at_], "expected 'module'");
      ++at_;
      Module m;
      m.name = ident("a module name");
      skip_to(";");
      while (!is("endmodule")) {
        if (at_ >= k_.size()) fail(k_.back(), "module " + m.name + " has no endmodule");
        const Token& t = k_[at_];
        if (t.kind != Token::ident) fail(t, "unexpected '" + t.text + "' in module " + m.name);
        if (t.text == "input" || t.text == "output" || t.text == "inout" || t.text == "wire" || t.text == "reg" ||
            t.text == "assign" || t.text == "supply0" || t.text == "supply1") {
          skip_to(";");
        } else if (t.text == "always" || t.text == "initial") {
          fail(t, "module " + m.name + " has behavioural code ('" + t.text + "'): not a mapped netlist");
        } else {
          m.instances.push_back(instance());
        }
      }
      ++at_;
      mods[m.name] = std::move(m);
    }
    return mods;
  }

 private:
  [[noreturn]] void fail(const Token& t, const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(t.line) + ": " + what);
  }
  bool is(const char* text) const { return at_ < k_.size() && k_[at_].text == text; }
  const Token& take(const char* what) {
    if (at_ >= k_.size()) fail(k_.back(), std::string("unexpected end of file, expected ") + what);
    return k_[at_++];
  }
  std::string ident(const char* what) {
    const Token& t = take(what);
    if (t.kind != Token::ident) fail(t, std::string("expected ") + what + ", got '" + t.text + "'");
    return t.text;
  }
  void expect(const char* p) {
    const Token& t = take(p);
    if (t.text != p) fail(t, std::string("expected '") + p + "', got '" + t.text + "'");
  }
  void skip_to(const char* p) {
    while (take(p).text != p) {
    }
  }
  // Tokens up to the ')' that closes an already opened '(' (not included).
  std::vector<Token> balanced() {
    std::vector<Token> v;
    for (int depth = 1;;) {
      const Token& t = take("')'");
      if (t.text == "(") ++depth;
      if (t.text == ")" && --depth == 0) return v;
      v.push_back(t);
    }
  }

  Instance instance() {
    Instance in;
    in.line = k_[at_].line;
    in.type = ident("a cell type");
    if (is("#")) {
      ++at_;
      expect("(");
      balanced();
    }
    in.name = ident("an instance name");
    expect("(");
    if (!is(")")) {
      for (;;) {
        if (!is(".")) fail(k_[at_ < k_.size() ? at_ : k_.size() - 1], "instance " + in.name + ": only named connections (.PIN(net)) are read");
        ++at_;
        const std::string pin = ident("a pin name");
        expect("(");
        in.conns.emplace_back(pin, balanced());
        if (is(",")) {
          ++at_;
          continue;
        }
        break;
      }
    }
    expect(")");
    expect(";");
    return in;
  }

  std::vector<Token> k_;
  std::string file_;
  std::size_t at_ = 0;
};

// name, name[bit] or a one-bit constant.
NetBit net_bit(const std::vector<Token>& e, const std::string& file, const Instance& in, const std::string& pin) {
  auto bad = [&]() -> NetBit {
    throw std::runtime_error(file + ":" + std::to_string(in.line) + ": cell " + in.name + " pin " + pin +
                             ": not one net bit (name, name[i] or 1'b0/1'b1)");
  };
  if (e.size() == 1 && e[0].kind == Token::ident) return {e[0].text, -1};
  if (e.size() == 1 && e[0].kind == Token::number) {
    const std::string& s = e[0].text;
    const auto q = s.find('\'');
    if (q == std::string::npos || q + 2 >= s.size() || s.substr(0, q) != "1") return bad();
    const char v = s.back();
    if (v != '0' && v != '1') return bad();
    return {"", v - '0'};
  }
  if (e.size() == 4 && e[0].kind == Token::ident && e[1].text == "[" && e[2].kind == Token::number && e[3].text == "]") {
    const std::string& s = e[2].text;
    int bit = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), bit);
    if (ec == std::errc() && end == s.data() + s.size()) return {e[0].text, bit};
  }
  return bad();
}

void expand(const std::map<std::string, Module>& mods, const Module& m, std::vector<std::string>& path,
            const std::string& file, std::vector<NetlistCell>& out, int depth) {
  if (depth > 64) throw std::runtime_error(file + ": module " + m.name + ": hierarchy deeper than 64 (recursive?)");
  for (const Instance& in : m.instances) {
    path.push_back(in.name);
    const auto sub = mods.find(in.type);
    if (sub != mods.end()) {
      expand(mods, sub->second, path, file, out, depth + 1);
    } else {
      NetlistCell c;
      c.path = path;
      c.type = in.type;
      for (const auto& [pin, e] : in.conns)
        if (!e.empty()) c.pins.emplace_back(pin, net_bit(e, file, in, pin));
      out.push_back(std::move(c));
    }
    path.pop_back();
  }
}

}  // namespace

std::string NetlistCell::full_name() const {
  std::string s;
  for (const auto& p : path) s += (s.empty() ? "" : "/") + p;
  return s;
}

const NetBit* NetlistCell::pin(const std::string& name) const {
  for (const auto& [p, n] : pins)
    if (p == name) return &n;
  return nullptr;
}

CellNetlist read_cell_netlist(const std::string& file, const std::string& top) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read the netlist " + file);
  std::stringstream s;
  s << f.rdbuf();
  const auto mods = Reader(Lexer(s.str(), file).all(), file).modules();
  const auto it = mods.find(top);
  if (it == mods.end()) throw std::runtime_error(file + ": no module " + top);
  CellNetlist n;
  n.file = file;
  n.top = top;
  std::vector<std::string> path;
  expand(mods, it->second, path, file, n.cells, 0);
  return n;
}

}  // namespace lobefx::synth
