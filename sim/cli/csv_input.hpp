#pragma once
// Reading the CSV a subcommand takes on standard input: a fixed header, then
// rows of numbers. Every failure is a RowError that names the line, the row,
// the field, the value and what is allowed, so a user can fix the input.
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

class CsvInput {
 public:
  // Reads and checks the header line; throws RowError if it is not `expected`.
  CsvInput(std::istream& in, std::vector<std::string> expected);

  // Next data row into `fields` (one string per header column); false at end
  // of input. Blank lines are skipped. Throws RowError on a wrong field count.
  bool next();

  // Field `col` of the current row as a double (nan and inf are numbers here;
  // the model's domain checks reject them with their own message).
  double number(std::size_t col) const;

  // Rethrow a DomainError raised for the current row with its place in the file.
  [[noreturn]] void fail(const std::string& field, const std::string& value,
                         const std::string& what) const;

  int row() const { return row_; }
  int line() const { return line_; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  std::istream& in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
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
      csv.fail(e.field(), format_double(e.value()), "allowed: " + e.allowed());
    }
  }
}

}  // namespace lobefx::cli
