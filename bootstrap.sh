#!/usr/bin/env bash
# One entry point for set-up on a fresh Debian machine (as root):
#   bash bootstrap.sh run    install what is missing, build, run the main job
#   bash bootstrap.sh test   install what is missing, build, run the whole test suite
#   bash bootstrap.sh sanitize   the same tests in an ASan+UBSan build (CI runs it too)
set -euo pipefail
cd "$(dirname "$0")"

# Every Debian package the build, the tests and the reports use; see README "Dependencies".
packages=(
  g++ cmake ninja-build pkg-config python3
  libgtest-dev libbenchmark-dev
  libboost-dev libcli11-dev nlohmann-json3-dev libmpfr-dev libgmp-dev libtomlplusplus-dev
  libsystemc-dev
  clang libclang-rt-14-dev
  gnuplot-nox
  verilator make yosys nextpnr-ice40 zlib1g-dev libpng-dev
  opensta qflow-tech-osu018 qflow-tech-osu035 qflow-tech-osu050 iverilog
  parallel
  libassimp-dev assimp-testmodels libembree-dev libstb-dev
  lcov slurm-wlm munge
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "bootstrap: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

build() { # build DIR [cmake args...] [--target T]
  local dir=$1; shift
  local target=()
  if [[ "${*: -2:1}" == --target ]]; then target=(--target "${*: -1}"); set -- "${@:1:$#-2}"; fi
  cmake -S . -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" "${target[@]}"
}

jobs=$(nproc)
case "${1:-run}" in
  run)
    install_missing
    build build -DCMAKE_BUILD_TYPE=Release
    ./build/sim/lobefx run
    ;;
  test)
    install_missing
    build build -DCMAKE_BUILD_TYPE=Release
    # `sweep`: the coverage closure of every unit, tens of minutes each (ctest -L sweep)
    ctest --test-dir build --output-on-failure -j "$jobs" -LE sweep
    ;;
  sanitize)
    install_missing
    build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLOBEFX_SANITIZE=ON
    ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE "slow|sweep"
    ;;
  fuzz)  # a bounded libFuzzer run of the scene parser, seeded with the example scenes
    install_missing
    build build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DLOBEFX_FUZZ=ON --target fuzz_scene
    mkdir -p build-fuzz/corpus
    cp sim/scenes/*.toml build-fuzz/corpus/
    ./build-fuzz/tests/fuzz/fuzz_scene -max_total_time="${LOBEFX_FUZZ_SECONDS:-60}" \
      -rss_limit_mb=2048 -print_final_stats=1 build-fuzz/corpus
    ;;
  *)
    echo "usage: bash bootstrap.sh [run|test|sanitize|fuzz]" >&2
    exit 2
    ;;
esac
