#include "version.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tool.hpp"

namespace lobefx::cli {

extern const char* const kGitRevision;

namespace {

struct ToolProbe {
  const char* name;
  std::vector<std::string> argv;
};

// The first non-empty line a tool prints for its version, or why there is none.
std::string probe(const ToolProbe& t) {
  const std::string path = synth::find_program(t.argv.front());
  if (path.empty()) return "not found on PATH";
  const auto log = std::filesystem::temp_directory_path() /
                   ("lobefx_version_" + std::to_string(::getpid()) + "_" + t.name + ".log");
  std::string line;
  try {
    const synth::ToolRun r = synth::run_tool(t.argv, log.string(), 20);
    std::ifstream in(log);
    while (std::getline(in, line) && line.find_first_not_of(" \t\r") == std::string::npos) {
    }
    if (r.timed_out) line = "did not answer in 20 s";
    else if (line.empty()) line = "printed no version (exit code " + std::to_string(r.exit_code) + ")";
  } catch (const synth::ToolError& e) {
    line = std::string("cannot be run: ") + e.what();
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  return line + " (" + path + ")";
}

}  // namespace

std::string version_text() {
  static const ToolProbe tools[] = {
      {"verilator", {"verilator", "--version"}},
      {"yosys", {"yosys", "-V"}},
      {"sta", {"sta", "-version"}},
      {"nextpnr-ice40", {"nextpnr-ice40", "--version"}},
      {"iverilog", {"iverilog", "-V"}},
  };
  std::string s = std::string("lobefx ") + LOBEFX_VERSION + " (git " + kGitRevision + ")";
  for (const auto& t : tools) {
    s += '\n';
    s += t.name;
    s += ": ";
    s += probe(t);
  }
  return s;  // CLI11 ends the line
}

}  // namespace lobefx::cli
