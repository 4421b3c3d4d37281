#!/usr/bin/env bash
# A disk that fills during a write, made deterministic by a fault injector (libfailing_writes.so, LD_PRELOAD):
# the reservation of a file's disk space, taken just after it is created and before any data, fails as it
# would once the disk filled after the free-space check. A checkpoint is then skipped with one line and the
# run goes on; the final write and a trajectory frame fail with one line (exit 1): no crash at exit (HDF5 1.10
# crashes in MPI_Finalize once a write inside it has failed), no MPI-IO diagnostics, no temporary left, the
# checkpoints kept — on 1 and 2 ranks.
set -u
phistar=$1
mpiexec=$2
injector=$3
source "$(dirname "$0")/../cli/lib.sh"

sed -e 's/^trajectory_steps = 1500$/trajectory_steps = 0/' -e 's/^checkpoint_steps = 1$/checkpoint_steps = 3000/' \
  "$fixtures/cli_checkpoint.toml" > "$work/job.toml"
clean_err() {  # phistar's one error line, and nothing of HDF5, MPI-IO or a signal
  [ "$(grep -c '^error:' "$1")" -eq 1 ] && ! grep -qi 'hdf5-diag\|mca_\|signal\|segmentation\|pwrite' "$1"
}

PHISTAR_FAIL_PATH='*/checkpoint-*.h5.tmp' PHISTAR_FAIL_RESERVE=1 LD_PRELOAD=$injector \
  "$phistar" run "$work/job.toml" -o "$work/cp" > "$work/cp.log" 2> "$work/cp.err"; rc=$?
check "no room for a checkpoint: SKIPPED in one line, the run goes on to its end" \
  "[ $rc -eq 3 ] && grep -q 'checkpoint  SKIPPED at .*no room on the disk for its' '$work/cp.log' && [ -s '$work/cp/sample-0000/final.h5' ] && [ ! -s '$work/cp.err' ]"
check "and no temporary is left of the skipped ones" \
  "! ls '$work/cp/sample-0000/' | grep -q 'tmp'"

for ranks in 1 2; do
  out=$work/final$ranks
  PHISTAR_FAIL_PATH='*/final.h5.tmp' PHISTAR_FAIL_RESERVE=1 LD_PRELOAD=$injector \
    "$mpiexec" -n $ranks "$phistar" run "$work/job.toml" -o "$out" > "$out.log" 2> "$out.err"; rc=$?
  check "$ranks rank(s), no room for final.h5: exit 1, one line, no crash at exit" \
    "[ $rc -eq 1 ] && clean_err '$out.err' && grep -q 'final.h5: no room on the disk' '$out.err'"
  check "$ranks rank(s): the checkpoints are kept, no final.h5 and no temporary" \
    "ls '$out/sample-0000/' | grep -q '^checkpoint-.*\\.h5$' && [ ! -e '$out/sample-0000/final.h5' ] && ! ls '$out/sample-0000/' | grep -q tmp"
done
# No room for a trajectory frame: the sample stops there (a trajectory with a gap would mislead), one line.
sed -e 's/^checkpoint_steps = 1$/checkpoint_steps = 3000/' "$fixtures/cli_checkpoint.toml" > "$work/traj.toml"
for file in trajectory.h5 trajectory.h5.tmp; do
  PHISTAR_FAIL_PATH="*/$file" PHISTAR_FAIL_RESERVE=1 LD_PRELOAD=$injector \
    "$phistar" run "$work/traj.toml" -o "$work/$file" > /dev/null 2> "$work/$file.err"; rc=$?
  check "no room for $file: exit 1, one line, no crash, no temporary left" \
    "[ $rc -eq 1 ] && clean_err '$work/$file.err' && grep -q 'trajectory.h5: no room on the disk' '$work/$file.err' && ! ls '$work/$file/sample-0000/' | grep -q tmp"
done
# With room again, the rerun continues from the last checkpoint and ends bitwise on an uninterrupted run.
"$phistar" run "$work/job.toml" -o "$work/final1" > "$work/again.log" 2>&1
PHISTAR_FAIL_PATH='*/final.h5.tmp' PHISTAR_RESERVE_LOG=$work/reserved.log LD_PRELOAD=$injector \
  "$phistar" run "$work/job.toml" -o "$work/reference" > /dev/null 2>&1
check "with room again, the rerun continues and ends bitwise on the uninterrupted run" \
  "grep -q 'continuing from checkpoint-' '$work/again.log' && h5diff --exclude-path /parameters '$work/reference/sample-0000/final.h5' '$work/final1/sample-0000/final.h5' > /dev/null"
# The final write reserved more than the file needs (logged by the injector, which lets it through), and the
# finished file takes its own size on the disk: the surplus is given back.
size=$(stat -c %s "$work/reference/sample-0000/final.h5")
check "final.h5's disk space was reserved, more than its size ($size B)" \
  "awk -v s=$size '\$4 == 0 && \$3 > s { ok = 1 } END { exit !ok }' '$work/reserved.log'"
check "and the surplus is given back (its blocks ≈ its size)" \
  "[ \$(( \$(stat -c '%b*%B' '$work/reference/sample-0000/final.h5') )) -lt \$(( $size + 65536 )) ]"
exit $fail
