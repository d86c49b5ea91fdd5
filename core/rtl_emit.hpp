#pragma once
// The RTL side of a UnitConfig: the generated SystemVerilog package and the
// $readmemh files the synthesizable unit (hdl/) is built from. The RTL never
// recomputes a constant: every width, shift, switch, W_CUT, table size and
// the material count come from lobefx_cfg_pkg.sv, and the R table, the C
// table and the material constants from the .memh files written here, all
// from one UnitConfig and the UnitModel built from it.
//
// Named configurations (rtl_config()):
//   default  default_config() (B = 24, chord, k_max 5, normalise on) plus the
//            material (300, 4), so that every k in 1..k_max is present.
//   narrow   B = 4, chord, k_max 3, normalise on, small widths: every input
//            code (2^24 vectors per material) can be swept; one material sits
//            just below 2^coef_int so that the normalise stage saturates.
//   minimal  B = 16, dot mode, k_max 2, no normalise stage.
#include <string>
#include <vector>

#include "unit_config.hpp"
#include "unit_model.hpp"

namespace lobefx {

// The names rtl_config() accepts, in a fixed order.
const std::vector<std::string>& rtl_config_names();
// The UnitConfig of a named configuration (DomainError for an unknown name).
UnitConfig rtl_config(const std::string& name);

// Pipeline depth of the RTL (hdl/lobefx_top.sv) for cfg: register stages
// 1 (q) + 1 (theta2) + 1 (w) + 1 (c) + max(1, k_max - 1) (power) + normalise.
int rtl_latency(const UnitConfig& cfg);

// Width of the top's material index port: max(1, ceil(log2(materials))).
int rtl_material_index_bits(std::size_t materials);

struct RtlFiles {
  std::string package;   // lobefx_cfg_pkg.sv
  std::string r_memh;    // lobefx_r.memh
  std::string c_memh;    // lobefx_c.memh
  std::string mat_memh;  // lobefx_mat.memh
};

// Text of the package; the .memh paths are written into it verbatim (give
// absolute paths: Verilator reads them at run time, Yosys at elaboration).
std::string rtl_package_text(const UnitModel& model, const std::string& config_name,
                             const RtlFiles& paths);

// Writes the package and the three .memh files into dir (created if missing),
// with absolute paths; returns the paths written.
RtlFiles emit_rtl(const UnitModel& model, const std::string& config_name,
                  const std::string& dir);

}  // namespace lobefx
