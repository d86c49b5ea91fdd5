#include "tool.hpp"

#include <unistd.h>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace lobefx::synth {

ToolError::ToolError(std::string tool, std::string command, std::string log, const std::string& what)
    : std::runtime_error(tool + ": " + what + "\n  command: " + command +
                         (log.empty() ? std::string() : "\n  log: " + log)),
      tool_(std::move(tool)),
      command_(std::move(command)),
      log_(std::move(log)) {}

namespace {

std::string quote(const std::string& s) {
  std::string q(1, '\'');
  for (char c : s) {
    if (c == '\'')
      q.append("'\\''");
    else
      q.push_back(c);
  }
  q.push_back('\'');
  return q;
}

}  // namespace

std::string find_program(const std::string& prog) {
  namespace fs = std::filesystem;
  auto ok = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (prog.find('/') != std::string::npos) return ok(prog) ? prog : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ok(fs::path(d) / prog)) return (fs::path(d) / prog).string();
  return "";
}

ToolRun run_tool(const std::vector<std::string>& argv, const std::string& log, int timeout_s,
                 const std::string& cwd) {
  ToolRun r;
  for (const auto& a : argv) {
    if (!r.command.empty()) r.command.push_back(' ');
    r.command.append(quote(a));
  }
  // Named as given (--yosys /opt/x/yosys-0.9 is that program, not "yosys").
  const std::string& tool = argv.at(0);
  if (find_program(argv[0]).empty())
    throw ToolError(tool, r.command, "",
                    "program not found or not executable: " + argv[0] +
                        " (install its Debian package, see README \"Dependencies\")");
  // coreutils timeout: exit 124 on time-out; SIGKILL 10 s after SIGTERM.
  const std::string cmd = (cwd.empty() ? std::string() : "cd " + quote(cwd) + " && ") + "timeout -k 10 " +
                          std::to_string(timeout_s) + " " + r.command +
                          " >>" + quote(std::filesystem::absolute(log).string()) + " 2>&1 </dev/null";
  const int st = std::system(cmd.c_str());
  if (st == -1 || !WIFEXITED(st))
    throw ToolError(tool, r.command, log, "could not be run (status " + std::to_string(st) + ")");
  r.exit_code = WEXITSTATUS(st);
  r.timed_out = r.exit_code == 124 || r.exit_code == 137;
  if (r.exit_code == 126 || r.exit_code == 127)
    throw ToolError(tool, r.command, log, "could not be started (exit " + std::to_string(r.exit_code) + ")");
  return r;
}

std::string log_excerpt(const std::string& log, int lines) {
  std::ifstream f(log);
  std::deque<std::string> last, errors;
  for (std::string l; std::getline(f, l);) {
    last.push_back(l);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
    if (l.find("ERROR") != std::string::npos || l.find("rror:") != std::string::npos) {
      errors.push_back(l);
      if (static_cast<int>(errors.size()) > lines) errors.pop_front();
    }
  }
  std::string out;
  for (const auto& l : errors.empty() ? last : errors) {
    out.append("\n    ");
    out.append(l);
  }
  return out;
}

}  // namespace lobefx::synth
