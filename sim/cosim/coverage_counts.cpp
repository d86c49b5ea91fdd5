#include "coverage_counts.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace lobefx::cosim {

namespace fs = std::filesystem;

CoverageCounts::CoverageCounts(std::string scratch_dir) : scratch_(std::move(scratch_dir)) {
  std::error_code ec;
  fs::create_directories(scratch_, ec);
  if (ec || !fs::is_directory(scratch_, ec))
    throw std::runtime_error("cannot create the coverage directory " + scratch_ + ": " + ec.message());
}

std::string CoverageCounts::scratch_file() {
  const std::lock_guard<std::mutex> lock(mu_);
  return (fs::path(scratch_) / ("run-" + std::to_string(getpid()) + "-" + std::to_string(files_++) + ".dat")).string();
}

void CoverageCounts::add_file(const std::string& path) noexcept {
  try {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("cannot read the run's coverage file " + path);
    // Lines "C '<record>' <count>" (SystemC::Coverage-3); the record holds
    // no newline, its quotes are the first and the last of the line's.
    std::map<std::string, std::uint64_t> run;
    for (std::string l; std::getline(f, l);) {
      if (l.rfind("C '", 0) != 0) continue;
      const auto close = l.rfind('\'');
      if (close <= 2) throw std::runtime_error("a bad line in " + path + ": " + l);
      run[l.substr(3, close - 3)] += std::stoull(l.substr(close + 1));
    }
    f.close();
    std::error_code ec;
    fs::remove(path, ec);
    const std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [k, n] : run) {
      // A toggle counts changes from the run's initial state: the most of
      // one run (twice: it rose and fell); lines and branches add up.
      std::uint64_t& c = counts_[k];
      c = k.find("\001page\002v_toggle") != std::string::npos ? std::max(c, n) : c + n;
    }
    ++runs_;
  } catch (const std::exception& e) {
    const std::lock_guard<std::mutex> lock(mu_);
    if (error_.empty()) error_ = e.what();
  }
}

std::uint64_t CoverageCounts::runs() const {
  const std::lock_guard<std::mutex> lock(mu_);
  return runs_;
}

std::string CoverageCounts::error() const {
  const std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

std::map<std::string, std::uint64_t> CoverageCounts::points() const {
  const std::lock_guard<std::mutex> lock(mu_);
  return counts_;
}

}  // namespace lobefx::cosim
