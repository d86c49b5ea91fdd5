#pragma once
// The value each stage of the datapath hands to the next (unit_model.hpp's
// names), for a batch of samples: what the RTL's pipeline registers carry
// between its stage modules (hdl/lobefx_top.sv q1/z1, t2, w3/z3, c4, y5), so
// that a scoreboard can compare every stage of every vector, not only y and
// out. The same integers as UnitModel::trace (tested), a block at a time.
#include <cstddef>
#include <cstdint>

#include "unit_io.hpp"

namespace lobefx {

class UnitModel;

// Arrays of the batch's size, one element a sample.
struct StageOutputs {
  std::int64_t* q = nullptr;       // stage 1: q, clamped to the R table's range
  std::uint8_t* zero1 = nullptr;   // stage 1: t_le0 | q_hi
  std::int64_t* theta2 = nullptr;  // stage 2: theta2 (Blinn: l; lut: 0)
  std::int64_t* w = nullptr;       // stage 3: w (0 past the cut; lut: 0)
  std::uint8_t* zero3 = nullptr;   // stage 3: t_le0 | q_hi | cut (lut: 0)
  std::int64_t* c = nullptr;       // stage 4: c (Blinn: the exp stage's 2^-f; lut: 0)
  // y and out (stages 5, lut: 2, and 6; out 0 without the normalise stage);
  // both null: not computed (eval_batch gives them, faster).
  std::int64_t* y = nullptr;
  std::int64_t* out = nullptr;
};

// Every sample's stage outputs. Codes, materials and per-pixel n codes as
// eval_batch takes them (DomainError naming the first bad one, as eval does).
void stage_outputs_batch(const UnitModel& m, const InputBatch& b, const StageOutputs& s);

}  // namespace lobefx
