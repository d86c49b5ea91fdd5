#pragma once
// The coverage counts of a unit verilated with coverage (coverage.hpp): the
// counts of every run of its harnesses, lines and branches added up, a
// toggle point the most of one run (each run starts from a fresh model: a
// bit set once in every run rose in each and never fell). Each run's
// verilated model writes its counts into a scratch file as it is destroyed
// (cosim_plugin.cpp), which is read here and removed.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace lobefx::cosim {

class CoverageCounts {
 public:
  // scratch_dir (created) holds each run's file between its write and its read.
  explicit CoverageCounts(std::string scratch_dir);
  // A fresh file name in the scratch directory for one run's counts.
  std::string scratch_file();
  // One run's counts (VerilatedCovContext::write's file): merged, the file
  // removed. Never throws (it runs in a model's destructor): a file that
  // cannot be read is kept for error().
  void add_file(const std::string& path) noexcept;
  std::uint64_t runs() const;
  std::string error() const;  // "" or what could not be read
  // Each point's record (Verilator's key, quoted as in its files) and count.
  std::map<std::string, std::uint64_t> points() const;

 private:
  mutable std::mutex mu_;
  std::string scratch_;
  std::map<std::string, std::uint64_t> counts_;
  std::uint64_t runs_ = 0, files_ = 0;
  std::string error_;
};

}  // namespace lobefx::cosim
