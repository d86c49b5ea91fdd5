#pragma once
// Runs an external tool (Yosys, nextpnr) with its output in a log file and a
// time bound; every failure is a ToolError naming the tool (the program as
// the user gave it: a --yosys PROGRAM is named PROGRAM), the command and the
// log, so that a user can rerun the command and read the log.
#include <stdexcept>
#include <string>
#include <vector>

namespace lobefx::synth {

class ToolError : public std::runtime_error {
 public:
  ToolError(std::string tool, std::string command, std::string log, const std::string& what);
  const std::string& tool() const { return tool_; }
  const std::string& command() const { return command_; }
  const std::string& log() const { return log_; }

 private:
  std::string tool_, command_, log_;
};

struct ToolRun {
  std::string command;  // as run (shell-quoted), for messages
  int exit_code = 0;
  bool timed_out = false;
};

// Runs argv (argv[0] the program, a path or a name looked up in PATH) with
// stdout and stderr appended to log, killed after timeout_s seconds, in the
// directory cwd ("" = this process's). Throws ToolError when the program is
// missing or cannot be started; a non-zero exit or a time-out is returned
// for the caller to judge.
ToolRun run_tool(const std::vector<std::string>& argv, const std::string& log, int timeout_s,
                 const std::string& cwd = "");

// The program's path (prog itself when it holds a '/', else looked up in
// PATH), or "" when it is not an executable file.
std::string find_program(const std::string& prog);

// The last lines of a log that mention an error (or its last lines), for messages.
std::string log_excerpt(const std::string& log, int lines = 5);

}  // namespace lobefx::synth
