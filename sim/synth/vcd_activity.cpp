#include "vcd_activity.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace lobefx::synth {
namespace {

// Whitespace-separated words of a stream, read in large blocks.
class Words {
 public:
  explicit Words(std::istream& in) : in_(in), buf_(std::size_t{1} << 20) {}

  // The next word (valid until the next call), or false at the end.
  bool next(const char*& w, std::size_t& n) {
    for (;;) {
      while (at_ < len_ && is_blank(buf_[at_])) line_ += buf_[at_++] == '\n';
      if (at_ < len_) {
        std::size_t end = at_;
        while (end < len_ && !is_blank(buf_[end])) ++end;
        if (end < len_ || eof_) {
          w = buf_.data() + at_;
          n = end - at_;
          at_ = end;
          return true;
        }
      } else if (eof_) {
        return false;
      }
      refill();
    }
  }
  long long line() const { return line_; }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }
  // Keeps the unfinished word at the front, reads more behind it.
  void refill() {
    const std::size_t keep = len_ - at_;
    if (keep == buf_.size()) buf_.resize(buf_.size() * 2);
    std::memmove(buf_.data(), buf_.data() + at_, keep);
    at_ = 0;
    len_ = keep;
    in_.read(buf_.data() + len_, static_cast<std::streamsize>(buf_.size() - len_));
    len_ += static_cast<std::size_t>(in_.gcount());
    if (in_.gcount() == 0) eof_ = true;
  }

  std::istream& in_;
  std::vector<char> buf_;
  std::size_t at_ = 0, len_ = 0;
  bool eof_ = false;
  long long line_ = 1;
};

std::string unescape(std::string s) { return !s.empty() && s[0] == '\\' ? s.substr(1) : s; }

constexpr std::size_t kShortCodes = 95 * 95 * 95;
// Codes of 1 to 3 characters '!'..'~' as distinct numbers below kShortCodes.
std::size_t short_code(const char* c, std::size_t n) {
  std::size_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v = v * 95 + static_cast<std::size_t>(static_cast<unsigned char>(c[i]) - 32);
  return v;
}
bool is_short(const char* c, std::size_t n) {
  if (n == 0 || n > 3) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (c[i] < '!' || c[i] > '~') return false;
  return true;
}

}  // namespace

long long VcdActivity::signal_of(const char* code, std::size_t n) const {
  if (is_short(code, n)) {
    const std::size_t k = short_code(code, n);
    return k < short_codes_.size() ? short_codes_[k] : -1;
  }
  const auto it = long_codes_.find(std::string(code, n));
  return it == long_codes_.end() ? -1 : static_cast<long long>(it->second);
}

void VcdActivity::add_code(const std::string& code, std::size_t signal) {
  if (is_short(code.data(), code.size())) {
    if (short_codes_.empty()) short_codes_.assign(kShortCodes, -1);
    short_codes_[short_code(code.data(), code.size())] = static_cast<int>(signal);
  } else {
    long_codes_[code] = signal;
  }
}

void VcdActivity::change(Signal& s, const char* v, std::size_t n, double t) {
  const std::size_t w = s.value.size();
  for (std::size_t i = 0; i < w; ++i) {
    // A shorter value is extended on the left: with 0 after a 0 or 1, else with its first character.
    char c = i + n < w ? (v[0] == '1' || v[0] == '0' ? '0' : v[0]) : v[i + n - w];
    if (c == 'X' || c == 'z' || c == 'Z') c = 'x';
    if (c != '0' && c != '1') c = 'x';
    char& old = s.value[i];
    if (old == c) continue;
    if (old != 'x' && c != 'x') ++s.bits[i].toggles;
    if (old == '1') s.bits[i].high_time += t - s.since[i];
    s.since[i] = t;
    old = c;
  }
  ++changes_;
}

void VcdActivity::finish() {
  for (auto& s : sigs_)
    for (std::size_t i = 0; i < s.value.size(); ++i)
      if (s.value[i] == '1') {
        s.bits[i].high_time += end_ - s.since[i];
        s.since[i] = end_;
      }
}

void VcdActivity::read(std::istream& in, const std::string& name, const std::string& root_scope) {
  Words words(in);
  const char* w = nullptr;
  std::size_t n = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(name + ":" + std::to_string(words.line()) + ": VCD: " + what);
  };
  auto word = [&](const char* what) {
    if (!words.next(w, n)) fail(std::string("unexpected end, expected ") + what);
    return std::string(w, n);
  };
  auto to_end = [&] {
    while (word("$end") != "$end") {
    }
  };

  // Header: scopes and variables up to $enddefinitions.
  std::vector<std::string> scope;
  int in_root = -1;  // depth of the root scope in `scope`, -1 outside it
  for (;;) {
    const std::string k = word("$enddefinitions");
    if (k == "$enddefinitions") {
      to_end();
      break;
    }
    if (k == "$scope") {
      word("a scope type");
      scope.push_back(unescape(word("a scope name")));
      to_end();
      if (in_root < 0 && scope.back() == root_scope) in_root = static_cast<int>(scope.size());
    } else if (k == "$upscope") {
      to_end();
      if (scope.empty()) fail("$upscope outside any scope");
      if (static_cast<int>(scope.size()) == in_root) in_root = -2;  // past the root: nothing more is read
      scope.pop_back();
    } else if (k == "$var") {
      word("a variable type");
      const std::string width_s = word("a width");
      const std::string code = word("an identifier code");
      std::string var = unescape(word("a variable name"));
      std::string range = word("$end");
      int width = 0;
      try {
        width = std::stoi(width_s);
      } catch (const std::exception&) {
        fail("width '" + width_s + "' of " + var);
      }
      Signal s;
      s.msb = width - 1;
      s.lsb = 0;
      if (range != "$end") {
        if (range.front() == '[' && range.back() == ']') {
          const auto colon = range.find(':');
          try {
            s.msb = std::stoi(range.substr(1, colon == std::string::npos ? std::string::npos : colon - 1));
            s.lsb = colon == std::string::npos ? s.msb : std::stoi(range.substr(colon + 1));
          } catch (const std::exception&) {
            fail("range '" + range + "' of " + var);
          }
        }
        to_end();
      }
      if (width < 1 || width != std::abs(s.msb - s.lsb) + 1) fail("width " + width_s + " of " + var + " " + range);
      if (in_root <= 0) continue;
      std::string path;
      for (std::size_t i = static_cast<std::size_t>(in_root); i < scope.size(); ++i) path += scope[i] + "/";
      path += var;
      long long at = signal_of(code.data(), code.size());
      if (at < 0) {
        s.value.assign(static_cast<std::size_t>(width), 'x');
        s.since.assign(static_cast<std::size_t>(width), 0.0);
        s.bits.assign(static_cast<std::size_t>(width), {});
        at = static_cast<long long>(sigs_.size());
        add_code(code, sigs_.size());
        sigs_.push_back(std::move(s));
      }
      names_.emplace(path, static_cast<std::size_t>(at));
    } else if (!k.empty() && k[0] == '$') {
      to_end();  // $date, $version, $timescale, $comment
    } else {
      fail("unexpected '" + k + "' in the header");
    }
  }
  if (in_root == -1) fail("no scope named " + root_scope);

  // Value changes.
  bool started = false;
  double t = 0;
  std::string vec;  // a vector's value (its word is gone once the code is read)
  for (;;) {
    if (!words.next(w, n)) break;
    const char c = w[0];
    if (c == '#') {
      try {
        t = std::stod(std::string(w + 1, n - 1));
      } catch (const std::exception&) {
        fail("timestamp '" + std::string(w, n) + "'");
      }
      if (!started) start_ = t;
      started = true;
      end_ = t;
    } else if (c == '0' || c == '1' || c == 'x' || c == 'X' || c == 'z' || c == 'Z') {
      const long long at = signal_of(w + 1, n - 1);
      if (at >= 0) change(sigs_[static_cast<std::size_t>(at)], w, 1, t);
    } else if (c == 'b' || c == 'B') {
      vec.assign(w + 1, n - 1);
      if (!words.next(w, n)) fail("unexpected end, expected an identifier code");
      const long long at = signal_of(w, n);
      if (at >= 0) change(sigs_[static_cast<std::size_t>(at)], vec.data(), vec.size(), t);
    } else if (c == 'r' || c == 'R' || c == 's' || c == 'S') {
      word("an identifier code");  // real and string values carry no bits
    } else if (c == '$') {
      // $dumpvars, $dumpall, $dumpon, $dumpoff, $end: the changes they hold are read as any
    } else {
      fail("unexpected '" + std::string(w, n) + "'");
    }
  }
  finish();
}

std::optional<BitActivity> VcdActivity::find(const std::string& path, int bit) const {
  const auto it = names_.find(path);
  if (it == names_.end()) return std::nullopt;
  const Signal& s = sigs_[it->second];
  const int w = static_cast<int>(s.value.size());
  if (bit < 0) {
    if (w != 1) return std::nullopt;
    return s.bits[0];
  }
  const int lo = std::min(s.msb, s.lsb), hi = std::max(s.msb, s.lsb);
  if (bit < lo || bit > hi) return std::nullopt;
  const int pos = s.msb >= s.lsb ? s.msb - bit : bit - s.msb;  // msb first
  return s.bits[static_cast<std::size_t>(pos)];
}

}  // namespace lobefx::synth
