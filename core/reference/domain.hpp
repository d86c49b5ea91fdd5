#pragma once
// The allowed domain of the model's parameters, and the one error type that
// names a violation: field, value and allowed range. Every public entry point
// checks its arguments through these, so that bad input never turns into a
// silent NaN or a wrong number.
#include <stdexcept>
#include <string>

namespace lobefx {

class DomainError : public std::invalid_argument {
 public:
  DomainError(std::string field, double value, std::string allowed);
  const std::string& field() const { return field_; }
  double value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string field_;
  double value_;
  std::string allowed_;
};

// n: shininess, finite and >= 1.
void check_n(double n);
// k: whole number with 1 <= k < n.
void check_k(double k, double n);
// x: angle in radians, in [0, pi].
void check_x(double x);
// a: the angle-scale coefficient, finite and > 0.
void check_a(double a);

// Shortest decimal text that reads back as the same double ("nan", "inf" too).
std::string format_double(double v);

}  // namespace lobefx
