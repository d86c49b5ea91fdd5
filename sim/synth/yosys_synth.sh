#!/usr/bin/env bash
# yosys_synth.sh PKG SV...: Yosys `synth` of lobefx_top; fails on any warning,
# on a latch, or on a problem `check` finds. Prints the cell statistics.
set -euo pipefail
log=$(mktemp)
trap 'rm -f "$log"' EXIT
yosys -q -l "$log" -p "read_verilog -sv $*; synth -top lobefx_top; check -assert; select -assert-none t:\$dlatch t:\$adlatch t:\$_DLATCH_* t:\$_DLATCHSR_*; tee -o /dev/stdout stat -top lobefx_top" >/dev/null
if grep -qi "warning" "$log"; then
  grep -i "warning" "$log" >&2
  echo "yosys_synth: warnings" >&2
  exit 1
fi
sed -n "/=== design hierarchy ===/,\$p" "$log" | grep -E "Number of cells|\\\$_DFF|Chip area" | head -20
echo "yosys_synth: clean (no warnings, no latches)"
