#!/usr/bin/env bash
# The two README commands:
#   bash cmake/run.sh main   set up, build (Release) and run the main job (the study and its
#                            sensor section)
#   bash cmake/run.sh test   set up, build the API reference (fails on doxygen warnings), build
#                            and run the whole test suite, then the fuzz smoke run and the
#                            library's tests again under ASan + UBSan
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
    stamp=$(mktemp)
    ./build/release/bench/sphaml-study --out results "$@"
    # The sensor section, in the default main job (arguments select one study run): repeated
    # Richardson extrapolation at the 49 sensors, a few minutes.
    if [ "$#" -eq 0 ]; then
      ./build/release/bench/sphaml-richardson --all --out results
      /usr/bin/python3 bench/scripts/plot_richardson.py results/richardson.json results
      # Heat steps on moving particles, a minute or two: every reuse policy over 100 steps of the
      # vortex at Np 128, and BDF2's temporal order on the quadratic field.
      ./build/release/bench/sphaml-timestep --np 128 --steps 100 --json results/timestep.json \
        --out results/timestep.h5 --out-every 20 > results/timestep.md
      ./build/release/bench/sphaml-timestep --scene quadratic --np 32 --dt 0.02 --steps 10 --order --reuse fresh \
        --json results/timestep_order.json > results/timestep_order.md
      /usr/bin/python3 bench/scripts/plot_timestep.py results/timestep.json results
      /usr/bin/python3 bench/scripts/plot_timestep.py results/timestep_order.json results
    fi
    # Chart what this run wrote (files newer than the stamp): the stability sweeps, or the
    # study, its 3D section and its heat section (left out with --dim or --sections).
    if [ results/stability.h5 -nt "$stamp" ]; then
      /usr/bin/python3 bench/scripts/plot_stability.py results/stability.h5 results
    fi
    if [ results/study.h5 -nt "$stamp" ]; then
      /usr/bin/python3 bench/scripts/plot_study.py results/study.h5 results
    fi
    if [ results/study3d.h5 -nt "$stamp" ]; then
      /usr/bin/python3 bench/scripts/plot_study_3d.py results/study3d.h5 results
    fi
    if [ results/heat.h5 -nt "$stamp" ]; then
      /usr/bin/python3 bench/scripts/plot_study_heat.py results/heat.h5 results
    fi
    rm -f "$stamp"
    ;;
  test)
    # The API reference first (a minute at most): doxygen fails on any undocumented public name.
    cmake --preset docs >/dev/null
    cmake --build --preset docs
    cmake --preset test >/dev/null
    cmake --build --preset test -j "$jobs"
    ctest --preset test -j "$jobs" "$@"
    # The libFuzzer smoke run (clang: installed by the set-up, skipped where it is missing).
    if command -v clang++-14 >/dev/null 2>&1; then
      cmake --preset fuzz >/dev/null
      cmake --build --preset fuzz -j "$jobs"
      ctest --preset fuzz
    else
      echo "sphaml: clang++-14 not found, fuzz smoke run skipped" >&2
    fi
    # The library's tests again under AddressSanitizer + UndefinedBehaviorSanitizer (the
    # preset leaves the command-line tools out: the test build covers them); the test
    # preset's ASAN_OPTIONS / UBSAN_OPTIONS make any report fail its test.
    cmake --preset asan >/dev/null
    cmake --build --preset asan -j "$jobs"
    ctest --preset asan -j "$jobs" "$@"
    ;;
  *)
    echo "usage: bash cmake/run.sh main|test [extra arguments]" >&2
    exit 2
    ;;
esac
