#pragma once
// Reading the CSV a subcommand takes on standard input: a fixed header, then
// rows of numbers. Every failure is a RowError that names the line, the row,
// the field, the value (as typed, cut by echo()) and what is allowed, so a
// user can fix the input.
#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "domain.hpp"

namespace lobefx::cli {

class RowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How much is read: a longer line or more input in all is an error, not an
// unbounded read (of /dev/zero, say). README "Command line" documents both.
struct CsvLimits {
  static constexpr std::size_t kLineBytesMax = 4096;
  static constexpr std::uint64_t kInputBytesMax = std::uint64_t{1} << 30;  // 1 GiB
  std::size_t line_bytes = kLineBytesMax;
  std::uint64_t input_bytes = kInputBytesMax;
};

class CsvInput {
 public:
  // Reads and checks the header line; throws RowError if it is not `expected`.
  // A UTF-8 byte-order mark before the header is skipped.
  CsvInput(std::istream& in, std::vector<std::string> expected, CsvLimits limits = {});

  // Next data row into `fields` (one string per header column); false at end
  // of input. Blank lines are skipped. Throws RowError on a wrong field count.
  bool next();

  // Field `col` of the current row as a double (nan and inf are numbers here;
  // the model's domain checks reject them with their own message).
  double number(std::size_t col) const;

  // Rethrow a DomainError raised for the current row with its place in the file.
  [[noreturn]] void fail(const std::string& field, const std::string& value,
                         const std::string& what) const;
  // A DomainError for the current row: a field named after a column is shown
  // as it was typed, any other (|N|, say) by its value.
  [[noreturn]] void fail(const DomainError& e) const;
  // A result of the current row that is not a finite number.
  [[noreturn]] void fail_result(const std::string& column, double value) const;

  int row() const { return row_; }
  int line() const { return line_; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  // One line without its '\n' into `line`; false at end of input.
  bool read_line(std::string& line);

  std::istream& in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  CsvLimits limits_;
  std::uint64_t bytes_ = 0;
  int row_ = 0, line_ = 0;
};

// Run `body` for each row; a DomainError thrown by it becomes a RowError
// naming that row. Returns normally at end of input.
template <class Body>
void for_each_row(CsvInput& csv, Body&& body) {
  while (csv.next()) {
    try {
      body();
    } catch (const DomainError& e) {
      csv.fail(e);
    }
  }
}

}  // namespace lobefx::cli
