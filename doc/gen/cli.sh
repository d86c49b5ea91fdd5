#!/usr/bin/env bash
# doc/cli.md from the built binary's own help: doc/gen/cli_intro.md, then
# `lobefx --help` and `lobefx SUBCOMMAND --help` for every subcommand the
# binary lists. So the page cannot drift from the command line: CTest
# docs_cli_current runs `cli.sh --check` against the built binary.
#   cli.sh LOBEFX OUT          write OUT (the `docs` build target)
#   cli.sh --check LOBEFX DOC  exit 1, with the diff, when DOC is not what LOBEFX prints
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

check=0
if [[ ${1:-} == --check ]]; then check=1; shift; fi
[[ $# == 2 ]] || { echo "usage: cli.sh [--check] LOBEFX OUT" >&2; exit 2; }
lobefx=$1 out=$2
[[ -x $lobefx ]] || { echo "cli.sh: $lobefx: not an executable (build the lobefx target first)" >&2; exit 2; }

# Run as `lobefx` (argv[0]), so the usage lines do not carry the build path.
help_of() { (exec -a lobefx "$lobefx" "$@" --help); }

generate() {
  cat "$here/cli_intro.md"
  # The subcommands as the binary lists them when given none (its own registry).
  local listed
  listed=$( (exec -a lobefx "$lobefx") 2>&1 >/dev/null | head -n 1 || true)
  local subs=${listed#*: give a subcommand: }
  [[ $subs != "$listed" ]] || { echo "cli.sh: cannot read the subcommands from: $listed" >&2; return 1; }
  printf '\n## lobefx\n\n```\n'
  help_of
  printf '```\n'
  local s
  for s in ${subs//,/ }; do
    printf '\n## lobefx %s\n\n```\n' "$s"
    help_of "$s"
    printf '```\n'
  done
}

if ((check)); then
  fresh=$(mktemp)
  trap 'rm -f "$fresh"' EXIT
  generate > "$fresh"
  if ! diff -u "$out" "$fresh"; then
    echo "cli.sh: $out is not what $lobefx prints; regenerate it: cmake --build build --target docs" >&2
    exit 1
  fi
else
  tmp="$out.tmp.$$"
  generate > "$tmp"
  mv "$tmp" "$out"
fi
