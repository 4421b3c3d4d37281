#!/usr/bin/env bash
# Decomposition-independent results end to end: the same job under `mpirun -np K` for K = 1…4 (rank grid) and
# K = 3 (METIS blocks) writes bitwise the same final positions, velocities, cell, contact network and Φ (h5diff
# without tolerance compares values exactly; datasets are in global-id order); with the rank grid the whole file
# (written collectively by the K ranks, parallel HDF5) equals the 1-rank one but for the rank count it records. The run is cut at 15 τ, before
# equilibrium (exit 3), so that the check stays short.
set -u
phistar=$1
mpiexec=$2
source "$(dirname "$0")/lib.sh"

write_job() {  # $1 file, $2 partition
  sed "s/^partition = \"grid\"/partition = \"$2\"/" "$fixtures/cli_ranks.toml" > "$1"
}
write_job "$work/grid.toml" grid
write_job "$work/metis.toml" metis

run() {  # $1 ranks, $2 job, $3 outdir
  "$mpiexec" -n "$1" "$phistar" run "$2" -o "$3" > "$3.log" 2>&1
  echo $?
}
rc=$(run 1 "$work/grid.toml" "$work/r1")
check "1 rank runs to the cap (exit 3)" "[ $rc -eq 3 ]"
datasets="/particles/all/position /particles/all/velocity /particles/all/box/edges /particles/all/volume_sensitivity /contacts/pairs /contacts/normal_force /observables"
for case in "2 grid" "3 grid" "4 grid" "3 metis"; do
  set -- $case
  rc=$(run "$1" "$work/$2.toml" "$work/r$1$2")
  check "$1 ranks ($2) run to the cap (exit 3)" "[ $rc -eq 3 ]"
  check "$1 ranks ($2) log names the partition" "grep -q '$( [ "$2" = metis ] && echo METIS || echo 'rank grid' )' '$work/r$1$2.log'"
  for d in $datasets; do
    check "$1 ranks ($2): $d bitwise equal to 1 rank" \
      "h5diff '$work/r1/sample-0000/final.h5' '$work/r$1$2/sample-0000/final.h5' $d $d > /dev/null"
  done
  if [ "$2" = grid ]; then  # the whole file (written collectively by the K ranks), but the rank count it records
    check "$1 ranks ($2): the whole final.h5 equals the 1-rank one" \
      "h5diff --exclude-path /parameters/ranks '$work/r1/sample-0000/final.h5' '$work/r$1$2/sample-0000/final.h5' > /dev/null"
  fi
  check "$1 ranks ($2): result.json records the rank count" "grep -q '\"ranks\": $1' '$work/r$1$2/sample-0000/result.json'"
done
"$mpiexec" -n 1 "$phistar" stats "$work/r1/sample-0000/final.h5" -o "$work/s1.json" > /dev/null 2>&1
"$mpiexec" -n 2 "$phistar" stats "$work/r1/sample-0000/final.h5" -o "$work/s2.json" > /dev/null 2>&1
check "stats on 2 ranks writes the same JSON as on 1" "cmp -s '$work/s1.json' '$work/s2.json'"
check "result.json holds the statistics" "grep -q '\"z_star\"' '$work/r1/sample-0000/result.json' && grep -q '\"F2\"' '$work/r1/sample-0000/result.json'"
exit $fail
