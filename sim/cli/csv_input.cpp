#include "csv_input.hpp"

#include <charconv>
#include <istream>
#include <sstream>

namespace lobefx::cli {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

CsvInput::CsvInput(std::istream& in, std::vector<std::string> expected)
    : in_(in), header_(std::move(expected)) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (trim(line).empty()) continue;
    if (split(line) != header_)
      throw RowError("stdin line " + std::to_string(line_) + ": header is '" + trim(line) +
                     "'; expected '" + join(header_) + "'");
    return;
  }
  throw RowError("stdin: no header; expected '" + join(header_) + "'");
}

bool CsvInput::next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (trim(line).empty()) continue;
    ++row_;
    fields_ = split(line);
    if (fields_.size() != header_.size())
      throw RowError("stdin line " + std::to_string(line_) + " (row " + std::to_string(row_) +
                     "): " + std::to_string(fields_.size()) + " fields; expected " +
                     std::to_string(header_.size()) + " (" + join(header_) + ")");
    return true;
  }
  return false;
}

double CsvInput::number(std::size_t col) const {
  const std::string& s = fields_.at(col);
  double v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (!s.empty() && *b == '+') ++b;  // from_chars does not take a leading '+'
  const auto res = std::from_chars(b, e, v);
  if (s.empty() || res.ec == std::errc::invalid_argument || res.ptr != e)
    fail(header_[col], "'" + s + "'", "allowed: a decimal number");
  if (res.ec == std::errc::result_out_of_range)
    fail(header_[col], "'" + s + "'", "allowed: a number within double range");
  return v;
}

void CsvInput::fail(const std::string& field, const std::string& value,
                    const std::string& what) const {
  throw RowError("stdin line " + std::to_string(line_) + " (row " + std::to_string(row_) +
                 "): field " + field + " = " + value + " is invalid; " + what);
}

}  // namespace lobefx::cli
