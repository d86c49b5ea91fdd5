#pragma once
// A plan: the unit built for one scene and nothing more. Derived from the
// scene's materials and accuracy target; its UnitConfig drives both the C++
// model and the RTL.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cost_model.hpp"
#include "error_bound.hpp"
#include "models.hpp"
#include "quant_error.hpp"
#include "scene.hpp"
#include "timing_model.hpp"
#include "unit_config.hpp"

namespace lobefx {

// A scene the unit cannot be built for (names the material and the reason).
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Work stopped on request (PlanOptions::cancelled and the like): not an error
// of the scene.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

struct PlannedMaterial {
  std::string name;
  double n = 0;
  int k = 0;
  bool k_auto = false;        // k chosen here as the smallest meeting max_delta
  double model_max_delta = 0; // F(a) vs Blinn, max over the epicenter zone
  bool normalise = true;
  double gran = 0;            // cutoff angle, radians
  double q_max = 0;           // largest q = |N-H|^2 that reaches a non-zero output
  // Per-pixel n (a gloss map): n in [n_lo, n] arrives with each pixel; gran
  // and q_max are those of n_lo (the widest lobe); fit_max_rel is the
  // relative error of the unit's linear coef over the range.
  bool per_pixel = false;
  double n_lo = 0;
  double fit_max_rel = 0;
  // The angle scale a of its lobe F(a): the scene's number (the paper's 0.95
  // by default) or the fit scale_fit names ("minimax", "epicenter"), found
  // here for its k (per pixel: over its n range). max_err_blinn is F(a)'s
  // largest |F(a) - cos^n| over the whole lobe (per pixel: over the range),
  // max_err_blinn_paper the same at a = 0.95: what the scale buys.
  double scale = kModA;
  std::string scale_fit;
  double max_err_blinn = 0, max_err_blinn_paper = 0;
  MaterialSpec spec() const { return {n, k, normalise, per_pixel, per_pixel ? n_lo : n, scale}; }
};

struct StageDecision {
  std::string stage;
  bool kept = true;
  std::string why;
};

struct WidthTrial {
  int input_bits, guard_bits, r_addr_bits, c_addr_bits;
  double datapath_max_ulp, arith_max_ulp, e2e_max_ulp;
  bool meets;
};

// A material whose end-to-end error (against F_mod of the exact vectors) is
// more than kWarnFactor x accuracy_ulps: the plan cannot serve its purpose
// for it (with the input width free and no input up to 30 bits within the
// search's goal of 2 x accuracy_ulps end to end: more than the goal). The error's cause and the cheapest change of the scene that brings
// it within 2 x accuracy_ulps (what the width search asks of a free input
// width), both measured with the model, not guessed.
inline constexpr double kWarnFactor = 4;
struct PlanWarning {
  std::string material;
  double e2e_max_ulp = 0;   // at the plan's widths (its confirmation samples)
  double limit_ulp = 0;     // kWarnFactor x accuracy_ulps (or the goal, as above)
  std::string cause;        // the input width, dot mode's length error, or both
  std::string fix;          // the change as scene keys with its figure ("" none found)
  // The fix's figures: angle and input_bits of the scene that meets it, and
  // its end-to-end error (fix_input_bits 0: no input_bits <= 30 does; then
  // the least error found and its mode).
  std::string fix_angle;
  int fix_input_bits = 0;
  double fix_e2e_max_ulp = 0;
  double goal_ulp = 0;      // what the fix meets: 2 x accuracy_ulps
  double range_ulp = 0;     // the output's whole range, 2^output_bits ulp
  std::string text() const; // one line: material, figure, cause, fix
};

struct Plan {
  Scene scene;
  UnitConfig cfg;                 // materials in scene order
  std::vector<PlannedMaterial> materials;
  std::vector<StageDecision> stages;
  double q_max = 0;               // over all materials
  int guard_bits = 0;             // internal fraction bits beyond output_bits
  std::vector<WidthTrial> trials; // the width search, in order tried
  std::vector<QuantStats> stats;  // per material, at the chosen widths
  // Per material, at the chosen widths: the bounds over every q code
  // (error_bound.hpp); empty unless PlanOptions::bounds.
  std::vector<ErrorBound> bounds;
  UnitCost cost;
  // The pipeline cut to the scene's clock_mhz (none: the natural depth) and
  // the delay and area model's estimate of the unit on the scene's target.
  std::optional<PipelinePlan> pipeline;
  TimingEstimate timing;
  std::vector<PlanWarning> warnings;  // materials the plan does not serve
};

struct PlanOptions {
  std::size_t samples = 2000;  // per material and width trial
  std::uint64_t seed = 1;      // the search's; seed + 1 for the confirmation
  // Polled between width trials; true stops the plan with Cancelled.
  std::function<bool()> cancelled = nullptr;
  bool warnings = true;  // false: no warnings measured (a plan made to check a fix)
  // The error bounds over every q code (Plan::bounds; empty when off): what
  // `plan` and `run` report, left out where only the unit is wanted.
  bool bounds = false;
  // A per-pixel material whose n range spans more codes than this has no
  // bound in the plan (ErrorBound::not_computed says so): each n code is a
  // scan of its own, and a texture's range can hold 10^5 and more.
  std::uint64_t bound_max_n_codes = 4096;
};
// The chosen widths are confirmed on this many times opt.samples, fresh samples.
inline constexpr std::size_t kConfirmFactor = 8;

// Smallest k in 1..15 (k < n, 0.95 n >= k) whose max epicenter delta of F_mod
// is <= max_delta; PlanError if none is.
int auto_k(double n, double max_delta, const std::string& material);

// Internal widths for output_bits fraction bits and `guard` more inside, sized
// so that s2 up to 0.95 n_max does not eat the guard (DESIGN.md section 2).
// s2_max: the largest s2 = a n / k of the materials (0: 0.95 n_max).
UnitConfig sized_config(int output_bits, int guard, int input_bits, AngleMode mode, int k_max,
                        bool normalise, double n_max, double coef_max, double s2_max = 0,
                        Lobe lobe = Lobe::fmod);

Plan derive_plan(const Scene& scene, const PlanOptions& opt = {});

}  // namespace lobefx
