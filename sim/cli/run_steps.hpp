#pragma once
// The steps of `lobefx run`, one function each: every step writes its report
// files into the run's directory and returns what it found (run_report.hpp).
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "asset_load.hpp"
#include "frame_build.hpp"
#include "frame_eval.hpp"
#include "run_report.hpp"
#include "runtime_verilate.hpp"

namespace lobefx::cli {

struct RunArgs {
  std::string scene, out = "reports";
  std::size_t samples = 2000;
  std::uint64_t cosim_vectors = cosim::kDefaultCampaignVectors;  // about a second
  std::string cache_dir;  // units verilated at run time ("" default)
  bool synth = true;      // Yosys and nextpnr on the unit's RTL
  double clock_mhz = 0;   // > 0: pipeline the unit to this clock; the hardware times at it (or fmax, lower)
  std::string target;     // the target of the pipeline and the estimates ("": the scene's)
  bool json = false;
  bool coverage = false;  // step 3 on the unit verilated with coverage, its report in coverage/
};

// What every step gets: the arguments, the directory it writes into, where
// that directory ends up (DIR, or DIR.failed for a failed run: for paths
// inside the reports), the log (standard error), and the progress of long
// co-simulations.
struct StepContext {
  const RunArgs& args;
  std::filesystem::path dir;
  std::string shown_dir, failed_dir;
  std::ostream& log;
  cosim::ProgressFn progress;
};

// The step running, for the log and for the error of a failed run; polls
// SIGINT (sigint.hpp) at every step, throwing Cancelled.
class Steps {
 public:
  explicit Steps(std::ostream& log) : log_(log) {}
  void begin(int i, const char* name, const std::string& doing);
  void after(const char* what);
  static void poll();
  const std::string& label() const { return label_; }

 private:
  std::ostream& log_;
  std::string label_ = "starting";
};

// 1: the plan (plan.json, config.txt; its warnings on the log).
Plan plan_step(const StepContext& sc, const Scene& scene);
// 2: the quantization error per material (quant.csv).
void quant_step(const StepContext& sc, const Plan& plan);
// An asset scene's frame: the asset, the frame rendered from it and the
// plan's unit on its evaluations.
struct AssetFrame {
  LoadedAsset asset;
  Frame frame;
  FrameValues values;
};
// 2, for an asset scene: the frame (core/frame) and the quantization error
// on its own pairs (frame_quant.csv); info describes it.
AssetFrame asset_frame_step(const StepContext& sc, const Plan& plan, FrameInfo& info);
// 3: the unit verilated at run time, co-simulated against the model
// (cosim_mismatch.txt on a mismatch).
std::shared_ptr<cosim::VerilatedUnit> verilate_step(const StepContext& sc, const Plan& plan);
CosimStep cosim_step(const StepContext& sc, const std::shared_ptr<cosim::VerilatedUnit>& unit);
// With RunArgs::coverage: step 3's co-simulation on the unit verilated with
// coverage (its own cache entry), the report in coverage/ (cosim/coverage.hpp).
CosimStep coverage_cosim_step(const StepContext& sc, const Plan& plan);
// The coverage report's paths (in the summary and coverage/coverage.json)
// where the run's reports are kept, dest (DIR or DIR.failed).
void place_coverage_report(const StepContext& sc, const std::string& dest, cosim::CoverageSummary& c);
// 4: every evaluation of the frame on the RTL, with and without
// back-pressure, Verilator's cycles against the cost model's: an asset's
// frame's own stream, else width x height x lights random vectors.
FrameStep frame_step(const StepContext& sc, const Scene& scene, const Plan& plan, const cosim::VerilatedUnit& unit,
                     const AssetFrame* af = nullptr);
// 5: Yosys and nextpnr-ice40 on the co-simulated RTL (synth/).
SynthStep synth_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit);
ClockChoice choose_clock(const RunArgs& a, const Plan& plan, const std::optional<SynthStep>& synth);
// 6: error against run time, the RTL's row included (error_runtime.*), its
// hardware fronts (error_area.png, error_frame.png) and the recommendation.
// On an asset scene every material is judged on its frame pixels' pairs (frame_samples).
ErrorRuntimeStep error_runtime_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit,
                                    const ClockChoice& clock, const std::optional<SynthStep>& synth,
                                    const AssetFrame* af = nullptr, FrameInfo* info = nullptr);
// 7: stiff and extreme cases (stability.csv).
StabilityStep stability_step(const StepContext& sc, const Plan& plan);
// 8: the sphere picture (spheres.png), and an asset's frame (frame.png);
// image compares the unit's panel with Blinn's and its own lobe's (the
// frame's, else the spheres').
std::vector<SphereStats> picture_step(const StepContext& sc, const Plan& plan, const cosim::VerilatedUnit& unit,
                                      const AssetFrame* af = nullptr, ImageStep* image = nullptr);

// All eight in order into a RunReport, summary.json written last.
RunReport run_steps(const StepContext& sc, const Scene& scene, Steps& steps);

}  // namespace lobefx::cli
