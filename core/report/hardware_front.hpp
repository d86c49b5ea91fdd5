#pragma once
// The Pareto front in hardware terms and the unit to build: every hardware
// row of error against run time gets an area and an fmax (the flow's where
// it measured that very unit, else the delay and area model's, else the
// peer's table bits and multipliers through the same per-kind area fits),
// the rows not dominated in (area, error) and in (frame time, error) are
// marked, and the whole units a scene could be built with are compared
// against the scene's optional [unit] max_err_blinn.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "error_runtime.hpp"
#include "plan.hpp"
#include "replan.hpp"
#include "timing_model.hpp"

namespace lobefx {

// Which points of (cost, error) no other point dominates (both <=, one <),
// both minimised; equal points are all on the front.
std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& cost_err);

// hw_pareto (area_um2, max_err_blinn) and hw_pareto_frame (hw_frame_ms,
// max_err_blinn) per material, over the hardware rows that have the figure.
void mark_hardware_front(std::vector<ErrorRuntimeRow>& rows);

// The cos^n table peer (core/fixed/peer_lut.hpp) as hardware, from its table
// bits and multipliers through the target's per-kind fits: the dot product
// (three signed B x B products, their sum), the index (t times E - 1), two
// reads of one table holding every material's E entries, the interpolation
// ((W + 1) x 24 signed) and a register after every block.
// On an FPGA target: its LUT4 and SB_MAC16 by the rules of ice40_resources
// (area_um2 0).
struct PeerEstimate {
  double area_um2 = 0, fmax_mhz = 0;
  int latency_cycles = 0;
  std::optional<Ice40Resources> ice40;
};
PeerEstimate estimate_peer_lut(int entries, int entry_bits, int input_bits, std::size_t tables,
                               const TargetModel& t);

// A whole unit for the scene's materials.
struct UnitCandidate {
  std::string unit;         // its name, the recommendation's "unit"
  std::string description;  // what it is
  std::vector<double> max_err_blinn_by_material;  // scene order
  double max_err_blinn = 0;    // the worst of them, lobe units
  std::string worst_material;
  double area_um2 = 0;
  std::string area_from;       // flow, model, table-bits
  // On an FPGA target (ice40-up5k) area is LUTs and DSPs (area_um2 0): the
  // candidates are compared by their share of an iCE40UP5K, the larger of
  // their LUT4 and SB_MAC16 shares (up5k_share in area_model.hpp).
  std::optional<Ice40Resources> ice40;
  double fmax_mhz = 0;
  double clock_mhz = 0;        // the plan's clock, or its fmax where that is lower
  double frame_ms = 0;         // the scene's frame at that clock, no stall
  bool on_front = false;       // not dominated in (area, max_err_blinn)
  bool meets = false;          // max_err_blinn <= the scene's (false without one)
  bool plan_unit = false;      // the plan's own unit (the one run verilates)
};


struct CandidateOptions {
  std::size_t samples = 4000;  // vector pairs per material, error_runtime's
  double clock_mhz = 0;        // the plan's clock (0: the plan's pipeline clock or model fmax)
  // > 0: the flow measured the plan's unit (area_from "flow").
  double flow_area_um2 = 0, flow_fmax_mhz = 0;
  // error_runtime's pairs per material (ErrorRuntimeOptions::pairs), and the
  // frame's evaluations (0: the scene's width x height x lights).
  std::vector<std::vector<VectorPair>> pairs;
  long long frame_evaluations = 0;
};

// The candidates: the plan's unit at the paper's scale, at the tuned scale
// (when some material is tuned), the scene as a Blinn unit and at the
// minimax scale and as a lut unit (replans(), replan.hpp),
// the estimated table peer only where the lut unit is none; their errors on
// error_runtime's samples, so that they equal its rows'.
// A unit the model refuses for this plan's widths is no candidate: refused
// (when given) gets "unit: why".
std::vector<UnitCandidate> unit_candidates(const Plan& plan, const CandidateOptions& opt = {},
                                           std::vector<std::string>* refused = nullptr);

// What candidates are compared by: area_um2, or on an FPGA target their
// share of an iCE40UP5K.
double cost_of(const UnitCandidate& c);

struct Recommendation {
  std::optional<double> budget;  // the scene's [unit] max_err_blinn
  std::string unit;              // the chosen candidate ("" no candidate)
  std::string reason;
  double area_um2 = 0, max_err_blinn = 0;
  std::optional<Ice40Resources> ice40;  // the chosen one's, on an FPGA target
  bool meets = false;            // false also without a budget (then front lists the choice)
  std::vector<std::string> front;  // the candidates on the front, cheapest first
  std::vector<UnitCandidate> candidates;
  std::vector<std::string> refused;  // units that are no candidate, and why
};

// With a budget: the cheapest (area) candidate within it, or, when none is,
// the closest (least error) with meets false. Without: the front, its
// cheapest end named as unit.
Recommendation recommend(std::vector<UnitCandidate> candidates, std::optional<double> budget);
Recommendation recommend(const Plan& plan, const CandidateOptions& opt = {});

// {unit, reason, area_um2, max_err_blinn, meets, budget_max_err_blinn, front,
// candidates: [{unit, description, max_err_blinn, worst_material, area_um2,
// area_from, fmax_mhz, clock_mhz, frame_ms, on_front, meets}]}
nlohmann::ordered_json recommendation_json(const Recommendation& r);
// A few lines for the screen, the candidates then the choice.
std::string recommendation_text(const Recommendation& r);

// Gnuplot scripts beside error_runtime's: error against area, and against
// the hardware frame time, every hardware point labelled evaluator and
// variant, the front filled.
enum class FrontAxis { area, frame };
void write_hardware_front_gnuplot(std::ostream& os, const std::string& csv_file, const std::string& png_file,
                                  const std::vector<ErrorRuntimeRow>& rows, FrontAxis axis);

}  // namespace lobefx
