#pragma once
// Runs the real `lobefx` command line in-process with string streams.
#include <sstream>
#include <string>
#include <vector>

#include "cli/context.hpp"

namespace lobefx::testing_cli {

struct Result {
  int code;
  std::string out, err;
};

inline Result run(std::vector<std::string> args, const std::string& input = "") {
  args.insert(args.begin(), "lobefx");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::istringstream in(input);
  std::ostringstream out, err;
  const int code = cli::run(static_cast<int>(argv.size()), argv.data(), in, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace lobefx::testing_cli
