#include "csv_input.hpp"

#include <charconv>
#include <istream>
#include <sstream>
#include <string_view>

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

std::string bytes_text(std::uint64_t n) {
  if (n >= (1u << 30) && n % (1u << 30) == 0) return std::to_string(n >> 30) + " GiB";
  if (n >= (1u << 20) && n % (1u << 20) == 0) return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

// 'value', cut (append, not "'" + ...: GCC 12 warns falsely of overlap there).
std::string quoted(const std::string& s) {
  std::string q(1, '\'');
  q.append(echo(s));
  q.push_back('\'');
  return q;
}

}  // namespace

CsvInput::CsvInput(std::istream& in, std::vector<std::string> expected, CsvLimits limits)
    : in_(in), header_(std::move(expected)), limits_(limits) {
  std::string line;
  while (read_line(line)) {
    ++line_;
    if (line_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (trim(line).empty()) continue;
    if (split(line) != header_)
      throw RowError("stdin line " + std::to_string(line_) + ": header is '" + echo(trim(line)) +
                     "'; expected '" + join(header_) + "'");
    return;
  }
  throw RowError("stdin: no header; expected '" + join(header_) + "'");
}

bool CsvInput::read_line(std::string& line) {
  line.clear();
  std::streambuf* sb = in_.rdbuf();
  if (!sb) return false;
  bool any = false;
  for (;;) {
    std::char_traits<char>::int_type c;
    try {
      c = sb->sbumpc();
    } catch (const std::exception& e) {  // a read that failed (std_streams.hpp), not the end of the input
      throw RowError("stdin line " + std::to_string(line_ + 1) + ": " + e.what());
    }
    if (c == std::char_traits<char>::eof()) return any;
    any = true;
    if (++bytes_ > limits_.input_bytes)
      throw RowError("stdin line " + std::to_string(line_ + 1) + ": more than " +
                     bytes_text(limits_.input_bytes) +
                     " of input; allowed: at most that much per run (split the input)");
    if (c == '\n') return true;
    if (line.size() == limits_.line_bytes)
      throw RowError("stdin line " + std::to_string(line_ + 1) + ": longer than " +
                     bytes_text(limits_.line_bytes) + " (it begins '" +
                     echo(std::string_view(line).substr(0, kEchoMax)) +
                     "...'); allowed: lines of at most " + bytes_text(limits_.line_bytes));
    line.push_back(static_cast<char>(c));
  }
}

bool CsvInput::next() {
  std::string line;
  while (read_line(line)) {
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
    fail(header_[col], quoted(s), "allowed: a decimal number");
  if (res.ec == std::errc::result_out_of_range)
    fail(header_[col], quoted(s), "allowed: a number within double range");
  return v;
}

void CsvInput::fail(const std::string& field, const std::string& value,
                    const std::string& what) const {
  throw RowError("stdin line " + std::to_string(line_) + " (row " + std::to_string(row_) +
                 "): field " + field + " = " + value + " is invalid; " + what);
}

void CsvInput::fail(const DomainError& e) const {
  for (std::size_t c = 0; c < header_.size() && c < fields_.size(); ++c)
    if (header_[c] == e.field()) fail(e.field(), echo(fields_[c]), "allowed: " + e.allowed());
  fail(e.field(), format_double(e.value()), "allowed: " + e.allowed());
}

void CsvInput::fail_result(const std::string& column, double value) const {
  throw RowError("stdin line " + std::to_string(line_) + " (row " + std::to_string(row_) +
                 "): the result " + column + " = " + format_double(value) +
                 " is not a finite number; this row is outside what the model computes");
}

}  // namespace lobefx::cli
