#pragma once
// The plan's unit on an asset's frame (core/frame/frame_build.hpp): every
// evaluation through the bit-accurate model's batch path (eval_batch), beside
// Blinn cos^n and the unit's own lobe in double (F(a) at the material's
// scale and k, or cos^n for a Blinn or lut unit) of the exact N and H.
// The quantization error on the frame's own pairs is |y - lobe| in output
// ulps (2^-y_frac), the end-to-end kind of quant_error.hpp.
#include <cstdint>
#include <string>
#include <vector>

#include "frame_build.hpp"
#include "plan.hpp"
#include "quant_error.hpp"
#include "unit_model.hpp"

namespace lobefx {

struct FrameValues {
  std::vector<std::int64_t> y;       // the unit's y codes, by evaluation
  std::vector<double> blinn, lobe;   // cos^n, and the unit's lobe in double
};

// The n input of the unit for evaluation e: its n's code for a per-pixel material, else 0.
std::int64_t frame_n_code(const UnitModel& unit, const Frame& frame, std::size_t e);
FrameValues evaluate_frame(const Plan& plan, const UnitModel& unit, const Frame& frame);

// Per material (scene order), then "(all)": over the frame's evaluations.
struct FrameQuant {
  std::string material;
  std::size_t evaluations = 0;
  double max_ulp = 0, p999_ulp = 0, mean_ulp = 0;  // |y - lobe| in output ulps
};
std::vector<FrameQuant> frame_quant(const Plan& plan, const Frame& frame, const FrameValues& v);

// What error against run time and the recommendation judge each material
// on: up to `count` of the frame's (N, H) for its pixels, those within its
// lobe at the row's n (the angle below 1.05 times F(a)'s cutoff, or for a
// Blinn or lut unit where cos^n rounds to zero), evenly spread over the
// angle. Empty where none is (not in the frame, or no pixel within the
// lobe, as a narrow one can be): that material is judged on lobe_samples.
// in_lobe (if given): per material, how many of its pairs are within its lobe.
std::vector<std::vector<VectorPair>> frame_samples(const Plan& plan, const Frame& frame, std::size_t count,
                                                   std::vector<std::size_t>* in_lobe = nullptr);

}  // namespace lobefx
