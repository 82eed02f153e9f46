#!/usr/bin/env bash
# The two README commands:
#   bash cmake/run.sh main   set up, build (Release) and run the main job (the study)
#   bash cmake/run.sh test   set up, build and run the whole test suite
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
job=${1:-}
shift || true
jobs=$(nproc 2>/dev/null || echo 2)

bash cmake/setup-deps.sh

case "$job" in
  main)
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    mkdir -p results
    ./build/release/bench/sphaml-study --out results "$@"
    /usr/bin/python3 bench/scripts/plot_study.py results/study.h5 results
    ;;
  test)
    cmake --preset test >/dev/null
    cmake --build --preset test -j "$jobs"
    ctest --preset test -j "$jobs" "$@"
    ;;
  *)
    echo "usage: bash cmake/run.sh main|test [extra arguments]" >&2
    exit 2
    ;;
esac
