#pragma once
// A folder `lobefx vectors` wrote, read back as the unit's input vectors
// (synth --vectors-dir): its manifest (vectors.json) must name this unit
// (unit_hash), and vectors.csv holds `count` rows of input codes. Every
// failure is a std::runtime_error naming the file, line, field, value and
// what is allowed.
#include <string>
#include <vector>

#include "unit_io.hpp"
#include "unit_model.hpp"

namespace lobefx::cli {

std::vector<UnitInput> read_vectors_dir(const std::string& dir, const UnitModel& model);

}  // namespace lobefx::cli
