// lobefx run --coverage: step 3's co-simulation on the scene's unit verilated
// with coverage, the report in the run's coverage/ directory.
#include <filesystem>

#include "coverage.hpp"
#include "output_file.hpp"
#include "report_dir.hpp"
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
  s.coverage = cosim::write_coverage_report(counts, dir.string(), unit->dir() + "/rtl", unit->top(),
                                                                "scene:" + scene, cosim::default_waiver_file());
  const cosim::CoverageSummary& c = *s.coverage;
  log << "lobefx run:       coverage: line " << c.line.pct() << " %, branch " << c.branch.pct() << " %, toggle "
      << c.toggle.pct() << " % (" << c.holes.size() << " holes; coverage/coverage.json, coverage/html/index.html)\n";
  for (const auto& h : c.holes) log << "lobefx run:       coverage hole: " << h << "\n";
  for (const auto& w : c.stale_waivers) log << "lobefx run:       coverage waiver does not hold: " << w << "\n";
  return s;
}

void place_coverage_report(const StepContext& sc, const std::string& dest, cosim::CoverageSummary& c) {
  const std::string from = (sc.dir / "coverage").string(), to = (std::filesystem::path(dest) / "coverage").string();
  for (std::string* p : {&c.dir, &c.dat, &c.info, &c.html})
    if (p->rfind(from, 0) == 0) p->replace(0, from.size(), to);
  write_file(sc.dir / "coverage" / "coverage.json", cosim::coverage_json(c, true).dump(2) + "\n");
}

}  // namespace lobefx::cli
