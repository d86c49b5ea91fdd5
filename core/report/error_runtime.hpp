#pragma once
// Error against run time (a report of the main job): every evaluator a user could
// put in silicon or run on a CPU, its error against Blinn and against double
// F_mod on the same exact vector pairs, its measured CPU time per evaluation
// in this process, and its hardware cycles per evaluation and time at the
// estimated clock. The RTL's row is the verilated unit of the plan: its
// outputs are the plan's model's bits (the caller co-simulates the very
// samples to make sure), its CPU time the simulator's, measured by the caller.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "plan.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

namespace lobefx {

struct ErrorRuntimeRow {
  std::string material;
  double n = 0;
  int k = 0;
  std::string evaluator;  // blinn, F_ar, F_mod, F(a) (a tuned scale), schlick, fixed, lut, rtl
  std::string variant;    // e.g. "chord B=16", "256x14"
  double max_err_blinn = 0;  // max |value - Blinn(x)|, lobe units ([0, 1])
  double max_err_fmod = 0;   // max |value - F(a)(x)|: the material's lobe (F_mod at a = 0.95)
  double cpu_ns = 0;         // measured per evaluation on this CPU
  double cycles_per_eval = 0;  // hardware, at one result per clock (0: not hardware)
  long long table_bits = 0;    // hardware tables for this material (0: none)
  bool pareto = false;         // on the front of (cpu_ns, max_err_blinn) for its material
  // The clock: the estimated one, or the row's own fmax where that is lower.
  double hw_ns = 0;            // cycles_per_eval at the clock (0: no estimate)
  double hw_frame_ms = 0;      // the scene's frame at that clock and the row's latency, no stall (0: no estimate)
  std::string hw_clock;        // where the clock comes from ("" none): the flow's fmax, the request, the model, the row's fmax
  // The hardware rows' unit (0 / "": not hardware): its area and fmax on the
  // plan's target, measured by the run's flow where it measured that very
  // unit ("flow"), else the delay and area model's ("model"), else, for a
  // peer with no RTL, its table bits and multipliers through the same
  // per-kind fits ("table-bits"). The fronts: not dominated in (area_um2,
  // max_err_blinn), and in (hw_frame_ms, max_err_blinn), per material.
  double area_um2 = 0;
  std::string area_from;
  double fmax_mhz = 0;
  bool hw_pareto = false;
  bool hw_pareto_frame = false;
};

// The samples' seed (lobe_samples), shared with the whole-unit candidates
// (hardware_front.hpp) so that their errors are the rows'.
inline constexpr std::uint64_t kErrorRuntimeSeed = 7;

struct ErrorRuntimeOptions {
  std::size_t samples = 4000;       // vector pairs per material
  std::size_t timing_evals = 200000;  // evaluations timed per row
  std::vector<int> input_bits = {12, 16, 20, 24};
  // > 0: a row "rtl" per material, the verilated unit simulated at this many
  // ns per evaluation on this CPU (its errors are the plan's model's).
  double rtl_ns_per_eval = 0;
  double clock_mhz = 0;  // > 0: hw_ns of every hardware row
  std::string clock_from;           // its source, for the rows (hw_clock)
  long long frame_evaluations = 0;  // the frame's, for hw_frame_ms
  int latency_cycles = 0;
  // > 0: the run's flow measured the plan's unit (its rows' area_from "flow").
  double flow_area_um2 = 0, flow_fmax_mhz = 0;
  // Polled before every row; true stops error_runtime with Cancelled.
  std::function<bool()> cancelled = nullptr;
  // Per material (plan order), the vector pairs to judge it on instead of
  // lobe_samples: an asset frame's (frame_eval.hpp frame_samples). A
  // material with an empty list (or past the end) takes lobe_samples.
  std::vector<std::vector<VectorPair>> pairs;
};

// The pairs material mi is judged on: given[mi] where it has some, else
// `samples` lobe_samples at the shared seed (error_runtime and the
// whole-unit candidates alike).
std::vector<VectorPair> judged_pairs(const Plan& plan, std::size_t mi,
                                     const std::vector<std::vector<VectorPair>>& given, std::size_t samples);

// The samples error_runtime uses, every material's in order, as the plan's
// unit `planned` receives them (quantized input codes, and a per-pixel
// material's n at the n its rows are labelled with), so that a caller can
// co-simulate exactly them.
struct ErrorRuntimeSample {
  InputCodes in{};
  std::uint32_t material = 0;
  std::int64_t n_code = 0;
};
std::vector<ErrorRuntimeSample> error_runtime_samples(const Plan& plan, const UnitModel& planned,
                                                      const ErrorRuntimeOptions& opt = {});

// A failure names its material ("material 'name': ...").
std::vector<ErrorRuntimeRow> error_runtime(const Plan& plan, const ErrorRuntimeOptions& opt = {});
void write_error_runtime_csv(std::ostream& os, const std::vector<ErrorRuntimeRow>& rows);
// The same rows as a JSON array of objects with the CSV's keys.
void write_error_runtime_json(std::ostream& os, const std::vector<ErrorRuntimeRow>& rows);
// A gnuplot script plotting every material's rows, error (column 6) against
// the CSV column x_col, log-log, the rows with front_col == 1 filled.
struct ErrorPlotSpec {
  std::string x_col, front_col;  // "$8" ...
  std::string xlabel, title;
  std::string size;               // pngcairo "W,H"
  bool x_positive_only = false;   // leave out rows whose x is 0 (not known)
  bool labels = false;            // each point labelled evaluator + variant
};
void write_error_plot_gnuplot(std::ostream& os, const std::string& csv_file, const std::string& png_file,
                              const std::vector<ErrorRuntimeRow>& rows, const ErrorPlotSpec& spec);
// The error against CPU time per evaluation.
void write_error_runtime_gnuplot(std::ostream& os, const std::string& csv_file,
                                 const std::string& png_file,
                                 const std::vector<ErrorRuntimeRow>& rows);

}  // namespace lobefx
