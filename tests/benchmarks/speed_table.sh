#!/usr/bin/env bash
# The speed table of issue 19 in one command: hemodpd and LAMMPS on the same fluids,
# alternately, in the same run; then the large system, cells in fluid, blood in tubes and the
# adhesion experiment's white cell against the plain solvent. Prints a table and writes it as CSV.
#
#   tests/benchmarks/speed_table.sh [repeats] [csv] [parachute]
#
# repeats: alternating runs of each row (default 3; the figures are medians); csv: the file to
# write (default speed_table.csv); the word parachute also times the parachute experiment's
# quick sweep, with the chapter's membrane viscosity (its default since 2026-12-24: about 18
# minutes on 2 threads) and without (no_membrane_viscosity, the row of the tables before: about 4).
# Needs build/ (./scripts/test builds it). LAMMPS is run where ../shared/tools/lammps-baseline
# has built it (`lammps-baseline build`, about 25 minutes on 2 cores, once per machine); its
# columns are empty otherwise.
#
# CSV columns: system,particles,threads,hemodpd_particle_steps_per_s,lammps_particle_steps_per_s,
# ratio,note. For the rows against the plain solvent, the lammps column is empty and the ratio
# is hemodpd's own (the system against the plain solvent of as many particles).
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
repeats=${1:-3}
csv=${2:-speed_table.csv}
parachute=${3:-}
bench=$top/build/tests/bench_dpd
hemodpd=$top/build/hemodpd
lammps=${LAMMPS_BASELINE:-$top/../shared/tools/lammps-baseline}
lammps_bin=${LAMMPS_BASELINE_DIR:-/var/tmp/lammps-baseline}/build/lmp
[ -x "$bench" ] && [ -x "$hemodpd" ] || { echo "build first: ./scripts/test (or cmake --build build)" >&2; exit 2; }
have_lammps=0
[ -x "$lammps_bin" ] && [ -x "$lammps" ] && have_lammps=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {if (NR == 0) print ""; else print v[int((NR + 1) / 2)]}'; }
rate() { grep -oE 'particle-steps/s: [0-9.e+]+' | head -1 | awk '{print $2}'; }
rate_lua() { grep -oE '[0-9.e+]+ particle-steps/s' | head -1 | awk '{print $1}'; }

# The blood model's solvent in LAMMPS: pair_style dpd/ext with the parallel dissipation only
# (gamma 30, weight exponent 0.25, rc 1.5), the same fcc start at number density 3. Both codes
# run it at the skin of 0.2 that hemodpd.fluids.blood_solvent carries; it is LAMMPS's best too
# (21.5 steps/s against 21.0 at its usual 0.3 and 20.8 at 0.4, 16,384 particles, 2026-12-23).
blood_skin=0.2
lammps_blood() {
  local n=$1 dir; dir=$(mktemp -d -p "$tmp")
  cat > "$dir/in.blood" <<EOF
units lj
comm_modify vel yes
atom_style atomic
lattice fcc 3.0
region box block 0 $n 0 $n 0 $n
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 0.0945 87287 loop geom
pair_style dpd/ext 0.0945 1.5 34387
pair_coeff 1 1 4.0 30.0 0.0 0.25 0.25 1.5
neighbor $blood_skin bin
neigh_modify every 1 delay 0 check yes
timestep 0.005
fix 1 all nve
thermo 1000
run 200
run 1000
EOF
  (cd "$dir" && OMP_NUM_THREADS=1 "$lammps_bin" -in in.blood -log none > out.txt 2>&1)
  local atoms steps_s
  atoms=$(grep -m1 -oE 'Created [0-9]+ atoms' "$dir/out.txt" | grep -oE '[0-9]+')
  steps_s=$(grep -E 'timesteps/s' "$dir/out.txt" | tail -1 | grep -oE '[0-9.]+ timesteps/s' | grep -oE '^[0-9.]+')
  awk -v a="$atoms" -v s="$steps_s" 'BEGIN{printf "lammps particle-steps/s: %.4g\n", a*s}'
}

echo "system,particles,threads,hemodpd_particle_steps_per_s,lammps_particle_steps_per_s,ratio,note" > "$csv"
row() {  # system particles threads hemodpd lammps note
  local ratio=""
  [ -n "$5" ] && [ -n "$4" ] && ratio=$(awk -v a="$4" -v b="$5" 'BEGIN{printf "%.2f", a/b}')
  echo "$1,$2,$3,$4,$5,$ratio,$6" >> "$csv"
  printf '| %-34s | %9s | %7s | %12s | %12s | %6s | %s\n' "$1" "$2" "$3" "$4" "${5:--}" "${ratio:--}" "$6"
}
echo "hemodpd $(git -C "$top" rev-parse --short HEAD 2>/dev/null || echo '?') on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), $(date -u +%Y-%m-%d), medians of $repeats alternating runs"
[ $have_lammps = 1 ] || echo "(LAMMPS not built: run $lammps build for its columns)"
printf '| %-34s | %9s | %7s | %12s | %12s | %6s | %s\n' system particles threads "hemodpd" "LAMMPS" ratio note

# the fluids, hemodpd and LAMMPS alternately
for fluid in gw blood; do
  for t in 1 2; do
    : > "$tmp/h" ; : > "$tmp/l"
    for r in $(seq "$repeats"); do
      if [ $fluid = gw ]; then
        "$bench" 32000 "$t" 1000 1 | rate >> "$tmp/h"
        [ $have_lammps = 1 ] && "$lammps" bench 20 "$t" | rate >> "$tmp/l"
      else
        "$bench" 16384 "$t" 1000 1 $blood_skin blood | rate >> "$tmp/h"
        # LAMMPS has no OpenMP variant of dpd/ext: its 1-thread figure only
        [ $have_lammps = 1 ] && [ "$t" = 1 ] && lammps_blood 16 | rate >> "$tmp/l"
      fi
    done
    h=$(median < "$tmp/h"); l=$(median < "$tmp/l")
    if [ $fluid = gw ]; then
      row "Groot-Warren fluid" 32000 "$t" "$h" "$l" "pair_style dpd"
      eval "gw_$t=$h"
    else
      row "blood solvent (rc 1.5, k 0.25)" 16384 "$t" "$h" "$l" "pair_style dpd/ext"
      eval "blood_$t=$h"
    fi
  done
done
for fluid in gw blood; do
  one=$(eval echo "\$${fluid}_1"); two=$(eval echo "\$${fluid}_2")
  s=$(awk -v a="$two" -v b="$one" 'BEGIN{printf "%.2f", a/b}')
  echo "2 threads against 1, $fluid: $s"
  echo "scaling $fluid,,2,$s,,,2 threads over 1 thread" >> "$csv"
done

# a million particles: throughput against the 32,000-particle figure, and memory
big=$("$bench" 1000000 1 50 1)
big_rate=$(echo "$big" | rate)
bytes=$(echo "$big" | grep -oE 'peak bytes/particle: [0-9]+' | awk '{print $3}')
row "Groot-Warren fluid, large" 1000000 1 "$big_rate" "" "$(awk -v a="$big_rate" -v b="$gw_1" 'BEGIN{printf "%.2f of the 32,000-particle figure", a/b}'); $bytes bytes/particle (whole process)"
# the same without the step's undo (hd.Simulation{undo = false}: the integrator in place)
big=$("$bench" 1000000 1 50 1 0.35 gw no_undo)
big_rate=$(echo "$big" | rate)
bytes=$(echo "$big" | grep -oE 'peak bytes/particle: [0-9]+' | awk '{print $3}')
row "Groot-Warren fluid, large, undo off" 1000000 1 "$big_rate" "" "$(awk -v a="$big_rate" -v b="$gw_1" 'BEGIN{printf "%.2f of the 32,000-particle figure", a/b}'); $bytes bytes/particle (whole process)"

# cells in fluid and blood in tubes against the plain solvent of as many particles
cells=$("$hemodpd" "$top/tests/benchmarks/bench_cells_in_fluid.lua" 1 300 "$repeats")
row "cells in fluid (3 cells, 10 um tube)" "$(echo "$cells" | grep -oE 'tube \([0-9]+' | grep -oE '[0-9]+')" 1 \
  "$(echo "$cells" | rate_lua)" "" "ratio to the plain solvent $(echo "$cells" | grep -oE 'ratio [0-9.]+' | awk '{print $2}')"
alone=$(echo "$cells" | grep "plasma alone")
row "plasma alone in that tube (its walls' cost)" "$(echo "$alone" | grep -oE 'alone \([0-9]+' | grep -oE '[0-9]+')" 1 \
  "$(echo "$alone" | rate_lua)" "" "$(echo "$alone" | grep -oE '[0-9.]+ of the plain fluid' | awk '{print $1}') of the plain solvent; the cells $(echo "$alone" | grep -oE 'at [0-9.]+ of it' | awk '{print $2}') of it"
blood=$("$hemodpd" "$top/tests/benchmarks/bench_blood_tube.lua" 2 200 "$repeats")
row "blood in a 20 um tube, Ht 0.45" "$(echo "$blood" | grep -oE '[0-9]+ particles' | head -1 | awk '{print $1}')" 2 \
  "$(echo "$blood" | rate_lua)" "" "ratio to the plain solvent $(echo "$blood" | grep -oE 'ratio [0-9.]+' | awk '{print $2}')"
adhesion=$("$hemodpd" "$top/tests/benchmarks/bench_adhesion.lua" 2 300 "$repeats")
row "white cell rolling in a channel (adhesion)" "$(echo "$adhesion" | grep -oE '[0-9]+ particles' | head -1 | awk '{print $1}')" 2 \
  "$(echo "$adhesion" | rate_lua)" "" "ratio to the plain solvent $(echo "$adhesion" | grep -oE 'ratio [0-9.]+' | awk '{print $2}')"

if [ "$parachute" = parachute ]; then
  start=$(date +%s.%N)
  "$hemodpd" "$top/scripts/experiments/parachute.lua" "$tmp/parachute" quick > "$tmp/parachute.log" 2>&1
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.0f", b-a}')
  row "parachute quick sweep" "" 2 "" "" "$seconds s (the chapter's membrane viscosity: three times the settling)"
  start=$(date +%s.%N)
  "$hemodpd" "$top/scripts/experiments/parachute.lua" "$tmp/parachute_none" quick no_membrane_viscosity \
    > "$tmp/parachute_none.log" 2>&1
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.0f", b-a}')
  row "parachute quick sweep, no_membrane_viscosity" "" 2 "" "" "$seconds s (target 180 s)"
fi
echo "written: $csv"
