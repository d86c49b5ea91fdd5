#pragma once
// The one list of the unit's HDL sources: hdl/lobefx.f, one file name per
// line relative to the list's folder, in the order tools read them (the
// generated package, lobefx_cfg_pkg.sv, goes before all of them). Run-time
// verilation, emit-rtl, synthesis and the lint tests all read it through
// here. An emitted RTL folder carries its own lobefx.f, package first.
#include <string>
#include <vector>

namespace lobefx {

inline constexpr const char* kHdlListName = "lobefx.f";

// The absolute paths of the files dir/lobefx.f lists; std::runtime_error
// naming the list, the line and the file when the list or a file is missing.
std::vector<std::string> hdl_sources(const std::string& dir);

// Writes dir/lobefx.f listing `files` (names relative to dir).
void write_hdl_list(const std::string& dir, const std::vector<std::string>& files);

// The folder of the unit's HDL sources: $LOBEFX_HDL_DIR when set (a copy to
// try, e.g. the mutation run's mutants), else this tree's hdl/.
std::string hdl_dir();

}  // namespace lobefx
