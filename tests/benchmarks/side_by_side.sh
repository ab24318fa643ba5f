#!/usr/bin/env bash
# hemodpd and LAMMPS on the same Groot-Warren fluid, alternately, in the same hour.
#   tests/benchmarks/side_by_side.sh [repeats]
# Needs build/ (./scripts/test builds it) and LAMMPS built once by
# ../shared/tools/lammps-baseline build (about 25 minutes on 2 cores).
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
lammps=${LAMMPS_BASELINE:-$top/../shared/tools/lammps-baseline}
bench=$top/build/tests/bench_dpd
repeats=${1:-3}
for r in $(seq "$repeats"); do
  for t in 1 2; do
    "$bench" 32000 "$t" 1000 1
    "$lammps" bench 20 "$t"      # 20^3 fcc cells = 32,000 particles
  done
done
for t in 1 2; do
  "$bench" 256000 "$t" 200 1
  "$lammps" bench 40 "$t"        # 256,000 particles
done
"$bench" 1000000 2 50 1          # peak memory per particle
