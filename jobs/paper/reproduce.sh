#!/usr/bin/env bash
# Runs every series of the paper's Table 1 (jobs/paper/*.toml) and writes the finite-size-scaling report.
#   jobs/paper/reproduce.sh [OUTROOT=paper-out] [RANKS=2] [RANKS_PER_SAMPLE=1] [CODE ...]
# Each series goes to OUTROOT/<CODE>/ (resumable: rerun the same command after an interruption); the report
# (Table 1 beside the paper, fits, Figure 3) to OUTROOT/report/. Needs the build (build/app/phistar) and
# Debian's python3-numpy/scipy/matplotlib (.ci/install-deps).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-paper-out}
ranks=${2:-2}
per_sample=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
codes=("$@")
[ ${#codes[@]} -gt 0 ] || codes=(E20 D10 D20 D21 C00 C01 C10 C11 C20 B10 B11 B20 B21 A00 A01)  # small first
phistar=${PHISTAR:-$root/build/app/phistar}
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$out"
start=$(date +%s)
for code in "${codes[@]}"; do
  t0=$(date +%s)
  status=0
  mpirun -np "$ranks" --oversubscribe "$phistar" run "$here/$code.toml" -o "$out/$code" --ranks-per-sample "$per_sample" \
    > "$out/$code.log" 2>&1 || status=$?
  echo "$code: exit $status, $(( $(date +%s) - t0 )) s ($(tail -1 "$out/$code.log"))"
  [ $status -eq 0 ] || [ $status -eq 3 ] || exit $status  # 3: some sample hit the time cap (kept, marked)
done
/usr/bin/python3 "$root/jobs/fss.py" "${codes[@]/#/$out/}" -o "$out/report"
echo "Table 1: $(( $(date +%s) - start )) s on $ranks ranks"
