#include <iostream>

#include "cli/context.hpp"

int main(int argc, char** argv) {
  return lobefx::cli::run(argc, argv, std::cin, std::cout, std::cerr);
}
