#!/bin/bash
# sim/dpi/lobefx_dpi_tb.sv under Verilator: the RTL of a unit (lobefx emit-rtl)
# against the DPI-C golden model (liblobefx_dpi.so) on random vectors.
#   dpi_test.sh LOBEFX VERILATOR DPI_SO DPI_DIR WORKDIR expect=pass|fail UNIT
# UNIT: a configuration's name or a scene file. With expect=fail every
# rounding of the RTL is changed (lobefx_round) and the bench must fail.
set -eu
LOBEFX=$1 VERILATOR=$2 SO=$3 DPI=$4 WORK=$5 EXPECT=$6 UNIT=$7
rm -rf "$WORK" && mkdir -p "$WORK"
if [ -f "$UNIT" ]; then "$LOBEFX" emit-rtl "$UNIT" --out "$WORK/rtl" > /dev/null
else "$LOBEFX" emit-rtl --config "$UNIT" --out "$WORK/rtl" > /dev/null; fi
if [ "$EXPECT" = fail ]; then
  grep -q 'HALF = HALF_UP ?' "$WORK/rtl/lobefx_round.sv"
  sed -i 's/HALF = HALF_UP ?/HALF = !HALF_UP ?/' "$WORK/rtl/lobefx_round.sv"
fi
SOURCES=()
while read -r f; do [ -n "$f" ] && SOURCES+=("$WORK/rtl/$f"); done < "$WORK/rtl/lobefx.f"
"$VERILATOR" --binary --timing -j 2 --top-module lobefx_dpi_tb --Mdir "$WORK/vl" "${SOURCES[@]}" \
  "$DPI/lobefx_dpi_pkg.sv" "$DPI/lobefx_dpi_tb.sv" -LDFLAGS "-Wl,-rpath,$(dirname "$SO") $SO" \
  > "$WORK/build.log" 2>&1 || { tail -20 "$WORK/build.log"; exit 2; }
set +e
"$WORK/vl/Vlobefx_dpi_tb" "+unit=$UNIT" +count=20000 +seed=3 > "$WORK/run.log" 2>&1
rc=$?
set -e
grep LOBEFX_DPI "$WORK/run.log" || true
if [ "$EXPECT" = pass ]; then
  [ $rc -eq 0 ] && grep -q "^LOBEFX_DPI PASS 20000 vectors" "$WORK/run.log"
else
  [ $rc -ne 0 ] && grep -q "^LOBEFX_DPI FAIL mismatch at vector" "$WORK/run.log"
fi
