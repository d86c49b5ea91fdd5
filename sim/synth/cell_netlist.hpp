#pragma once
// The leaf cells of a structural netlist as Yosys writes it (write_verilog
// -noattr after mapping onto a liberty library): modules with named port
// connections, escaped identifiers, bit selects. The hierarchy is expanded
// from the top: a cell is an instance whose type is not a module of the
// file. Each cell keeps its instance path (for OpenSTA: joined by '/') and,
// per pin, the net it is wired to in its own module (for a simulator's
// waveform, whose scopes are the same instance path).
#include <string>
#include <utility>
#include <vector>

namespace lobefx::synth {

// One bit of a module's wire or port: name[bit], or name when bit < 0. A
// constant (1'b0, 1'b1) has an empty name and its value in bit.
struct NetBit {
  std::string name;
  int bit = -1;
  bool constant() const { return name.empty(); }
};

struct NetlistCell {
  std::vector<std::string> path;  // instance names from the top's children to the cell's own (escapes dropped)
  std::string type;               // the library cell
  std::vector<std::pair<std::string, NetBit>> pins;  // as connected, in order
  std::string full_name() const;  // path joined by '/', as OpenSTA names it
  const NetBit* pin(const std::string& name) const;
};

struct CellNetlist {
  std::string file, top;
  std::vector<NetlistCell> cells;  // every leaf, in file order per module
};

// std::runtime_error naming the file and line for what it does not read
// (a multi-bit expression on a cell pin, an unknown top, a syntax error).
CellNetlist read_cell_netlist(const std::string& file, const std::string& top);

}  // namespace lobefx::synth
