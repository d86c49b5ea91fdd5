// lobefx run --coverage: step 3's co-simulation on the scene's unit verilated
// with coverage, the report in the run's coverage/ directory.
#include <filesystem>

#include "coverage.hpp"
#include "run_steps.hpp"

namespace lobefx::cli {

CosimStep coverage_cosim_step(const StepContext& sc, const Plan& plan) {
  cosim::VerilateOptions vo;
  vo.cache_dir = sc.args.cache_dir;
  vo.coverage = true;
  std::ostream& log = sc.log;
  vo.progress = [&log](const std::string& line) { log << "lobefx run:       " << line << "\n"; };
  const auto unit = cosim::verilate_unit(std::make_shared<const UnitModel>(plan.cfg), vo);
  Steps::poll();
  const std::filesystem::path dir = sc.dir / "coverage";
  cosim::CoverageCounts counts((dir / "runs").string());
  unit->collect_coverage(&counts);
  CosimStep s;
  try {
    s = cosim_step(sc, unit);
  } catch (...) {
    unit->collect_coverage(nullptr);
    throw;
  }
  unit->collect_coverage(nullptr);
  std::filesystem::remove_all(dir / "runs");
  const std::string scene = sc.args.scene.empty() ? "built-in" : std::filesystem::path(sc.args.scene).stem().string();
  const cosim::CoverageSummary c = cosim::write_coverage_report(counts, dir.string(), unit->dir() + "/rtl", unit->top(),
                                                                "scene:" + scene, cosim::default_waiver_file());
  log << "lobefx run:       coverage: line " << c.line.pct() << " %, branch " << c.branch.pct() << " %, toggle "
      << c.toggle.pct() << " % (" << c.holes.size() << " holes; coverage/coverage.json, coverage/html/index.html)\n";
  return s;
}

}  // namespace lobefx::cli
