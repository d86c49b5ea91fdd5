#pragma once
// The allowed domain of the model's parameters, and the one error type that
// names a violation: field, value and allowed range. Every public entry point
// checks its arguments through these, so that bad input never turns into a
// silent NaN or a wrong number.
#include <stdexcept>
#include <string>
#include <string_view>

namespace lobefx {

class DomainError : public std::invalid_argument {
 public:
  DomainError(std::string field, double value, std::string allowed);
  // A value that is not a number (a name, a word): shown as echo() does; value() is NaN.
  DomainError(std::string field, std::string_view value, std::string allowed);
  const std::string& field() const { return field_; }
  double value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string field_;
  double value_;
  std::string allowed_;
};

// The largest k of the double reference. Int(n,k) stays within ~1e-13 of a
// finer quadrature up to here (1e-12 at 1e7, 1e-10 at 1e8), and every k
// accepted fits an int.
inline constexpr double kKMax = 1e6;

// n: shininess, finite and >= 1.
void check_n(double n);
// k: whole number with 1 <= k <= kKMax and k < n.
void check_k(double k, double n);
// x: angle in radians, in [0, pi].
void check_x(double x);
// a: the angle-scale coefficient, finite and > 0.
void check_a(double a);

// Shortest decimal text that reads back as the same double ("nan", "inf" too).
std::string format_double(double v);

// A value a user gave, as an error message shows it: control characters and
// other bytes outside printable ASCII as \xNN, and cut after `max`
// characters with a marker that says how long it was, so that a field of
// millions of characters or a stray NUL does not flood or garble the terminal.
inline constexpr std::size_t kEchoMax = 64;
std::string echo(std::string_view value, std::size_t max = kEchoMax);
// A string value as typed in quotes: "value", the marker after the closing
// quote, the length counted without the quotes.
std::string echo_quoted(std::string_view value, std::size_t max = kEchoMax);

}  // namespace lobefx
