#!/bin/bash
# A sweep as a SLURM job array: one array task per job file, each a series in its own folder.
#   ls jobs/paper/*.toml > sweep.txt
#   sbatch --array=1-$(wc -l < sweep.txt) jobs/cluster/sweep.slurm sweep.txt OUTROOT [RANKS_PER_SAMPLE]
# Task i runs the i-th job of the list into OUTROOT/<job file name without .toml>/ (resumable as in
# series.slurm). Then: /usr/bin/python3 jobs/fss.py OUTROOT/* -o OUTROOT/report
# (A [sweep] job file runs all its series in one allocation with series.slurm; this array runs job files side by side.)
#SBATCH --job-name=phistar-sweep
#SBATCH --ntasks=8
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
list=${1:?usage: sbatch --array=1-K sweep.slurm LIST OUTROOT [RANKS_PER_SAMPLE]}
root=${2:?usage: sbatch --array=1-K sweep.slurm LIST OUTROOT [RANKS_PER_SAMPLE]}
per_sample=${3:-$SLURM_NTASKS}
job=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$list")
[ -n "$job" ] || { echo "no line $SLURM_ARRAY_TASK_ID in $list" >&2; exit 2; }
phistar=${PHISTAR:-$SLURM_SUBMIT_DIR/build/app/phistar}
srun "$phistar" run "$job" -o "$root/$(basename "$job" .toml)" --ranks-per-sample "$per_sample"
