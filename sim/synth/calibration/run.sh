#!/usr/bin/env bash
# run.sh [CASES_FILE] : regenerate the osu018 calibration table.
#   Each line of CASES_FILE: KIND P1 [P2 [P3]]  (see gen.py); default cases.txt.
#   For each case: gen.py -> map.sh (ABC flavour $FLAVOUR, default nfbuf, -D $DPS ps)
#   -> sta.tcl; appends one CSV row to $OUTCSV (default calibration/cal.csv):
#   kind,p1,p2,p3,delay_ns,area_um2,dff,comb_area_um2,cells,syn_wall_s,syn_user_s,sta_wall_s
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd); R12=$HERE
CASES=${1:-$HERE/cases.txt}
FLAVOUR=${FLAVOUR:-nfbuf}; DPS=${DPS:-1000}   # NB: not $ABC: yosys runs $ABC as the abc executable
OUTCSV=${OUTCSV:-$HERE/cal.csv}
WORK=${WORK:-$HERE/work}
[ -f "$OUTCSV" ] || echo "kind,p1,p2,p3,abc,delay_ns,area_um2,dff,comb_area_um2,cells,syn_wall_s,syn_user_s,sta_wall_s" > "$OUTCSV"
grep -v '^#' "$CASES" | while read -r kind a b c; do
  [ -z "$kind" ] && continue
  name="${kind}_${a}${b:+_$b}${c:+_$c}_$FLAVOUR"
  d="$WORK/$name"; mkdir -p "$d"
  python3 "$HERE/gen.py" $kind $a $b $c "$d"
  "$R12/map.sh" cal_top "$d" $FLAVOUR $DPS -- "$d/cal.v" > /dev/null
  read sw su < <(awk '{print $2, $5}' "$d/time.txt")
  s0=$(date +%s.%N)
  NET="$d/net.v" TOP=cal_top PERIOD=10 PATHS=0 nice -n 19 sta -no_init -no_splash -exit "$R12/sta.tcl" > "$d/sta.txt" 2>&1
  s1=$(date +%s.%N)
  dly=$(awk '/^min_period/{print $2}' "$d/sta.txt")
  area=$(awk '/Chip area/{print $NF}' "$d/stat.txt" | tail -1)
  dff=$(awk '$1=="DFFPOSX1"{print $2}' "$d/stat.txt" | tail -1); dff=${dff:-0}
  cells=$(awk '/Number of cells/{print $NF}' "$d/stat.txt" | tail -1)
  comb=$(python3 -c "print($area - 96*$dff)")
  stw=$(python3 -c "print(round($s1 - $s0, 2))")
  echo "$kind,$a,${b},${c},$FLAVOUR,$dly,$area,$dff,$comb,$cells,$sw,$su,$stw" | tee -a "$OUTCSV"
done
