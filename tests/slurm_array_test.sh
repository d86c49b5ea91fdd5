#!/bin/bash
# The Slurm array script run as Slurm runs it (SLURM_ARRAY_TASK_ID/COUNT set),
# four tasks, then lobefx merge: the merged JSON must equal the unsharded
# run's on every key but the measured ones (seconds, vectors_per_second, jobs).
# Usage: slurm_array_test.sh LOBEFX SCRIPT WORKDIR
set -eu
LOBEFX=$1 SCRIPT=$2 WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
export LOBEFX UNIT="--config minimal" VECTORS=7e5 SEED=3 EXTRA="--gap 0.1" OUT="$WORK/shards"
for i in 0 1 2 3; do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=4 bash "$SCRIPT"
done
"$LOBEFX" merge "$OUT"/shard_*.json > "$WORK/merged.json"
"$LOBEFX" cosim --config minimal --vectors 700000 --seed 3 --gap 0.1 --json > "$WORK/whole.json"
python3 - "$WORK/whole.json" "$WORK/merged.json" <<'PY'
import json, sys
w, m = (json.load(open(f)) for f in sys.argv[1:3])
bad = [k for k in w if k not in ("seconds", "vectors_per_second", "jobs") and w[k] != m.get(k)]
assert m["merged_files"] == 4, m["merged_files"]
assert not bad, "keys that differ: " + ", ".join(f"{k}: {w[k]} vs {m.get(k)}" for k in bad)
print("merged equals the whole run:", w["vectors"], "vectors,", w["blocks"], "blocks")
PY
