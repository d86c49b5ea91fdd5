#include "domain.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <utility>

namespace lobefx {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

namespace {

// The shown part of echo(), and the marker that says it was cut ("" if not).
std::pair<std::string, std::string> echo_parts(std::string_view value, std::size_t max) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  std::size_t shown = 0;
  for (const char ch : value) {
    if (shown == max) break;
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(ch);
    } else {
      out += "\\x";
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
    ++shown;
  }
  std::string marker;
  if (value.size() > shown)
    marker = "... (" + std::to_string(value.size()) + " characters, first " + std::to_string(shown) + " shown)";
  return {out, marker};
}

}  // namespace

std::string echo(std::string_view value, std::size_t max) {
  auto [out, marker] = echo_parts(value, max);
  return out + marker;
}

std::string echo_quoted(std::string_view value, std::size_t max) {
  auto [out, marker] = echo_parts(value, max);
  return '"' + out + '"' + marker;
}

DomainError::DomainError(std::string field, double value, std::string allowed)
    : std::invalid_argument(field + " = " + format_double(value) + " is out of range; allowed: " +
                            allowed),
      field_(std::move(field)),
      value_(value),
      allowed_(std::move(allowed)) {}

DomainError::DomainError(std::string field, std::string_view value, std::string allowed)
    : std::invalid_argument(field + " = " + echo(value) + " is out of range; allowed: " + allowed),
      field_(std::move(field)),
      value_(std::nan("")),
      allowed_(std::move(allowed)) {}

void check_n(double n) {
  if (!std::isfinite(n) || n < 1) throw DomainError("n", n, "finite n >= 1");
}

void check_k(double k, double n) {
  if (!std::isfinite(k) || k != std::floor(k)) throw DomainError("k", k, "a whole number");
  if (k < 1) throw DomainError("k", k, "k >= 1");
  if (k > kKMax) throw DomainError("k", k, "k <= " + std::to_string(static_cast<long>(kKMax)));
  if (k >= n) throw DomainError("k", k, "k < n (n = " + format_double(n) + ")");
}

void check_x(double x) {
  if (!(x >= 0 && x <= std::numbers::pi)) throw DomainError("x", x, "0 <= x <= pi (radians)");
}

void check_a(double a) {
  if (!std::isfinite(a) || a <= 0) throw DomainError("a", a, "finite a > 0");
}

}  // namespace lobefx
