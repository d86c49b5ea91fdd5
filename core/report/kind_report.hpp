#pragma once
// The unit kinds' registry, report layer: each kind as a whole unit the
// recommendation weighs (hardware_front.hpp), by the same Lobe as
// core/fixed/unit_kind.hpp's rows.
#include "unit_kind.hpp"

namespace lobefx {

struct KindCandidate {
  // The candidate's name, its error_runtime row's variant and its line;
  // unit nullptr: the kind is the paper's, whose candidates are the plan's
  // unit at its scales (hardware_front.cpp), not a re-planned one.
  const char* unit;
  const char* variant;
  const char* description;
  const char* self;  // "the plan's unit is <self>"
  // The candidates' order: the paper kind's scale variants are 0 (a = 0.95),
  // 1 (tuned) and 3 (minimax).
  int rank;
  // A plan of this kind has no minimax re-plan, and why (nullptr: it has).
  const char* no_minimax;
};

inline constexpr KindCandidate kKindCandidates[] = {
    {nullptr, "", "", "", 0, nullptr},
    {"Blinn", "blinn", "the scene planned as a Blinn unit (lobe = \"blinn\": exact cos^n, no power stage)",
     "a Blinn unit", 2, "the plan's unit is a Blinn unit (no angle scale)"},
    {"lut unit", "lut",
     "the scene planned as a lut unit (lobe = \"lut\": cos^n read from a table per material, interpolated)",
     "a lut unit", 4, nullptr},
};
static_assert(sizeof kKindCandidates / sizeof kKindCandidates[0] == kKindCount, "a candidate row for every kind");

constexpr const KindCandidate& kind_candidate(Lobe l) { return kKindCandidates[static_cast<int>(l)]; }

}  // namespace lobefx
