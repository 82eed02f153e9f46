#!/usr/bin/env bash
# AML-CG on the 3D C1 matrices (Brookshaw, kappa = 1) with the V(1,1) and the W(1,1) cycle of
# PMIS + extended+i (P_max 4) with hybrid Gauss-Seidel and backward post-smoothing, and the
# W(1,1) cycle with one aggressive level, Np 16 ... 128, uniform and eta = 0.499999, to
# ||b - Ax||/||b|| <= 1e-8 at 2 threads. One JSON file a run; needs the release build.
# Usage: bash bench/reference/three_d/w_cycle/run.sh [OUT] (default: this folder), then
#        python3 bench/reference/three_d/w_cycle/table.py OUT
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../../../.."
S=build/release/bench/sphaml-solve
out=${1:-bench/reference/three_d/w_cycle}; mkdir -p "$out"
base="--dim 3 --case C1 --threads 2 --criterion residual --tol 1e-8 --solver aml-cg --interpolation extended-i --p-max 4 --nu1 1 --nu2 1 --backward-post --smoother hybrid-gs --json"
for np in 16 32 64 128; do
  for eta in 0 0.499999; do
    $S $base --np $np --eta $eta --split pmis --cycle W > $out/pmis_W_${eta}_${np}.json
    $S $base --np $np --eta $eta --split pmis --cycle V > $out/pmis_V_${eta}_${np}.json
    $S $base --np $np --eta $eta --split pmis --aggressive-levels 1 --cycle W > $out/agg_W_${eta}_${np}.json
  done
done
