#!/usr/bin/env bash
# Runs every series of the paper's Table 1 (jobs/paper/*.toml) and writes the finite-size-scaling report.
#   jobs/paper/reproduce.sh [OUTROOT=paper-out] [RANKS=2] [RANKS_PER_SAMPLE=1] [CODE ...]
# The samples of all the series form one queue, the longest first, run RANKS / RANKS_PER_SAMPLE at a time (each
# sample alone, or under `mpirun -np RANKS_PER_SAMPLE`), so that the cores stay busy until the last few short
# samples; then one pass per series collects its samples into OUTROOT/<CODE>/series.csv. Everything resumes:
# rerun the same command after an interruption (finished samples are kept, partial ones redone). The report
# (Table 1 beside the paper, fits, Figure 3) goes to OUTROOT/report/. Needs the build (build/app/phistar) and
# Debian's python3-numpy/scipy/matplotlib (.ci/install-deps). Sample logs: OUTROOT/logs/<CODE>-<k>.log.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-paper-out}
ranks=${2:-2}
per_sample=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
codes=("$@")
# Longest samples first, so that the queue ends on short ones. Mean seconds per sample on one core
# at κ = 1e4 (bench/RESULTS.md, 2026-12-13 "sixth session"): A00 216, A01 93, B20 49, B10 30, B21 58,
# B11 39, C00 16, C11 18, C01 14, C10 10, C20 13, D21 4.9, D20 6.4, D10 5.3, E20 2.4. At κ = 3e4 (the
# jobs' stiffness since 2026-12-20) the times grow, A00's most (docs/user-guide.md); the order is not re-measured.
[ ${#codes[@]} -gt 0 ] || codes=(A00 A01 B20 B10 B21 B11 C00 C11 C01 C10 C20 D21 D20 D10 E20)
phistar=${PHISTAR:-$root/build/app/phistar}
[ -x "$phistar" ] || { echo "$0: no phistar executable at $phistar (build first, or set PHISTAR)" >&2; exit 2; }
(( per_sample >= 1 && ranks % per_sample == 0 )) || { echo "$0: RANKS ($ranks) must be a multiple of RANKS_PER_SAMPLE ($per_sample)" >&2; exit 2; }
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$out/logs"
start=$(date +%s)

# The queue: one line "CODE k" per sample, M read from the job's [series] samples.
queue=$(mktemp)
trap 'rm -f "$queue"' EXIT
for code in "${codes[@]}"; do
  job=$here/$code.toml
  [ -r "$job" ] || { echo "$0: no job file $job" >&2; exit 2; }
  m=$(sed -n 's/^samples *= *\([0-9][0-9]*\).*/\1/p' "$job" | head -1)
  [ -n "$m" ] || { echo "$0: $job has no [series] samples = M" >&2; exit 2; }
  for (( k = 0; k < m; ++k )); do echo "$code $k"; done >> "$queue"
done

# One sample; exit status 3 (hit the time cap: kept, marked not equilibrated) is not a failure.
run_one() {
  local code=$1 k=$2 status=0
  if (( per_sample > 1 )); then
    mpirun -np "$per_sample" --oversubscribe "$phistar" run "$here/$code.toml" -o "$out/$code" --sample "$k" \
      > "$out/logs/$code-$k.log" 2>&1 || status=$?
  else
    "$phistar" run "$here/$code.toml" -o "$out/$code" --sample "$k" > "$out/logs/$code-$k.log" 2>&1 || status=$?
  fi
  echo "$code sample $k: exit $status ($(grep -m1 '^  result' "$out/logs/$code-$k.log" | sed 's/^ *//'))"
  [ $status -eq 0 ] || [ $status -eq 3 ]
}
export -f run_one
export here out phistar per_sample
status=0
xargs -P $(( ranks / per_sample )) -L 1 bash -c 'run_one "$@"' _ < "$queue" || status=$?
[ $status -eq 0 ] || { echo "$0: some sample failed (logs in $out/logs/)" >&2; exit 1; }

# Collect: every sample is found finished, series.csv written.
for code in "${codes[@]}"; do
  s=0
  "$phistar" run "$here/$code.toml" -o "$out/$code" > "$out/logs/$code-series.log" 2>&1 || s=$?
  [ $s -eq 0 ] || [ $s -eq 3 ] || { echo "$0: collecting $code failed (exit $s, $out/logs/$code-series.log)" >&2; exit $s; }
  tail -1 "$out/logs/$code-series.log"
done
/usr/bin/python3 "$root/jobs/fss.py" "${codes[@]/#/$out/}" -o "$out/report"
echo "Table 1: $(( $(date +%s) - start )) s on $ranks ranks"
