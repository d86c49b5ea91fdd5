#include <iostream>

#include "cli/context.hpp"
#include "cli/std_streams.hpp"
#include "output_file.hpp"

int main(int argc, char** argv) {
  lobefx::cli::hold_closed_standard_fds();
  lobefx::cli::StdInput in;
  lobefx::OutputFile out(1, "standard output");
  return lobefx::cli::run(argc, argv, in, out, std::cerr);
}
