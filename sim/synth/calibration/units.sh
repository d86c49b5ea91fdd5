#!/usr/bin/env bash
# units.sh LOBEFX [CLOCKS...] : measure every named configuration and example
# plan on osu018 with the flow (lobefx synth --no-closure --target asic-osu018
# --json: the delay model's own plan, which the fit is of) at
# the natural depth ("natural") and pipelined to each clock in MHz, one JSON
# per unit and depth in units/ (the flow's per-stage areas, delays and
# registers beside the model's estimate and the pipeline it chose).
#   UNITS="narrow minimal ..." to run only some (names as in the files).
#   Default clocks: natural 150 200. The default unit takes minutes a mapping.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
LOBEFX=$(readlink -f "$1"); shift
CLOCKS=${*:-natural 150 200}
ROOT=$(cd "$HERE/../../.." && pwd)
WORK=${WORK:-${TMPDIR:-/tmp}/lobefx_units}
OUT=${OUT:-$HERE/units}
mkdir -p "$WORK" "$OUT"
all="config:narrow config:minimal builtin:builtin"
for s in "$ROOT"/sim/scenes/*.toml; do all="$all scene:$s"; done
all="$all config:default"  # last: the longest mapping
for u in $all; do
  kind=${u%%:*}; arg=${u#*:}
  case $kind in
    config) name=$arg; sel=(--config "$arg");;
    builtin) name=builtin; sel=();;
    scene) name=$(basename "$arg" .toml); sel=("$arg");;
  esac
  if [ -n "${UNITS:-}" ] && [[ " $UNITS " != *" $name "* ]]; then continue; fi
  for c in $CLOCKS; do
    clk=(); [ "$c" != natural ] && clk=(--clock-mhz "$c")
    f="$OUT/${name}_$c.json"
    [ -s "$f" ] && [ -z "${FORCE:-}" ] && continue
    s0=$(date +%s)
    nice -n 19 "$LOBEFX" synth "${sel[@]}" "${clk[@]}" --no-closure --target asic-osu018 --json --out "$WORK/${name}_$c" > "$f.tmp"
    mv "$f.tmp" "$f"
    echo "$name $c: $(( $(date +%s) - s0 )) s"
  done
done
