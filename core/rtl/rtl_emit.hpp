#pragma once
// The RTL side of a UnitConfig: the generated SystemVerilog package and the
// $readmemh files the synthesizable unit (hdl/) is built from. The RTL never
// recomputes a constant: every width, shift, switch, W_CUT, table size and
// the material count come from lobefx_cfg_pkg.sv, and the R table, the C
// table and the material constants from the .memh files written here, all
// from one UnitConfig and the UnitModel built from it.
//
// The named configurations are in named_configs.hpp.
#include <string>
#include <string_view>
#include <vector>

#include "hdl_files.hpp"
#include "named_configs.hpp"
#include "unit_config.hpp"
#include "unit_model.hpp"

namespace lobefx {

// Width of the top's material index port: max(1, ceil(log2(materials))).
int rtl_material_index_bits(std::size_t materials);

struct RtlFiles {
  std::string package;   // lobefx_cfg_pkg.sv
  std::string r_memh;    // lobefx_r.memh
  std::string c_memh;    // lobefx_c.memh
  std::string mat_memh;  // lobefx_mat.memh
};

// v as a SystemVerilog string literal, quotes included: '"' and '\\'
// escaped, every byte outside printable ASCII (a newline, UTF-8) as \ooo, so
// that any path reads back as itself in every tool.
std::string sv_string_literal(std::string_view v);

// Text of the package; the .memh paths are written into it as string
// literals (give absolute paths: Verilator reads them at run time, Yosys at
// elaboration).
std::string rtl_package_text(const UnitModel& model, const std::string& config_name,
                             const RtlFiles& paths);

// Writes the package and the three .memh files into dir (created if missing),
// with absolute paths; returns the paths written.
RtlFiles emit_rtl(const UnitModel& model, const std::string& config_name,
                  const std::string& dir);

// The unit's whole RTL in dir, ready for any tool: emit_rtl's files, a copy
// of every source hdl_dir's lobefx.f lists (hdl_files.hpp), and dir's own
// lobefx.f naming the package first, then those sources.
RtlFiles emit_rtl_dir(const UnitModel& model, const std::string& config_name, const std::string& dir,
                      const std::string& hdl_dir);

}  // namespace lobefx
