#pragma once
// The process's standard streams as lobefx uses them (sim/main.cpp): standard
// output is an OutputFile (output_file.hpp), so that a failed write is seen
// (run() then exits 3); standard input reads fd 0 and throws on a read error
// (a directory given as input, say) instead of ending as if the input did.
#include <istream>
#include <streambuf>
#include <vector>

namespace lobefx::cli {

// A closed fd 0, 1 or 2 is opened onto /dev/null the wrong way round (fd 0
// for writing, 1 and 2 for reading), so that the first file lobefx opens does
// not become its standard output, and a read or write there fails with EBADF
// as it would on the closed descriptor.
void hold_closed_standard_fds();

class StdInput : public std::istream {
 public:
  StdInput();

 private:
  class Buf : public std::streambuf {
   public:
    Buf() : buf_(1 << 16) {}

   protected:
    // std::runtime_error "cannot read standard input: REASON" on a failed read.
    int_type underflow() override;

   private:
    std::vector<char> buf_;
  };
  Buf buf_;
};

}  // namespace lobefx::cli
