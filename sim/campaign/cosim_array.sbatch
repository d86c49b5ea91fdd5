#!/bin/bash
# A sign-off co-simulation campaign as a Slurm job array: task I of the array
# runs shard I/N of the campaign (N = the array's task count) and writes its
# JSON; a job that depends on the array merges them (lobefx merge). Every
# vector i depends only on (seed, i), so the shards never overlap, together
# cover the campaign, and any mismatch replays alone from its command.
#
#   sbatch --array=0-99 sim/campaign/cosim_array.sbatch            # 100 shards
#   sbatch --dependency=afterany:JOBID --wrap \
#     'lobefx merge campaign/shard_*.json > campaign/merged.json'
#
# Set in the environment (sbatch --export=ALL,VECTORS=1e10,...):
#   LOBEFX   the lobefx binary (default: lobefx on PATH)
#   UNIT     how cosim names the unit (default "--config default"; e.g.
#            "--scene my.toml" or "--rtl my_rtl --top my_top --config default")
#   VECTORS  random vectors of the whole campaign (default 10000000000)
#   SEED     the campaign's seed (default 1)
#   EXTRA    more cosim flags, the same in every task (e.g. "--directed --stall 0.1")
#   OUT      the directory of the shards' JSON (default campaign)
#
# Each task's log is Slurm's default, slurm-JOBID_TASK.out in the directory
# sbatch ran in: Slurm opens it before the script runs, so it cannot be in
# a directory the script makes (OUT).
#SBATCH --job-name=lobefx-cosim
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
set -u
LOBEFX=${LOBEFX:-lobefx}
UNIT=${UNIT:---config default}
VECTORS=${VECTORS:-10000000000}
SEED=${SEED:-1}
EXTRA=${EXTRA:-}
OUT=${OUT:-campaign}
I=${SLURM_ARRAY_TASK_ID:?run as a Slurm array task (sbatch --array=0-N)}
N=${SLURM_ARRAY_TASK_COUNT:?run as a Slurm array task (sbatch --array=0-N)}
# Whole numbers for --vectors (1e10 is allowed in the environment).
VECTORS=$(awk -v v="$VECTORS" 'BEGIN { printf "%.0f", v }')
mkdir -p "$OUT"
# shellcheck disable=SC2086  # UNIT and EXTRA are lists of flags
"$LOBEFX" cosim $UNIT --vectors "$VECTORS" --seed "$SEED" $EXTRA --shard "$I/$N" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --mismatch-trace "$OUT/shard_$I.fst" --json > "$OUT/shard_$I.json.tmp"
rc=$?
# A complete JSON (also when the shard found a mismatch: exit code 1) is kept;
# a crashed task leaves no shard_I.json, and lobefx merge names the missing blocks.
if [ -s "$OUT/shard_$I.json.tmp" ]; then mv "$OUT/shard_$I.json.tmp" "$OUT/shard_$I.json"; fi
exit $rc
