#!/usr/bin/env bash
# Output costs (issue #6): a 30 000-grain binary state (p = 0.5, D/d = 3) run for a few τ with a checkpoint at
# every progress line, on 1 and 2 ranks: time and size of each checkpoint and of final.h5 (written collectively),
# the checkpoint cost at the default interval (10 wall-minutes) and bytes per grain.
#   bench/output_bench.sh [BUILD=build] [OUT=/tmp/phistar-output-bench]
set -euo pipefail
build=${1:-build}
out=${2:-/tmp/phistar-output-bench}
mkdir -p "$out"
cat > "$out/job.toml" <<'JOB'
[job]
name = "output_bench"
seed = 4
[system]
n = 30000
size_ratio = 3.0
large_fraction = 0.5
[placement]
phi = 0.05
[agitation]
phi = 0.66
growth_rate = 0.05
[dem]
stiffness = 1e4
max_time = 2
phi_drift_window = 1
progress_interval = 0.5
[output]
checkpoint_steps = 1
JOB
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
figures=()
for ranks in 1 2; do
  rm -rf "$out/r$ranks"
  mpirun -np $ranks --oversubscribe "$build/app/phistar" run "$out/job.toml" -o "$out/r$ranks" > "$out/r$ranks.log" 2>&1 || true
  echo "== $ranks rank(s)"
  grep -E "checkpoint  at|wrote  " "$out/r$ranks.log"
  awk -v r=$ranks '/checkpoint  at/ { for (i = 1; i <= NF; ++i) { if ($i == "MB") mb = $(i - 1); if ($i == "s") t = $(i - 1) }
                     sum += t; n += 1; size = mb }
       END { if (n) printf "checkpoint: mean %.3f s for %.2f MB (%.0f MB/s, %.0f B/grain); cost at the 10-min default: %.4f %%\n",
                         sum / n, size, size / (sum / n), size * 1e6 / 30000, 100 * (sum / n) / 600 }' "$out/r$ranks.log" |
    tee "$out/summary$ranks"
  figures+=("checkpoint_seconds_${ranks}r=$(grep -o 'mean [0-9.]* s' "$out/summary$ranks" | cut -d' ' -f2)")
  figures+=("checkpoint_MB_${ranks}r=$(grep -o 'for [0-9.]* MB' "$out/summary$ranks" | cut -d' ' -f2)")
done
/usr/bin/env python3 "$(dirname "$0")/record.py" output --command "bench/output_bench.sh $*" \
  --note "checkpoints of an N = 3e4 DEM state, written collectively" "${figures[@]}"
