#pragma once
// Formal equivalence of a pipelined unit to its natural depth (lobefx equiv),
// with Yosys. Both RTL directories are read, flattened and renamed (gold: the
// natural depth, gate: the pipelined unit), each wrapped with out_ready held
// high and its outputs zero unless valid; the gold wrapper delays the
// natural unit's outputs by the cycles the cuts add (the valid bits reset as
// the unit's are), so that both wrappers' outputs are equal on every cycle.
// The proof has two halves, both required:
//   base  `sat -seq L` on their miter: equal outputs for the first L cycles
//         after a reset (L = the pipelined latency + 4);
//   step  equiv_make, equiv_induct -seq L: L equal cycles imply the next one
//         (any state, any inputs; what the pipeline holds is flushed in L).
// Scope: the data path and the valid bits with the output always taken; the
// stall handshake (out_ready low, the skid buffers' second registers) is the
// co-simulation's.
#include <string>
#include <vector>

namespace lobefx::synth {

struct EquivOptions {
  std::string yosys = "yosys";
  int timeout_s = 1800;
};

struct EquivResult {
  bool equivalent = false;
  bool base_holds = false;   // the miter's outputs equal for `depth` cycles after reset
  int equiv_cells = 0;       // output bits compared ($equiv cells)
  int proven = 0;            // of them, proven by the induction step
  std::vector<std::string> unproven;  // "out_y [3]", ...
  int natural_latency = 0, pipelined_latency = 0, depth = 0;
  std::string script, log, work_dir;
  double seconds = 0;
};

// natural_dir, pipelined_dir: emitted RTL directories (emit_rtl_dir) of the
// same unit at its natural depth and pipelined; the wrappers, the script and
// the log go to work_dir. ToolError when Yosys cannot run or stops with an
// error other than the proof's; std::invalid_argument when the two units'
// ports differ (not the same unit).
EquivResult prove_equivalent(const std::string& natural_dir, const std::string& pipelined_dir,
                             const std::string& work_dir, const EquivOptions& opt = {});

}  // namespace lobefx::synth
