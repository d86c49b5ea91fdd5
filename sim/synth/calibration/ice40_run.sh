#!/usr/bin/env bash
# ice40_run.sh LOBEFX [OUTCSV]: regenerate the iCE40UP5K calibration points
# (ice40_cal.csv) of the ice40-up5k delay model (core/rtl/timing_model.cpp).
#   Each case of ice40_cases.txt is narrow's RTL (lobefx emit-rtl --config
#   narrow) with its lobefx_cfg_pkg.sv cut parameters (CUT_*, OUT_*: 0 wire,
#   1 register, 2 skid buffer) set as the case lists, through the flow of
#   sim/synth/synth_report.cpp: synth_ice40 -dsp -abc9 -device u, then
#   nextpnr-ice40 --up5k --package sg48 --seed 1 --opt-timing --freq 50 on
#   the 4-pin wrapper. One CSV row per case: the counts, nextpnr's fmax of
#   clk, its critical path (ns, first and last cell), and the SB_MAC16 whose
#   clock is tied off (timed apart from clk by nextpnr). The committed CSV
#   also has every_cut under two other nextpnr flag sets (the flags column),
#   run by hand the same way. About 1-4 minutes a case (10 s on the merged
#   RTL). CASES=file takes other cases, SEEDS="1 2 3" other nextpnr seeds
#   (one row per case and seed; the seed in the nextpnr column past 1).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
LOBEFX=$(realpath "$1"); OUTCSV=${2:-$HERE/ice40_cal.csv}
WORK=${WORK:-$HERE/work-ice40}
mkdir -p "$WORK"; rm -rf "$WORK/rtl"
"$LOBEFX" emit-rtl --config narrow --out "$WORK/rtl" > /dev/null
# The pin wrapper is the one synth_report.cpp writes: take it from a run.
"$LOBEFX" synth --config narrow --no-pnr --out "$WORK/wrap" > /dev/null
echo "case,lut4,carry,dff,mac16,mac16_unclocked,fmax_mhz,critical_ns,from,to,nextpnr" > "$OUTCSV"
CASES=${CASES:-$HERE/ice40_cases.txt}; SEEDS=${SEEDS:-1}
grep -v '^#' "$CASES" | while read -r name params; do
  [ -z "$name" ] && continue
  d="$WORK/$name"; rm -rf "$d"; mkdir -p "$d"
  cp "$WORK/rtl"/*.sv "$WORK/rtl"/*.memh "$d/"; cp "$WORK/wrap/synth/lobefx_synth_wrap.sv" "$d/"
  for kv in $params; do
    sed -i -E "s/(localparam int ${kv%%=*} = )[0-9]+;/\1${kv#*=};/" "$d/lobefx_cfg_pkg.sv"
  done
  files=$(sed -n 's/^\(lobefx_[a-z_]*\.sv\)$/\1/p' "$WORK/rtl/lobefx.f" | sed "s|^|$d/|" | tr '\n' ' ')
  printf 'read_verilog -sv %s %s\nhierarchy -check -top lobefx_synth_wrap\nsetattr -mod -set keep_hierarchy 1 lobefx_top\nsynth_ice40 -dsp -abc9 -device u -top lobefx_synth_wrap -json %s\ntee -q -o %s stat -json\n' \
    "$files" "$d/lobefx_synth_wrap.sv" "$d/ice40.json" "$d/stat.json" > "$d/ice40.ys"
  nice yosys -q -l "$d/ice40.log" -s "$d/ice40.ys" > /dev/null
  for seed in $SEEDS; do
  nice nextpnr-ice40 --up5k --package sg48 --json "$d/ice40.json" --pcf-allow-unconstrained --timing-allow-fail \
    --opt-timing --freq 50 --seed "$seed" --report "$d/pnr.json" -l "$d/pnr.log" -q > /dev/null 2>&1
  python3 - "$name" "$d" "$seed" >> "$OUTCSV" <<'EOP'
import json, sys
name, d, seed = sys.argv[1], sys.argv[2], sys.argv[3]
st = json.load(open(d + "/stat.json"))["modules"]
c = next(v["num_cells_by_type"] for k, v in st.items() if "lobefx_top" in k)
nl = json.load(open(d + "/ice40.json"))["modules"]["lobefx_top"]["cells"]
unclk = sum(1 for x in nl.values() if x["type"] == "SB_MAC16" and isinstance(x["connections"]["CLK"][0], str))
r = json.load(open(d + "/pnr.json"))
fmax = next(v["achieved"] for k, v in r["fmax"].items() if k.startswith("clk"))
cp = next(p for p in r["critical_paths"] if p["from"].startswith("posedge clk") and p["to"].startswith("posedge clk"))
steps = cp["path"]
tot = sum(s["delay"] for s in steps)
print(f'{name},{c.get("SB_LUT4",0)},{c.get("SB_CARRY",0)},{sum(v for k,v in c.items() if k.startswith("SB_DFF"))},'
      f'{c.get("SB_MAC16",0)},{unclk},{fmax:.2f},{tot:.2f},{steps[0]["from"]["cell"].split("_SB_")[0]},{steps[-1]["to"]["cell"].split("_SB_")[0]},--opt-timing --freq 50' + ('' if seed == '1' else f' --seed {seed}'))
EOP
  tail -1 "$OUTCSV"
  done
done
