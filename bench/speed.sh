#!/usr/bin/env bash
# The speed benchmarks side by side, in interleaved rounds: the DEM stage (bench_dem, M particle-steps/s)
# at N = 2916 and N = 34 992 (2 x 2 x 3 copies) on 1 and 2 ranks, the seeding stage (bench_ls, M collisions
# per CPU-second) on its binary and one-size growths — for this build and, if given, a baseline build (the
# same benchmarks of another commit: "before against after, in one run") — and LAMMPS on the same grains
# (bench/lammps/run.sh, when a LAMMPS is installed). Prints a line per round, then the medians, and writes
# the medians as a record under bench/records/ (bench/record.py), from which docs/performance.md is made
# (bench/performance_report.py). On a shared machine, compare rounds, not single runs.
# Usage: bench/speed.sh [ROUNDS (default 3)]     (from the repository root, after the build)
# Env:   BUILD (default build), BASELINE (a second build folder, optional), MPIRUN, LMP (see lammps/run.sh)
set -euo pipefail

rounds=${1:-3}
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD:-build}
baseline=${BASELINE:-}
mpirun=${MPIRUN:-mpirun}
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
for b in "$build" $baseline; do
  [ -x "$b/bench/bench_dem" ] && [ -x "$b/bench/bench_ls" ] || { echo "$0: no $b/bench/bench_{dem,ls}" >&2; exit 2; }
done
lammps=yes
# (run.sh without arguments prints its usage and fails: pipefail must not count that as "no LAMMPS")
{ "$here/lammps/run.sh" 2>&1 || true; } | grep -q usage || lammps=no
command -v lmp > /dev/null || command -v lmp_serial > /dev/null || command -v lmp_mpi > /dev/null || lammps=no
datadir=$(mktemp -d /tmp/phistar_speed.XXXXXX)
trap 'rm -rf "$datadir"' EXIT
results=$datadir/results.txt

rate() { grep -o '[0-9.e+]* particle-steps/s' | head -1 | cut -d' ' -f1; }
lsrate() { grep -o 'rate=[0-9.]*' | head -1 | cut -d= -f2; }
record() { echo "$1 $2" >> "$results"; echo "  $1 $2"; }  # figure value (kept, and in the log)
dem() {  # tag build ranks N-args steps
  local out
  if [ "$3" = 1 ]; then out=$("$2/bench/bench_dem" --steps "$5" $4); else out=$("$mpirun" -np "$3" "$2/bench/bench_dem" --steps "$5" $4); fi
  record "$1" "$(echo "$out" | grep '^bench_dem' | rate)"
}

if [ "$lammps" = yes ]; then
  "$build/bench/bench_dem" --steps 10000 --lammps-data "$datadir/b2916.data" > /dev/null
  "$build/bench/bench_dem" --steps 2000 --replicate 2 2 3 --lammps-data "$datadir/b34992.data" > /dev/null
fi
for ((r = 1; r <= rounds; ++r)); do
  for tag in after before; do
    b=$build; [ "$tag" = before ] && b=$baseline
    [ -n "$b" ] || continue
    dem "${tag}_dem_2916_1r" "$b" 1 "" 10000
    dem "${tag}_dem_2916_2r" "$b" 2 "" 10000
    dem "${tag}_dem_35k_1r" "$b" 1 "--replicate 2 2 3" 2000
    dem "${tag}_dem_35k_2r" "$b" 2 "--replicate 2 2 3" 2000
    record "${tag}_ls_binary" "$("$b/bench/bench_ls" binary-growth | lsrate)"
    record "${tag}_ls_mono" "$("$b/bench/bench_ls" mono-growth | lsrate)"
  done
  if [ "$lammps" = yes ]; then
    for ranks in 1 2; do
      record "lammps_2916_${ranks}r" "$("$here/lammps/run.sh" "$datadir/b2916.data" 10000 "$ranks" | grep '^lammps' | rate)"
      record "lammps_35k_${ranks}r" "$("$here/lammps/run.sh" "$datadir/b34992.data" 2000 "$ranks" | grep '^lammps' | rate)"
    done
  fi
  echo "round $r: $(grep -c . "$results") figures so far"
done

# Medians per figure (M per second), the ratios to LAMMPS and to the baseline.
figures=$(awk '{ v[$1] = v[$1] " " $2 } END { for (k in v) print k v[k] }' "$results" | sort |
  while read -r name values; do
    median=$(echo $values | tr ' ' '\n' | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2) }')
    case $name in *_ls_*) m=$median ;; *) m=$(awk -v x="$median" 'BEGIN { printf "%.4g", x / 1e6 }') ;; esac
    echo "$name=$m"
  done)
echo "$figures" | tr ' ' '\n'
ratios=()
for n in 2916_1r 2916_2r 35k_1r 35k_2r; do
  a=$(echo "$figures" | grep "^after_dem_$n=" | cut -d= -f2)
  l=$(echo "$figures" | grep "^lammps_$n=" | cut -d= -f2 || true)
  p=$(echo "$figures" | grep "^before_dem_$n=" | cut -d= -f2 || true)
  [ -n "$l" ] && ratios+=("ratio_lammps_$n=$(awk -v a="$a" -v l="$l" 'BEGIN { printf "%.3f", a / l }')")
  [ -n "$p" ] && ratios+=("ratio_before_$n=$(awk -v a="$a" -v p="$p" 'BEGIN { printf "%.3f", a / p }')")
done
for c in binary mono; do
  a=$(echo "$figures" | grep "^after_ls_$c=" | cut -d= -f2)
  p=$(echo "$figures" | grep "^before_ls_$c=" | cut -d= -f2 || true)
  [ -n "$p" ] && ratios+=("ratio_before_ls_$c=$(awk -v a="$a" -v p="$p" 'BEGIN { printf "%.3f", a / p }')")
done
printf '%s\n' "${ratios[@]}"
note="medians of $rounds interleaved rounds; dem in M particle-steps/s (bench_dem, --steps 10000 at N = 2916, 2000 at 34 992), ls in M collisions per CPU-second (bench_ls); after = BUILD ($build), before = BASELINE (${baseline:-none})"
/usr/bin/env python3 "$here/record.py" speed --command "bench/speed.sh $rounds" --note "$note" $figures "${ratios[@]}"
