#pragma once
// What a verilated top offers, read from the headers Verilator writes: the
// unit's contract (lobefx_top's ports with the package's widths) and
// whether lobefx_top's stage signals are there for the stage probe.
#include <filesystem>
#include <string>

#include "unit_model.hpp"

namespace lobefx::cosim {

// std::runtime_error naming the port that is missing, of another direction
// or width, or not lobefx_top's. header: the verilated model's <prefix>.h.
void check_top_ports(const UnitModel& m, const std::string& top, const std::filesystem::path& header);
// Whether the verilated root (<prefix>___024root.h) has lobefx_top's stage
// signals (public_flat_rd) under the top's name.
bool has_stage_signals(const std::filesystem::path& root_header, const std::string& top);

}  // namespace lobefx::cosim
