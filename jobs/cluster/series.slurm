#!/bin/bash
# One series of a job on a SLURM cluster: `sbatch jobs/cluster/series.slurm JOB.toml OUTDIR [RANKS_PER_SAMPLE]`.
# With RANKS_PER_SAMPLE = R (it must divide the task count), the tasks form groups of R that run different
# samples at once — use R = 1–4 for N ≲ 5000, and one group (R = all tasks) for large N. Outputs:
# OUTDIR/sample-XXXX/{final.h5,result.json} and OUTDIR/series.csv. To resume after a time-out or a crash,
# submit the same command again: finished samples (validated) are kept, the one in flight is redone.
#SBATCH --job-name=phistar-series
#SBATCH --ntasks=16
#SBATCH --time=04:00:00
#SBATCH --output=%x-%j.out
set -euo pipefail
job=${1:?usage: sbatch series.slurm JOB.toml OUTDIR [RANKS_PER_SAMPLE]}
out=${2:?usage: sbatch series.slurm JOB.toml OUTDIR [RANKS_PER_SAMPLE]}
per_sample=${3:-$SLURM_NTASKS}
phistar=${PHISTAR:-$SLURM_SUBMIT_DIR/build/app/phistar}
srun "$phistar" run "$job" -o "$out" --ranks-per-sample "$per_sample"
