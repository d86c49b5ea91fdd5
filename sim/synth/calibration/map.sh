#!/usr/bin/env bash
# map.sh TOP OUTDIR ABC [PERIOD_PS] -- SRC...
#   Generic Yosys -> osu018 mapping (the flow syn.sh uses for lobefx).
#   ABC: fast | default | dly (abc -D PERIOD_PS) | dff (abc -dff -D, retimes) | none
#        nfbuf (RECOMMENDED): &nf mapping (no fraig/scorr/dch: those take
#        minutes on the squarers of stage 1), then buffer, upsize, dnsize
#        constr / cfast: abc [-fast] -constr -D PERIOD_PS: ABC also buffers high
#        fanout nets and sizes gates (buffer; upsize; dnsize) -- needed: without
#        it the ROM address / load-enable nets drive pF loads from an INVX1
#        env CONSTR_DRIVE (default INVX1), CONSTR_LOAD (default 0.01)
#   env: LIB (liberty), KEEP (yosys select of modules to keep as hierarchy, e.g.
#        "lobefx_stage_*"), NOABC1=1 (synth -noabc: skip the generic abc -fast),
#        RDFF=1 (allow memory_dff: FFs merged into ROM read ports, moves registers)
#        RUNDIR (cwd for yosys: $readmemh relative names resolve here)
#        YFLAGS (extra yosys flags, e.g. -t: time-stamp every log line)
# Writes OUTDIR/{map.ys,map.log,net.v,stat.txt,time.txt}
set -euo pipefail
TOP=$1; OUT=$(mkdir -p "$2" && cd "$2" && pwd); FLV=$3; shift 3
unset ABC  # yosys would run $ABC as the abc binary
PER=""; if [ "${1:-}" != "--" ]; then PER=$1; shift; fi
[ "${1:-}" = "--" ] && shift
SRCS=""; for f in "$@"; do SRCS="$SRCS $(readlink -f "$f")"; done
LIB=${LIB:-/usr/share/qflow/tech/osu018/osu018_stdcells.lib}
PRE=""; POST=""
case $FLV in
  fast) ABCCMD="abc -fast -liberty $LIB";;
  default) ABCCMD="abc -liberty $LIB";;
  dly) ABCCMD="abc -liberty $LIB -D $PER";;
  dff) PRE="abc -dff -liberty $LIB -D $PER"; ABCCMD="abc -liberty $LIB -D $PER";;
  nfbuf) ABCCMD="abc -liberty $LIB -constr $OUT/abc.constr -D $PER -script +strash;dretime;&get,-n;&nf,-D,$PER;&put;cleanup;buffer;upsize,-D,$PER;dnsize,-D,$PER;stime,-p";;
  nfdch) ABCCMD="abc -liberty $LIB -constr $OUT/abc.constr -D $PER -script +strash;dc2;dretime;strash;&get,-n;&dch,-f;&nf,-D,$PER;&put;cleanup;buffer;upsize,-D,$PER;dnsize,-D,$PER;stime,-p";;
  cfast) ABCCMD="abc -fast -liberty $LIB -constr $OUT/abc.constr -D $PER";;  # fails: ABC 'buffer': node has no fanout
  cfast2) ABCCMD="abc -liberty $LIB -constr $OUT/abc.constr -D $PER -script +strash;dretime;map,-D,$PER;cleanup;buffer;upsize,-D,$PER;dnsize,-D,$PER;stime,-p";;
  constr) ABCCMD="abc -liberty $LIB -constr $OUT/abc.constr -D $PER";;
  none) ABCCMD="";;
  *) echo "map.sh: bad ABC flavour $FLV" >&2; exit 2;;
esac
KEEPCMD=""; [ -n "${KEEP:-}" ] && KEEPCMD="setattr -mod -set keep_hierarchy 1 $KEEP"
SYNOPT="-nordff"; [ "${RDFF:-0}" = 1 ] && SYNOPT=""
[ "${NOABC1:-0}" = 1 ] && SYNOPT="$SYNOPT -noabc"
printf 'set_driving_cell %s\nset_load %s\n' "${CONSTR_DRIVE:-INVX1}" "${CONSTR_LOAD:-0.01}" > "$OUT/abc.constr"
cat > "$OUT/map.ys" <<YS
read_liberty -lib $LIB
read_verilog -sv $SRCS
hierarchy -check -top $TOP
$KEEPCMD
synth -top $TOP -flatten $SYNOPT
$PRE
dfflibmap -liberty $LIB
$ABCCMD
rename -wire -suffix _reg t:DFFPOSX1 t:DFFNEGX1 t:DFFSR
opt_clean -purge
setundef -zero
check
tee -q -o $OUT/stat.txt stat -liberty $LIB
write_verilog -noattr -noexpr -nohex -nodec -simple-lhs $OUT/net.v
YS
cd "${RUNDIR:-.}"
/usr/bin/time -f "wall %e s user %U s sys %S s maxrss %M KB" -o "$OUT/time.txt" \
  nice -n 19 yosys ${YFLAGS:-} -q -l "$OUT/map.log" -s "$OUT/map.ys" >/dev/null
cat "$OUT/time.txt"
