#!/bin/bash
# sim/tb/lobefx_tb.sv on a unit's golden vectors under one simulator:
#   tb_sim_test.sh LOBEFX TB SIM TOOL WORKDIR expect=pass|fail UNIT-FLAGS...
# SIM is icarus (TOOL: iverilog; vvp beside it) or verilator (TOOL: verilator).
# The unit's RTL comes from lobefx emit-rtl; with expect=fail, the unit's
# roundings are changed first, and the bench must report a mismatch and exit
# non-zero. The vectors: the directed corners and 2000 random ones.
set -eu
LOBEFX=$1 TB=$2 SIM=$3 TOOL=$4 WORK=$5 EXPECT=$6
shift 6
rm -rf "$WORK" && mkdir -p "$WORK"
"$LOBEFX" emit-rtl "$@" --out "$WORK/rtl" > /dev/null
if [ "$EXPECT" = fail ]; then
  # every rounding of the unit (lobefx_round) half-up <-> truncating
  f="$WORK/rtl/lobefx_round.sv"
  grep -q 'HALF = HALF_UP ?' "$f"
  sed -i 's/HALF = HALF_UP ?/HALF = !HALF_UP ?/' "$f"
fi
"$LOBEFX" vectors "$@" --count 2000 --seed 11 --directed --out "$WORK/vec" > /dev/null
COUNT=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["count"])' "$WORK/vec/vectors.json")
SOURCES=()
while read -r f; do [ -n "$f" ] && SOURCES+=("$WORK/rtl/$f"); done < "$WORK/rtl/lobefx.f"
set +e
case $SIM in
  icarus)
    "$TOOL" -g2012 -s lobefx_tb "-Plobefx_tb.COUNT=$COUNT" -o "$WORK/tb.vvp" "${SOURCES[@]}" "$TB" || exit 2
    "$(dirname "$TOOL")/vvp" -n "$WORK/tb.vvp" "+vectors=$WORK/vec" +seed=5 > "$WORK/run.log" 2>&1
    rc=$? ;;
  verilator)
    "$TOOL" --binary --timing -j 2 "-GCOUNT=$COUNT" --top-module lobefx_tb --Mdir "$WORK/vl" \
      "${SOURCES[@]}" "$TB" > "$WORK/build.log" 2>&1 || { tail -20 "$WORK/build.log"; exit 2; }
    "$WORK/vl/Vlobefx_tb" "+vectors=$WORK/vec" +seed=5 > "$WORK/run.log" 2>&1
    rc=$? ;;
  *) echo "unknown simulator $SIM"; exit 2 ;;
esac
set -e
grep LOBEFX_TB "$WORK/run.log" || true
if [ "$EXPECT" = pass ]; then
  [ $rc -eq 0 ] && grep -q "^LOBEFX_TB PASS $COUNT vectors" "$WORK/run.log"
else
  [ $rc -ne 0 ] && grep -q "^LOBEFX_TB FAIL mismatch at vector" "$WORK/run.log"
fi
