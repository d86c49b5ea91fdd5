#include "hdl_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "output_file.hpp"

#ifndef LOBEFX_HDL_DIR_DEFAULT
#error "LOBEFX_HDL_DIR_DEFAULT must name this tree's hdl/"
#endif

namespace lobefx {

namespace fs = std::filesystem;

std::vector<std::string> hdl_sources(const std::string& dir) {
  const fs::path list = fs::path(dir) / kHdlListName;
  std::ifstream f(list);
  if (!f) throw std::runtime_error("cannot read the HDL file list " + list.string());
  std::vector<std::string> out;
  int line_no = 0;
  for (std::string line; std::getline(f, line);) {
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.empty()) continue;
    const fs::path p = fs::absolute(fs::path(dir) / line).lexically_normal();
    if (!fs::is_regular_file(p))
      throw std::runtime_error(list.string() + ":" + std::to_string(line_no) + ": " + line + ": no such file");
    out.push_back(p.string());
  }
  if (out.empty()) throw std::runtime_error("the HDL file list " + list.string() + " names no file");
  return out;
}

void write_hdl_list(const std::string& dir, const std::vector<std::string>& files) {
  const fs::path list = fs::path(dir) / kHdlListName;
  std::string text;
  for (const auto& n : files) text += n + "\n";
  write_file(list, text);
}

std::string hdl_dir() {
  if (const char* e = std::getenv("LOBEFX_HDL_DIR"); e && *e) return e;
  return LOBEFX_HDL_DIR_DEFAULT;
}

}  // namespace lobefx
