#pragma once
// What the gate-level and power flows need from a liberty file: per cell its
// pins (direction, function, input capacitance, clock flag, whether it has
// internal power), its leakage and whether it is sequential; per library its
// nominal voltage. A plain reader of the liberty group syntax
//   name : value ;      name (args) ;      name (args) { ... }
// with /* */ comments and backslash line continuations; everything else in
// the file (tables, timing groups) is skipped over.
#include <map>
#include <string>
#include <vector>

namespace lobefx::synth {

struct LibertyPin {
  std::string name;
  std::string direction;  // input | output | inout | internal
  std::string function;   // "" when the pin has none
  double capacitance = 0;       // in the library's capacitive_load_unit
  double rise_capacitance = 0;  // capacitance when the file gives none
  bool clock = false;
  bool internal_power = false;  // an internal_power group on the pin
};

struct LibertyCell {
  std::string name;
  double area = 0;
  double leakage = 0;  // cell_leakage_power, in leakage_power_unit
  bool sequential = false;  // an ff or latch group
  std::map<std::string, LibertyPin> pins;
  std::vector<std::string> outputs() const;  // pin names with direction output, by name
};

struct Liberty {
  std::string file, name;
  double nom_voltage = 0;           // V (voltage_unit "1V" is required)
  double capacitance_unit_pf = 0;   // capacitive_load_unit in pF
  std::map<std::string, LibertyCell> cells;
  // The cell, or std::runtime_error naming it and the file.
  const LibertyCell& cell(const std::string& name) const;
};

// std::runtime_error naming the file and line on a syntax error or a file
// that cannot be read.
Liberty read_liberty(const std::string& file);

}  // namespace lobefx::synth
