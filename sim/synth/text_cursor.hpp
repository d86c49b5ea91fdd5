#pragma once
// A reader's place in a source text (a liberty file, a structural netlist):
// the text, the offset, the line, the blanks and comments both readers skip,
// and errors that name file:line.
#include <cctype>
#include <stdexcept>
#include <string>

namespace lobefx::synth {

class TextCursor {
 public:
  struct Syntax {
    std::string what;                 // put before every error message ("liberty syntax: ")
    bool verilog_attributes = false;  // (* ... *) is skipped like a comment
    bool continuations = false;       // a backslash before a newline is a blank
  };
  TextCursor(std::string text, std::string file, Syntax s)
      : t_(std::move(text)), file_(std::move(file)), syntax_(std::move(s)) {}

 protected:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(line_) + ": " + syntax_.what + what);
  }

  // Past blanks, newlines (counted), /* */ and // comments.
  void skip() {
    while (at_ < t_.size()) {
      const char c = t_[at_];
      const char next = at_ + 1 < t_.size() ? t_[at_ + 1] : '\0';
      if (c == '\n') {
        ++line_;
        ++at_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else if (syntax_.continuations && c == '\\' && (next == '\n' || next == '\r')) {
        ++at_;  // the newline is counted on the next pass
      } else if ((c == '/' && next == '*') || (syntax_.verilog_attributes && c == '(' && next == '*')) {
        const char* close = c == '/' ? "*/" : "*)";
        const auto end = t_.find(close, at_ + 2);
        if (end == std::string::npos) fail(c == '/' ? "unterminated comment" : "unterminated (* attribute *)");
        for (std::size_t i = at_; i < end; ++i) line_ += t_[i] == '\n';
        at_ = end + 2;
      } else if (c == '/' && next == '/') {
        while (at_ < t_.size() && t_[at_] != '\n') ++at_;
      } else {
        return;
      }
    }
  }

  std::string t_, file_;
  Syntax syntax_;
  std::size_t at_ = 0;
  int line_ = 1;
};

}  // namespace lobefx::synth
