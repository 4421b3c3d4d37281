#!/usr/bin/env bash
# The machine's own ceiling for a K-rank efficiency: one bench_dem run alone, then K independent 1-rank runs at
# the same time (no MPI between them), per round. If K independent copies each keep only x % of the solo rate, a
# K-rank run of the same size per rank cannot keep more than about x % either (shared caches, memory, host).
# Usage: bench/concurrent.sh [ROUNDS (default 3)] [K (default 2)] [bench_dem args (default the 35 k case)]
# Env:   BENCH (default build/bench/bench_dem).
set -euo pipefail

rounds=${1:-3}
copies=${2:-2}
shift $(( $# < 2 ? $# : 2 ))
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--steps 2000 --replicate 2 2 3)
bench=${BENCH:-build/bench/bench_dem}
[ -x "$bench" ] || { echo "$0: no $bench (build first, or set BENCH)" >&2; exit 2; }
out=$(mktemp -d /tmp/phistar_concurrent.XXXXXX)
trap 'rm -rf "$out"' EXIT

figures=()
rate() { grep '^bench_dem' | grep -o '[0-9.e+]* particle-steps/s' | head -1 | cut -d' ' -f1; }
for ((r = 1; r <= rounds; ++r)); do
  solo=$("$bench" "${args[@]}" | rate)
  for ((c = 1; c <= copies; ++c)); do "$bench" "${args[@]}" > "$out/copy$c" & done
  wait
  line="round $r: alone $(awk -v s="$solo" 'BEGIN { printf "%.2f", s / 1e6 }') M particle-steps/s; $copies at once:"
  for ((c = 1; c <= copies; ++c)); do
    v=$(rate < "$out/copy$c")
    line+=$(awk -v v="$v" -v s="$solo" 'BEGIN { printf " %.2f (%.0f%%)", v / 1e6, 100 * v / s }')
  done
  echo "$line"
  figures+=("round${r}_alone=$solo")
  for ((c = 1; c <= copies; ++c)); do figures+=("round${r}_copy$c=$(rate < "$out/copy$c")"); done
done
/usr/bin/env python3 "$(dirname "$0")/record.py" concurrent --command "bench/concurrent.sh $*" \
  --note "particle-steps/s of one bench_dem alone, then of each of the copies run at once" "${figures[@]}"
