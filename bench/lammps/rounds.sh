#!/usr/bin/env bash
# Interleaved side-by-side rounds of the issue #3 benchmark: per round, phistar (build/bench/bench_dem) and LAMMPS
# (run.sh) on N = 2916 and N = 34 992 (2 x 2 x 3 copies), 1 and 2 ranks, then one line of rates, ratios and the
# 2-rank efficiencies at 35 k. The data files LAMMPS reads are written once, by bench_dem itself, so that both
# codes time the same grains. On a shared machine, compare rounds, not single runs.
# Usage: bench/lammps/rounds.sh [ROUNDS (default 3)]   (from the repository root, after the build)
# Env:   BENCH (default build/bench/bench_dem), DATADIR (default a fresh mktemp -d), and run.sh's LMP, MPIRUN.
set -euo pipefail

rounds=${1:-3}
here=$(cd "$(dirname "$0")" && pwd)
bench=${BENCH:-build/bench/bench_dem}
[ -x "$bench" ] || { echo "$0: no $bench (build first, or set BENCH)" >&2; exit 2; }
datadir=${DATADIR:-$(mktemp -d /tmp/phistar_rounds.XXXXXX)}
mkdir -p "$datadir"
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mpirun=${MPIRUN:-mpirun}

rate() { grep -o '[0-9.e+]* particle-steps/s' | head -1 | cut -d' ' -f1; }
[ -r "$datadir/b2916.data" ] || "$bench" --steps 10000 --lammps-data "$datadir/b2916.data" > /dev/null
[ -r "$datadir/b34992.data" ] || "$bench" --steps 2000 --replicate 2 2 3 --lammps-data "$datadir/b34992.data" > /dev/null

figures=()
for ((r = 1; r <= rounds; ++r)); do
  p1=$("$bench" --steps 10000 | grep '^bench_dem' | rate)
  p2=$("$mpirun" -np 2 "$bench" --steps 10000 | grep '^bench_dem' | rate)
  l1=$("$here/run.sh" "$datadir/b2916.data" 10000 1 | grep '^lammps' | rate)
  l2=$("$here/run.sh" "$datadir/b2916.data" 10000 2 | grep '^lammps' | rate)
  q1=$("$bench" --steps 2000 --replicate 2 2 3 | grep '^bench_dem' | rate)
  q2=$("$mpirun" -np 2 "$bench" --steps 2000 --replicate 2 2 3 | grep '^bench_dem' | rate)
  m1=$("$here/run.sh" "$datadir/b34992.data" 2000 1 | grep '^lammps' | rate)
  m2=$("$here/run.sh" "$datadir/b34992.data" 2000 2 | grep '^lammps' | rate)
  figures+=("round${r}_phistar_2916_1r=$p1" "round${r}_phistar_2916_2r=$p2" "round${r}_lammps_2916_1r=$l1"
            "round${r}_lammps_2916_2r=$l2" "round${r}_phistar_35k_1r=$q1" "round${r}_phistar_35k_2r=$q2"
            "round${r}_lammps_35k_1r=$m1" "round${r}_lammps_35k_2r=$m2")
  awk -v r="$r" -v p1="$p1" -v p2="$p2" -v l1="$l1" -v l2="$l2" -v q1="$q1" -v q2="$q2" -v m1="$m1" -v m2="$m2" 'BEGIN {
    printf "round %d (M particle-steps/s, phistar / LAMMPS): 2916 1r %.2f / %.2f (%.2fx)  2r %.2f / %.2f (%.2fx)  ", r,
           p1 / 1e6, l1 / 1e6, p1 / l1, p2 / 1e6, l2 / 1e6, p2 / l2
    printf "35k 1r %.2f / %.2f (%.2fx)  2r %.2f / %.2f (%.2fx)  2-rank efficiency at 35k: phistar %.0f%%, LAMMPS %.0f%%\n",
           q1 / 1e6, m1 / 1e6, q1 / m1, q2 / 1e6, m2 / 1e6, q2 / m2, 100 * q2 / (2 * q1), 100 * m2 / (2 * m1) }'
done
/usr/bin/env python3 "$here/../record.py" lammps_rounds --command "bench/lammps/rounds.sh $rounds" \
  --note "particle-steps/s of phistar (bench_dem) and LAMMPS on the same grains, per round" "${figures[@]}"
