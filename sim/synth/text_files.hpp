#pragma once
// The flows' file helpers: a whole file in (std::runtime_error naming the
// file; files go out through output_file.hpp), a tool's number read back,
// and the script templates' {{FIELD}} substitution.
#include <filesystem>
#include <map>
#include <string>

namespace lobefx::synth {

std::string read_text(const std::filesystem::path& p);
// s as a finite number, all of it; else std::runtime_error "where: not WHAT: 's'".
double parse_finite(const std::string& s, const std::string& where, const char* what);
// Every {{KEY}} of t replaced by fields[KEY]; std::logic_error naming a
// {{FIELD}} left unfilled (a template and its caller out of step).
std::string fill_template(std::string t, const std::map<std::string, std::string>& fields);

}  // namespace lobefx::synth
