#pragma once
// The external tools of run-time verilation and coverage (Verilator, the
// compiler, verilator_coverage, genhtml), run without a shell, each with its
// own log; and whole-file text I/O with errors that name the file.
#include <filesystem>
#include <string>
#include <vector>

namespace lobefx::cosim {

// A command line as a shell would read it (words with spaces quoted).
std::string quote_cmd(const std::vector<std::string>& argv);
// The last `lines` lines of a log, each indented by four spaces.
std::string log_tail(const std::filesystem::path& log, std::size_t lines = 15);
// Runs argv (no shell) with stdout and stderr to log; std::runtime_error
// naming the tool, the command, the log and its tail when it cannot start
// or does not exit 0.
void run_tool(const std::string& tool, const std::vector<std::string>& argv, const std::filesystem::path& log);

// std::runtime_error naming the file when it cannot be read or written.
std::string read_file(const std::filesystem::path& p);
void write_file(const std::filesystem::path& p, const std::string& text);

}  // namespace lobefx::cosim
