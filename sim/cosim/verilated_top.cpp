#include "verilated_top.hpp"

#include <cctype>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "rtl_emit.hpp"
#include "tool_run.hpp"

namespace lobefx::cosim {
namespace {

namespace fs = std::filesystem;

// The ports of a verilated model as its header declares them:
// VL_IN8(&name,msb,lsb); ... VL_OUT64(&name,msb,lsb);
struct Port {
  bool input = false;
  int width = 0;
};
std::map<std::string, Port> verilated_ports(const fs::path& header) {
  std::map<std::string, Port> ports;
  std::ifstream f(header);
  for (std::string line; std::getline(f, line);) {
    const auto a = line.find("VL_IN"), b = line.find("VL_OUT");
    const auto at = a != std::string::npos ? a : b;
    if (at == std::string::npos) continue;
    const auto amp = line.find("(&", at), c1 = line.find(',', at), c2 = line.find(',', c1 + 1),
               close = line.find(')', at);
    if (amp == std::string::npos || c1 == std::string::npos || c2 == std::string::npos || close == std::string::npos)
      continue;
    try {
      const int msb = std::stoi(line.substr(c1 + 1, c2 - c1 - 1)), lsb = std::stoi(line.substr(c2 + 1, close - c2 - 1));
      ports[line.substr(amp + 2, c1 - amp - 2)] = Port{a != std::string::npos, msb - lsb + 1};
    } catch (const std::exception&) {
      continue;
    }
  }
  return ports;
}


}  // namespace

void check_top_ports(const UnitModel& m, const std::string& top, const fs::path& header) {
  const UnitConfig& c = m.config();
  const int b = c.input_bits, mw = rtl_material_index_bits(m.materials().size());
  const int nw = c.per_pixel_n ? c.n_fmt().width : 1;
  const std::vector<std::tuple<const char*, bool, int, const char*>> want = {
      {"clk", true, 1, "1"},          {"rst", true, 1, "1"},           {"in_valid", true, 1, "1"},
      {"in_ready", false, 1, "1"},    {"in_nx", true, b, "B"},         {"in_ny", true, b, "B"},
      {"in_nz", true, b, "B"},        {"in_hx", true, b, "B"},         {"in_hy", true, b, "B"},
      {"in_hz", true, b, "B"},        {"in_mat", true, mw, "MAT_IDX_W"}, {"in_n", true, nw, "N_W"},
      {"out_valid", false, 1, "1"},   {"out_ready", true, 1, "1"},     {"out_y", false, m.shape().y_w, "Y_W"},
      {"out_val", false, m.shape().out_w, "OUT_W"}};
  const auto got = verilated_ports(header);
  const std::string contract = " (the unit's contract is lobefx_top's ports, hdl/README.md)";
  for (const auto& [name, input, width, what] : want) {
    const auto it = got.find(name);
    const std::string expect = std::string(input ? "input" : "output") + " of " + std::to_string(width) +
                               " bit" + (width > 1 ? "s" : "") + (std::string(what) != "1" ? std::string(" (lobefx_cfg_pkg::") + what + ")" : "");
    if (it == got.end()) throw std::runtime_error(top + " has no port " + name + ", an " + expect + contract);
    if (it->second.input != input || it->second.width != width)
      throw std::runtime_error(top + ": port " + name + " is an " + (it->second.input ? "input" : "output") + " of " +
                               std::to_string(it->second.width) + " bits; it must be an " + expect + contract);
  }
  for (const auto& [name, p] : got) {
    bool known = false;
    for (const auto& w : want) known = known || name == std::get<0>(w);
    if (!known) throw std::runtime_error(top + " has a port " + name + " that lobefx_top has not" + contract);
  }
}

bool has_stage_signals(const fs::path& root_header, const std::string& top) {
  const std::string text = read_file(root_header);
  for (const char* sig : {"v1", "r1", "z1", "q1", "v2", "r2", "t2", "v3", "r3", "z3", "w3", "v4", "r4", "c4", "v5",
                          "r5", "y5"}) {
    const std::string name = top + "__DOT__" + sig;
    bool found = false;
    for (auto at = text.find(name); at != std::string::npos && !found; at = text.find(name, at + 1)) {
      const char after = at + name.size() < text.size() ? text[at + name.size()] : ' ';
      found = !(std::isalnum(static_cast<unsigned char>(after)) || after == '_');
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace lobefx::cosim
