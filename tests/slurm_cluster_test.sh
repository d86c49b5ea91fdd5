#!/bin/bash
# sim/campaign/cosim_array.sbatch on a real Slurm: a one-node cluster on this
# machine, made and torn down here. A private munged (its own key, socket,
# pid, log and seed files), a generated slurm.conf (this host at 127.0.0.1,
# ports of its own, state, spool and logs in a temporary folder, no cgroup),
# slurmctld and slurmd (as root, SlurmUser=root). Then README's two lines as
# written: the array (4 tasks, sbatch --wait) and the merge job that depends
# on it; the merged JSON must equal the unsharded run's on every key but the
# measured ones. The daemons are stopped by their own pid files on exit,
# also on failure (their logs are printed then).
# Usage: slurm_cluster_test.sh LOBEFX SCRIPT WORKDIR
set -eu
LOBEFX=$(realpath "$1") SCRIPT=$(realpath "$2") WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
# A short path: munged's socket must fit a sockaddr_un (108 bytes), and
# munged wants every directory above it searchable by all.
C=$(mktemp -d /tmp/lobefx-slurm.XXXXXX)
chmod 755 "$C"
mkdir -p "$C/state" "$C/spool"

# The daemons of their pid files (each checked to be the daemon it names):
# SIGTERM to all, then up to 5 s for them to go, then SIGKILL.
stop_daemons() {
  local n pid pids=()
  for n in slurmd slurmctld munged; do
    pid=$(cat "$C/$n.pid" 2>/dev/null) || continue
    [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$n" ] || continue
    kill -TERM "$pid" 2>/dev/null && pids+=("$pid")
  done
  for _ in $(seq 50); do
    local alive=()
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
    [ ${#alive[@]} -eq 0 ] && return 0
    pids=("${alive[@]}")
    sleep 0.1
  done
  echo "pids ${pids[*]} did not stop on SIGTERM: killed" >&2
  kill -KILL "${pids[@]}" 2>/dev/null || true
}
cleanup() {
  local rc=$?
  stop_daemons
  if [ $rc -ne 0 ]; then
    for log in munged slurmctld slurmd; do
      [ -f "$C/$log.log" ] && { echo "--- $C/$log.log (last lines)" >&2; tail -15 "$C/$log.log" >&2; }
    done
    echo "slurm_cluster_test: failed (exit $rc); the cluster's files are in $C" >&2
  else
    rm -rf "$C"
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: its own key and daemon.
mungekey --create --keyfile="$C/munge.key" --bits=1024
munged --socket="$C/munge.socket" --key-file="$C/munge.key" --pid-file="$C/munged.pid" \
  --log-file="$C/munged.log" --seed-file="$C/munged.seed"
munge --socket="$C/munge.socket" --no-input | unmunge --socket="$C/munge.socket" > /dev/null

# Two free ports (asked of the kernel), this host's name. The node has 4 CPUs
# whatever the machine has (config_overrides), so that the 4 tasks run at once.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
ss = [socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in ss))')
HOST=$(hostname -s)
cat > "$C/slurm.conf" <<EOF
ClusterName=lobefx
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$C/munge.socket
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/slurmctld.log
SlurmdLogFile=$C/slurmd.log
PlugStackConfig=$C/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=4
SlurmdParameters=config_overrides
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=4 State=UNKNOWN
PartitionName=lobefx Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
: > "$C/plugstack.conf"
export SLURM_CONF=$C/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$HOST"
# Up when the node is idle (sinfo itself bounded: it waits for a controller).
deadline=$((SECONDS + 30))
until [ "$(timeout 5 sinfo -h -N -n "$HOST" -o %t 2>/dev/null)" = idle ]; do
  [ $SECONDS -lt $deadline ] || { echo "the node is not idle after 30 s: $(timeout 5 sinfo -N 2>&1)" >&2; exit 1; }
  sleep 0.2
done

# README's lines, from a directory of their own (the script's shards go to campaign/).
cd "$WORK"
export LOBEFX UNIT="--config minimal" SEED=3 EXTRA="--gap 0.1"
# (each bounded: a task that never runs must not hang the test)
job=$(timeout 120 sbatch --parsable --wait --array=0-3 --export=ALL,VECTORS=7e5 "$SCRIPT")
job=${job%%;*}
timeout 60 sbatch --wait --dependency=afterany:"$job" --output=merge.log \
  --wrap "$LOBEFX merge campaign/shard_*.json > campaign/merged.json"
"$LOBEFX" cosim --config minimal --vectors 700000 --seed 3 --gap 0.1 --json > whole.json
python3 - whole.json campaign/merged.json <<'PY'
import json, sys
w, m = (json.load(open(f)) for f in sys.argv[1:3])
bad = [k for k in w if k not in ("seconds", "vectors_per_second", "jobs") and w[k] != m.get(k)]
assert m["merged_files"] == 4, m["merged_files"]
assert not bad, "keys that differ: " + ", ".join(f"{k}: {w[k]} vs {m.get(k)}" for k in bad)
print("Slurm: 4 array tasks merged equal the whole run:", w["vectors"], "vectors,", w["blocks"], "blocks")
PY
