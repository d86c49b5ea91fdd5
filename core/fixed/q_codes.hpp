#pragma once
// Input codes aimed at a stage-1 value (the tools of the directed vectors,
// edge_vectors.hpp): every later stage is a function of q (and the material,
// and a per-pixel n code), so a vector aimed at any stage value is a q code
// and codes that give it. Each answer is confirmed with UnitModel::trace.
#include <cstdint>
#include <optional>
#include <utility>

#include "unit_io.hpp"

namespace lobefx {

class UnitModel;

// The q_full range that rounds to the q code q (before saturation; empty,
// lo > hi, when none does).
std::pair<std::int64_t, std::int64_t> q_full_window(const UnitModel& m, std::int64_t q);
// Input codes whose q_full lies in [lo, hi] (none when not found). Chord
// mode: q_full = d0^2 + d1^2 + d2^2 with d_i = N_i - H_i, a greedy sum of
// three squares first, then exact sums for values in the window; dot mode: N = (max, max, 1), H aimed at N.H exactly.
std::optional<InputCodes> codes_for_q_full(const UnitModel& m, std::int64_t lo, std::int64_t hi);
// Dot mode: codes with N.H == p exactly (2F fraction bits), N = (max, max, 1).
std::optional<InputCodes> dot_codes_for_p(const UnitModel& m, std::int64_t p);
// Codes for the q code q itself, with q_full < 2 (t_le0 low).
std::optional<InputCodes> codes_for_q(const UnitModel& m, std::int64_t q);

}  // namespace lobefx
