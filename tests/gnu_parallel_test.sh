#!/bin/bash
# README's GNU parallel campaign, run as written: its `parallel ...` line and
# its `lobefx merge ...` line, taken from README.md (so a broken documented
# line fails here), with `lobefx` on PATH and only the vector count made small.
# The merged JSON must equal the unsharded run's (the same cosim command
# without --shard) on every key but the measured ones.
# Usage: gnu_parallel_test.sh LOBEFX README WORKDIR VECTORS
set -eu
LOBEFX=$1 README=$2 WORK=$3 VECTORS=$4
command -v parallel >/dev/null || { echo "GNU parallel is not installed (bootstrap.sh installs it)" >&2; exit 1; }
rm -rf "$WORK" && mkdir -p "$WORK/bin"
ln -s "$LOBEFX" "$WORK/bin/lobefx"
export PATH="$WORK/bin:$PATH"

# The documented lines (indented code in README.md), exactly one of each.
par=$(grep -E '^ {4}parallel ' "$README" || true)
mrg=$(grep -E '^ {4}lobefx merge shard_' "$README" || true)
[ "$(printf '%s\n' "$par" | grep -c .)" = 1 ] || { echo "README.md: not exactly one 'parallel ...' line: '$par'" >&2; exit 1; }
[ "$(printf '%s\n' "$mrg" | grep -c .)" = 1 ] || { echo "README.md: not exactly one 'lobefx merge shard_...' line: '$mrg'" >&2; exit 1; }
par=${par#    } mrg=${mrg#    }
small=$(printf '%s' "$par" | sed -E "s/--vectors [0-9.eE]+/--vectors $VECTORS/")
[ "$small" != "$par" ] || { echo "README.md's parallel line has no --vectors COUNT: $par" >&2; exit 1; }
# The shard count N of --shard {}/N and the unsharded command: the quoted one without --shard and the redirection.
shards=$(printf '%s' "$par" | sed -nE 's/.*--shard \{\}\/([0-9]+).*/\1/p')
[ -n "$shards" ] || { echo "README.md's parallel line has no --shard {}/N: $par" >&2; exit 1; }
whole=$(printf '%s' "$small" | sed -nE "s/^parallel [^']*'([^']*)'.*/\1/p" | sed -E 's/ --shard \{\}\/[0-9]+//; s/ >.*//')
[ -n "$whole" ] || { echo "README.md's parallel line has no quoted command: $par" >&2; exit 1; }

cd "$WORK"
echo "+ $small"
bash -c "$small"
echo "+ $mrg"
bash -c "$mrg"
echo "+ $whole > whole.json"
bash -c "$whole > whole.json"
python3 - whole.json merged.json "$shards" <<'PY'
import json, sys
w, m = (json.load(open(f)) for f in sys.argv[1:3])
shards = int(sys.argv[3])
bad = [k for k in w if k not in ("seconds", "vectors_per_second", "jobs") and w[k] != m.get(k)]
assert m["merged_files"] == shards, (m["merged_files"], shards)
assert w["vectors"] > 0 and w["mismatches"] == 0, (w["vectors"], w["mismatches"])
assert not bad, "keys that differ: " + ", ".join(f"{k}: {w[k]} vs {m.get(k)}" for k in bad)
print("merged", shards, "shards equal the whole run:", w["vectors"], "vectors,", w["blocks"], "blocks")
PY
