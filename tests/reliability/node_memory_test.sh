#!/usr/bin/env bash
# The memory estimate counts every rank of a node: a job whose seeding rank alone would fit here, but not
# with the second rank's share of the DEM stage beside it, is refused under `mpirun -n 2` (exit 2, one line
# naming the node's ranks), before anything is allocated or written (an estimate of rank 0's need alone would
# have let it start). N is chosen from this machine's MemAvailable (rank 0 alone needs about 3/4 of it).
set -u
phistar=$1
mpiexec=$2
source "$(dirname "$0")/../cli/lib.sh"

kb=$(awk '/^MemAvailable:/ { print $2 }' /proc/meminfo)
# Rank 0's peak ≈ 64 MB + 1320 B a grain on 2 ranks; both ranks ≈ 128 MB + 2570 B a grain.
n=$(awk -v kb="$kb" 'BEGIN { printf "%d", 0.75 * kb * 1024 / 1320 }')
if [ "$n" -gt 100000000 ] || [ "$kb" -lt 1000000 ]; then
  echo "SKIPPED: MemAvailable $kb kB gives N = $n, outside what one job allows; the node check was not tried"
  exit 77
fi
sed -e "s/^n = 256$/n = $n/" "$fixtures/cli_tiny.toml" > "$work/big.toml"
start=$(date +%s)
timeout 120 "$mpiexec" -n 2 "$phistar" run "$work/big.toml" -o "$work/out" > "$work/two.log" 2> "$work/two.err"
rc=$?
# (mpiexec adds its own lines about the ranks' exit status: phistar's are those that begin "error:".)
check "2 ranks on one node: refused with the node's estimate (exit 2, one line) — N = $n" \
  "[ $rc -eq 2 ] && [ \$(grep -c '^error:' '$work/two.err') -eq 1 ] && ! grep -qi 'bad_alloc\|signal' '$work/two.err' && grep -q 'of memory on the node of rank 0 (2 ranks, 1 of them seeding' '$work/two.err'"
check "before any work (within 60 s) and with nothing written" \
  "[ \$(( \$(date +%s) - start )) -lt 60 ] && [ ! -e '$work/out' ]"
# Two groups of one rank each seed at once: both seeding peaks count.
timeout 120 "$mpiexec" -n 2 "$phistar" run "$work/big.toml" -o "$work/out2" --ranks-per-sample 1 --samples 2 \
  > /dev/null 2> "$work/groups.err"
rc=$?
check "2 groups of 1 rank: both seeding ranks counted" \
  "[ $rc -eq 2 ] && grep -q '(2 ranks, 2 of them seeding' '$work/groups.err'"
exit $fail
