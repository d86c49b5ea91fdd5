#!/usr/bin/env bash
# Every Debian package bootstrap.sh installs has a row in README.md's
# Dependencies table saying why (CTest docs_dependencies_listed).
#   deps_check.sh BOOTSTRAP README
set -euo pipefail
[[ $# == 2 ]] || { echo "usage: deps_check.sh BOOTSTRAP README" >&2; exit 2; }
# The packages=( ... ) array, one word a package.
pkgs=$(sed -n '/^packages=(/,/^)/p' "$1" | sed '1d;$d')
# The first column of the table's rows after the "## Dependencies" heading.
listed=$(awk '/^## Dependencies/ {on = 1; next} /^## / {on = 0} on && /^\| / {print $2}' FS='|' "$2" |
         tr ',' ' ')
missing=()
for p in $pkgs; do
  grep -qw -- "$p" <<< "$listed" || missing+=("$p")
done
[[ -n $pkgs ]] || { echo "deps_check.sh: no packages=( ) array in $1" >&2; exit 1; }
if ((${#missing[@]})); then
  echo "deps_check.sh: $2's Dependencies table has no row for: ${missing[*]} (add each with its reason)" >&2
  exit 1
fi
