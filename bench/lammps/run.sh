#!/usr/bin/env bash
# LAMMPS side of the phistar DEM throughput benchmark (issue #3); see README.md in this folder.
# Usage: bench/lammps/run.sh DATAFILE STEPS RANKS [extra lmp arguments, e.g. -var skin 0.25 -var dampmodel tsuji]
# Env:   LMP (LAMMPS executable, default: first of lmp lmp_stable lmp_mpi lmp_serial on PATH),
#        OMPI_MCA_btl_vader_eager_limit (default 32768, as phistar sets it for itself)
#        MPIRUN (default mpirun), LOGDIR (where the LAMMPS logs are kept, default a fresh mktemp -d)
# Prints: lammps N=... ranks=... steps=... loop=... s  X particle-steps/s  (Y per rank)
#         plus LAMMPS's neighbour statistics and a unique-pair count comparable with phistar's list entries/grain.
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: $0 DATAFILE STEPS RANKS [extra lmp arguments]" >&2
  exit 2
fi
data=$1 steps=$2 ranks=$3
shift 3
[ -r "$data" ] || { echo "$0: cannot read $data" >&2; exit 2; }

here=$(cd "$(dirname "$0")" && pwd)
input=$here/in.dem_bench
if [ -z "${LMP:-}" ]; then
  for c in lmp lmp_stable lmp_mpi lmp_serial; do
    if command -v "$c" > /dev/null; then LMP=$c; break; fi
  done
fi
[ -n "${LMP:-}" ] || { echo "$0: no LAMMPS executable found (apt-get install lammps, or set LMP)" >&2; exit 2; }
logdir=${LOGDIR:-$(mktemp -d /tmp/lammps_bench.XXXXXX)}
mkdir -p "$logdir"
export OMP_NUM_THREADS=1
# The shared-memory transport setting phistar makes for itself before MPI_Init (decomposition/communicator.hpp:
# eager messages up to 32 KB), so that both codes time the same MPI; a value already set wins, as for phistar.
export OMPI_MCA_btl_vader_eager_limit=${OMPI_MCA_btl_vader_eager_limit:-32768}
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

launch=()
if [ "$ranks" -gt 1 ]; then launch=("${MPIRUN:-mpirun}" -np "$ranks" --oversubscribe); fi

log=$logdir/timed.log
"${launch[@]}" "$LMP" -nocite -echo none -screen none -log "$log" -in "$input" \
  -var data "$data" -var steps "$steps" "$@"

# Untimed, serial: the same configuration with newton on, whose half list holds each pair once.
pairlog=$logdir/pairs.log
"$LMP" -nocite -echo none -screen none -log "$pairlog" -in "$input" \
  -var data "$data" -var steps 0 -var warmup 0 -var newton on "$@"

# Everything after the BENCH_TIMED_BEGIN marker belongs to the timed run.
timed=$(sed -n '/^BENCH_TIMED_BEGIN/,$p' "$log")
loopline=$(grep -m1 '^Loop time of' <<< "$timed") || { echo "$0: no Loop time line in $log" >&2; exit 1; }
# Loop time of X on P procs for S steps with N atoms
read -r loop procs nsteps natoms < <(awk '{print $4, $6, $9, $12}' <<< "$loopline")
initial=$(awk '$2 == "atoms" {print $1; exit}' "$data")
final=$(grep -m1 '^BENCH_END' <<< "$timed" | sed 's/.*atoms=\([0-9]*\).*/\1/')
awk -v n="$natoms" -v s="$nsteps" -v t="$loop" -v p="$procs" 'BEGIN {
  r = n * s / t
  printf "lammps N=%d ranks=%d steps=%d loop=%.4f s  %.3e particle-steps/s  (%.3e per rank)\n", n, p, s, t, r, r / p
}'

cpu=$(grep -m1 'CPU use' <<< "$timed" | awk '{print $1}')
split=$(awk '/^Section/ {on = 1; next} on && /^(Pair|Neigh|Comm|Modify|Output|Other) / {printf "%s %s%%  ", $1, $NF}
             on && /^$/ {exit}' <<< "$timed")
echo "  CPU use $cpu (CPU time / wall of the ranks; blind to other jobs on the core or VM steal); time split: $split"
neighs=$(grep -m1 '^Neighs:' <<< "$timed" | awk '{print $2, $4, $6}')
nghost=$(grep -m1 '^Nghost:' <<< "$timed" | awk '{print $2}')
total=$(grep -m1 '^Total # of neighbors' <<< "$timed" | awk '{print $NF}')
ave=$(grep -m1 '^Ave neighs/atom' <<< "$timed" | awk '{print $NF}')
builds=$(grep -m1 '^Neighbor list builds' <<< "$timed" | awk '{print $NF}')
dangerous=$(grep -m1 '^Dangerous builds' <<< "$timed" | awk '{print $NF}')
unique=$(grep -m1 '^Total # of neighbors' "$pairlog" | awk '{print $NF}')
read -r nave nmax nmin <<< "$neighs"
echo "  neighbours (timed run, newton off, half lists; end of run): total $total, ave neighs/atom $ave," \
     "per rank ave $nave max $nmax min $nmin; ghosts/rank ave $nghost; list builds $builds (dangerous $dangerous)"
awk -v u="$unique" -v n="$natoms" 'BEGIN {
  printf "  unique pairs within r_i+r_j+skin (newton on, data-file configuration): %d = %.3f per grain, i.e. %.2f full-list entries/grain (phistar list entries/grain)\n", u, u / n, 2 * u / n
}'
grep -m1 '^BENCH_SETUP' "$log" | sed 's/^BENCH_SETUP/  setup:/'
start=$(sed -n '/^BENCH_TIMED_BEGIN/,$p' "$log" | awk '/^ *Step /{getline; print; exit}')
endl=$(grep -m1 '^BENCH_END' <<< "$timed")
echo "  thermo at timed start (step atoms ke erot press pxx pyy pzz): $start"
echo "  ${endl#BENCH_END }"
if [ "$final" != "$initial" ]; then
  echo "$0: WARNING: atoms lost: $initial in the data file, $final at the end" >&2
  exit 1
fi
echo "  logs: $log $pairlog"
