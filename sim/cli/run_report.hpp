#pragma once
// What `lobefx run` found, step by step, as typed values (run_steps.hpp
// fills them). summary.json and the one-screen summary are both written from
// this value, never one from the other.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cosim.hpp"
#include "coverage.hpp"
#include "error_runtime.hpp"
#include "frame_eval.hpp"
#include "frame_picture.hpp"
#include "hardware_front.hpp"
#include "plan.hpp"
#include "sphere_render.hpp"
#include "asic_flow.hpp"
#include "synth_report.hpp"

namespace lobefx::cli {

// Step 3: the scene's unit against the model.
struct CosimStep {
  cosim::CosimResult result;
  std::string unit_dir;  // its cache entry
  bool from_cache = false;
  // run --coverage: the coverage of the RTL over this co-simulation (its
  // report in coverage/).
  std::optional<cosim::CoverageSummary> coverage;
  bool ok() const { return result.ok(); }
};

// Step 4: the frame's evaluations on the RTL, cycles counted.
struct FrameRun {
  double stall = 0;  // P(downstream refuses a result) per cycle
  std::uint64_t evaluations = 0, refused_cycles = 0, mismatches = 0;
  long long cycles_estimated = 0, cycles_verilator = 0;
  bool match = false;
  double sim_seconds = 0;
};
struct FrameStep {
  long long pixels = 0, evaluations = 0;
  int lights = 0;
  std::vector<FrameRun> runs;  // downstream always ready, then refusing 10 %
  bool ok() const;
};

// Step 5: synthesis of the co-simulated RTL beside the cost model.
struct SynthStep {
  synth::SynthReport report;
  // A standard-cell target named by the scene or --target: its flow's
  // area, fmax and slack (the hardware times use its fmax).
  std::optional<synth::AsicReport> asic;
  // With asic: the gate-level run on the scene's frame and the power at the
  // hardware's clock (gate_power.hpp), as synth --power --json gives them.
  nlohmann::ordered_json gate_level, power;
  bool gate_level_ok = true;
  bool multiplier_widths_match = false, table_bits_match = false, register_bits_match = false;
  bool agrees() const { return multiplier_widths_match && table_bits_match && register_bits_match; }
};

// The clock of the hardware times: the measured fmax (OpenSTA on a
// standard-cell target, nextpnr-ice40 where the unit fits) or the requested
// clock, whichever is lower; without a measurement the delay model's fmax
// (estimated: true).
struct ClockChoice {
  double mhz = 0;
  std::string from;  // "" none
  bool estimated = false;
};

// Step 6: error against run time; the RTL's row timed on this CPU.
struct ErrorRuntimeStep {
  std::vector<ErrorRuntimeRow> rows;
  std::size_t rtl_vectors = 0;
  std::uint64_t rtl_cycles = 0;
  double rtl_ns_per_eval = 0;
  bool plotted = false;  // gnuplot drew error_runtime.png
  bool plotted_front = false;  // and error_area.png, error_frame.png
  Recommendation recommendation;
};

// Step 7: stiff and extreme cases.
struct StabilityStep {
  std::size_t rows = 0, failed = 0, unexplained = 0;
};

// The frame the run evaluates: an asset's ([frame] asset: its pixels'
// evaluations) or the sphere's (width x height x lights random vectors).
struct FrameInfo {
  std::string source = "sphere";  // "asset" | "sphere"
  std::string asset;
  int width = 0, height = 0, lights = 0;
  long long pixels_hit = 0, evaluations = 0;
  std::string view;                 // how the asset is framed
  std::vector<std::string> light_text, warnings;
  double trace_seconds = 0;         // the primary rays
  std::size_t rays = 0;
  std::vector<FrameQuant> quant;    // asset: per material, then (all)
  std::vector<std::string> judged;  // per material: what step 6 judges it on ("frame", "sampled")
};

// The pictures' 8-bit comparison (frame.png for an asset, spheres.png else).
struct ImageStep {
  std::string picture;
  ImageDiff vs_blinn, vs_lobe_double;
};

struct RunReport {
  std::string scene_file;
  Plan plan;
  CosimStep cosim;
  FrameStep frame;
  std::optional<SynthStep> synth;
  ClockChoice clock;
  ErrorRuntimeStep error_runtime;
  StabilityStep stability;
  std::vector<SphereStats> picture;  // step 8
  FrameInfo frame_info;
  ImageStep image;
  std::string dest;  // where the reports are kept: DIR, or DIR.failed for a failed run
  // The run's failure when the RTL disagrees with the model or the cycle
  // estimate ("" none): every report is still written.
  std::string failure() const;
};

nlohmann::ordered_json to_json(const RunReport& r);  // summary.json
std::string to_screen(const RunReport& r);           // the one-screen summary

}  // namespace lobefx::cli
