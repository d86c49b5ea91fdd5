#!/bin/bash
# cmake --install of this build into WORK/prefix, then tests/consumer (a
# project of its own: find_package(lobefx CONFIG REQUIRED), lobefx::model)
# configured, built and run against the installed tree only.
#   consumer_test.sh BUILD_DIR CONSUMER_SRC WORK [LINKER_FLAGS]
set -eu
BUILD=$1 SRC=$2 WORK=$3 LDFLAGS=${4:-}
rm -rf "$WORK" && mkdir -p "$WORK"
cmake --install "$BUILD" --prefix "$WORK/prefix" > "$WORK/install.log"
test -f "$WORK/prefix/lib/cmake/lobefx/lobefxConfig.cmake"
test -f "$WORK/prefix/include/lobefx/unit_model.hpp"
cmake -S "$SRC" -B "$WORK/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$WORK/prefix" \
  -DCMAKE_EXE_LINKER_FLAGS="$LDFLAGS" > "$WORK/configure.log" || { cat "$WORK/configure.log"; exit 1; }
cmake --build "$WORK/build" > "$WORK/build.log" || { cat "$WORK/build.log"; exit 1; }
# The consumer reads nothing of the source tree: its include path is the prefix.
if grep -q -- "$(cd "$SRC/../.." && pwd)/core" "$WORK/build/build.ninja"; then
  echo "the consumer was compiled against the source tree"; exit 1
fi
"$WORK/build/consumer"
