#!/usr/bin/env bash
# The heat-conduction reference run: the two-materials scene (k = 1 | k2 at x = 1/2), the
# smooth-k scene and the Neumann scenes (insulated, heated-wall, insulated-box), solved by sphaml-solve's facade (--solver auto: AML-CG on the symmetric
# Brookshaw matrices, AML-GMRES on the least-squares ones) to ||b - Ax||/||b|| <= 1e-8, one
# JSON file a run, at 2 threads. Needs the release build.
# Usage: bash bench/reference/conductivity/run.sh [OUT] (default /tmp/k24), then
#        python3 bench/scripts/conductivity_table.py OUT bench/reference/conductivity/conductivity.md
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
S=build/release/bench/sphaml-solve
out=${1:-/tmp/k24}; mkdir -p "$out"
common="--solver auto --threads 2 --json"
for eta in 0 0.499999; do
  for np in 64 128 256 512 1024; do
    for k2 in 1 10 1000 1000000; do
      $S --case two-materials --k2 $k2 --np $np --eta $eta --operator brookshaw --conductivity harmonic $common > $out/tm_b_harmonic_${eta}_${np}_${k2}.json
      for tr in harmonic arithmetic interface; do
        $S --case two-materials --k2 $k2 --np $np --eta $eta --operator lsq2 --conductivity $tr $common > $out/tm_l_${tr}_${eta}_${np}_${k2}.json
      done
    done
    for tr in harmonic fit; do
      $S --case smooth-k --np $np --eta $eta --operator lsq2 --conductivity $tr $common > $out/sk_l_${tr}_${eta}_${np}.json
    done
    $S --case smooth-k --np $np --eta $eta --operator brookshaw --conductivity harmonic $common > $out/sk_b_harmonic_${eta}_${np}.json
    for c in insulated heated-wall insulated-box; do
      for op in brookshaw lsq2; do
        $S --case $c --np $np --eta $eta --operator $op $common > $out/nm_${c}_${op}_${eta}_${np}.json
      done
    done
  done
done
