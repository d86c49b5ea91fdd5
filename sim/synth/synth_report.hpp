#pragma once
// Synthesis of an emitted RTL directory (lobefx emit-rtl) with Yosys, and
// place-and-route with nextpnr-ice40 where the design fits:
//   coarse   proc/flatten/opt/wreduce/memory -nomap -nordff: the $mul cells with their
//            real operand widths, the $mem_v2 tables (ROMs from $readmemh),
//            the flip-flop bits;
//   ice40    synth_ice40 -dsp -abc9 -device u of lobefx_top (kept as its own module inside a
//            pin wrapper, so its counts are the unit's alone): SB_LUT4,
//            SB_CARRY, flip-flops, SB_MAC16, SB_RAM40_4K;
//   pnr      nextpnr-ice40 on an iCE40UP5K (sg48) when the counts fit it:
//            the maximum frequency of clk and the utilisation (--opt-timing,
//            --freq at the clock asked for). ABC9 maps the LUTs by the UP5K's
//            delays: narrow at every cut 44.98 MHz with ABC, 54.64 with ABC9.
// Why UP5K: the unit is a chain of 10-12 multipliers, and the UP5K is the
// iCE40 with DSPs (8 SB_MAC16); the HX8K has 7680 LUTs but no DSP, so every
// multiplier would be built from LUTs. The unit has 6B + 30 or so I/O pins,
// more than either package offers for B = 24 on the UP5K (39 I/O): the pin
// wrapper (lobefx_synth_wrap, 4 pins) loads the inputs from a shift register
// and shifts the outputs out, so that timing is the unit's registered paths.
// Files (scripts, logs, JSON) are written into work_dir.
#include <map>
#include <string>
#include <vector>

#include "tool.hpp"

namespace lobefx::synth {

struct SynthOptions {
  std::string yosys = "yosys";
  std::string nextpnr = "nextpnr-ice40";
  bool ice40 = true;           // false: the coarse count only (no synth_ice40, no pnr)
  bool pnr = true;
  int seed = 1;               // nextpnr --seed: a repeatable placement
  double freq_mhz = 0;        // nextpnr --freq (the clock the unit was pipelined to); 0: nextpnr's 12 MHz
  int yosys_timeout_s = 1800;
  int pnr_timeout_s = 900;
};

struct YosysMul {
  int a_bits = 0, b_bits = 0;
  bool is_signed = false;
  std::string src;  // the RTL line it came from
};

struct YosysMem {
  std::string name, src;
  long long size = 0, width = 0;
  long long bits() const { return size * width; }
};

struct CoarseCount {
  std::vector<YosysMul> multipliers;
  std::vector<YosysMem> memories;
  long long register_bits = 0;  // sum of the widths of the flip-flop cells
  long long table_bits() const;
};

struct Ice40Count {
  long long lut4 = 0, carry = 0, dff = 0, mac16 = 0, ram40 = 0;
  // SB_MAC16 with no register packed (its CLK tied off): nextpnr-ice40 times
  // them in a clock of their own, so the paths through them are not in
  // clk's fmax.
  long long mac16_unclocked = 0;
  std::map<std::string, long long> cells;  // every cell type of lobefx_top
};

struct Ice40Device {
  std::string name, package;  // nextpnr --NAME --package PACKAGE
  long long luts, dsps, brams;
};
const Ice40Device& up5k();

struct PnrResult {
  // "placed", "does_not_fit" (counts over the device: see reason), "timeout",
  // "skipped" (--no-pnr)
  std::string status = "skipped";
  std::string device, package, reason, log, report;
  double fmax_mhz = 0;  // of clk, as nextpnr reports it
  long long lc_used = 0, lc_available = 0, dsp_used = 0, dsp_available = 0;
  long long ram_used = 0, ram_available = 0, io_used = 0;
};

struct SynthReport {
  std::string rtl_dir, work_dir;
  CoarseCount coarse;
  Ice40Count ice40;
  PnrResult pnr;
};

// The RTL sources of an emitted directory as its lobefx.f lists them,
// package first; std::runtime_error naming the directory and the list when
// it is not one.
std::vector<std::string> rtl_sources(const std::string& rtl_dir);

SynthReport synthesise(const std::string& rtl_dir, const std::string& work_dir,
                       const SynthOptions& opt = {});

}  // namespace lobefx::synth
