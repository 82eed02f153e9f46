#!/usr/bin/env bash
# The iteration targets of the heat scenes against the cycle: AML-CG on the Brookshaw
# harmonic-mean matrices (two materials, k2 = 1 ... 1e6) and AML-GMRES on the least-squares
# matrices of every heat scene, each preconditioned by one V(2,2) or one W(2,2) cycle of the
# paper's hierarchy (Table 4) or, for GMRES (flexible), by one K-cycle, and GMRES again with
# extended+i interpolation in place of Eq. 27's, to
# ||b - Ax||/||b|| <= 1e-10 (the facade's 1e-12 stagnates at rounding from Np 512 without its
# backward-error test), at 2 threads. One JSON file a run. Needs the release build.
# Usage: [CYCLES="V W K"] [CYCLES_EI="V W"] bash bench/reference/conductivity/cycles.sh [OUT] (default /tmp/k24-cycles), then
#        python3 bench/scripts/conductivity_table.py OUT bench/reference/conductivity/cycles.md
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
S=build/release/bench/sphaml-solve
out=${1:-/tmp/k24-cycles}; mkdir -p "$out"
common="--threads 2 --criterion residual --tol 1e-10 --json"
cycles=${CYCLES-V W K}   # the paper's standard interpolation (Eq. 27)
cycles_ei=${CYCLES_EI-V W} # least squares with extended+i interpolation
for eta in 0 0.499999; do
  for np in 64 128 256 512 1024; do
    for cycle in $cycles; do
      if [ "$cycle" != K ]; then # CG needs a fixed linear preconditioner
        for k2 in 1 10 1000 1000000; do
          $S --case two-materials --k2 $k2 --np $np --eta $eta --operator brookshaw --conductivity harmonic \
             --solver aml-cg --cycle $cycle $common > $out/tm_b_${cycle}_${eta}_${np}_${k2}.json
        done
      fi
      $S --case two-materials --k2 1000000 --np $np --eta $eta --operator lsq2 --conductivity interface \
         --solver aml-gmres --cycle $cycle $common > $out/tm_l_${cycle}_${eta}_${np}.json
      $S --case smooth-k --np $np --eta $eta --operator lsq2 --conductivity fit \
         --solver aml-gmres --cycle $cycle $common > $out/sk_l_${cycle}_${eta}_${np}.json
      for c in insulated heated-wall insulated-box; do
        $S --case $c --np $np --eta $eta --operator lsq2 --solver aml-gmres --cycle $cycle $common \
           > $out/nm_${c}_l_${cycle}_${eta}_${np}.json
      done
    done
    for cycle in $cycles_ei; do
      ei="--solver aml-gmres --cycle $cycle --interpolation extended-i $common"
      $S --case two-materials --k2 1000000 --np $np --eta $eta --operator lsq2 --conductivity interface $ei \
         > $out/tm_l_ei_${cycle}_${eta}_${np}.json
      $S --case smooth-k --np $np --eta $eta --operator lsq2 --conductivity fit $ei > $out/sk_l_ei_${cycle}_${eta}_${np}.json
      for c in insulated heated-wall insulated-box; do
        $S --case $c --np $np --eta $eta --operator lsq2 $ei > $out/nm_${c}_l_ei_${cycle}_${eta}_${np}.json
      done
    done
  done
done
