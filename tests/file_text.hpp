#pragma once
// A file's whole text ("" when it cannot be read), for tests that look into
// what a command wrote.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lobefx::testing_files {

inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace lobefx::testing_files
