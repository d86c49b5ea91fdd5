#pragma once
// Console output as usual, plus the items/s of each run kept by benchmark
// name, so that a program can print ratios against a baseline of the same run.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace lobefx::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> rate;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      auto it = r.counters.find("items_per_second");
      if (it != r.counters.end()) rate[r.benchmark_name()] = it->second;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace lobefx::bench
