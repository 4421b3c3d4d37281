#!/usr/bin/env bash
# A disk that fills up during a run (a small tmpfs, filled once the first checkpoints exist): each checkpoint
# that no longer fits is skipped with one line and the run goes on; the final write fails with one line
# (exit 1), no HDF5 error stack on the terminal, the checkpoints kept. Once there is room again, the rerun
# continues from the latest checkpoint and ends bitwise on an uninterrupted run. Needs root (mount); else
# skipped with a message. Also: `seed` onto a full disk is refused before the work (exit 2).
set -u
phistar=$1
source "$(dirname "$0")/../cli/lib.sh"

disk=$work/disk
mkdir -p "$disk"
if ! mount -t tmpfs -o size=8m tmpfs "$disk" 2> /dev/null; then
  echo "SKIPPED: cannot mount a tmpfs here (needs root); the full-disk checks did not run"
  exit 77  # (ctest: SKIP_RETURN_CODE)
fi
trap 'umount "$disk" 2> /dev/null; [ -n "${PHISTAR_TEST_WORK:-}" ] || rm -rf "$work"' EXIT

sed -e 's/^trajectory_steps = 1500$/trajectory_steps = 0/' -e 's/^checkpoint_steps = 1$/checkpoint_steps = 200/' \
  "$fixtures/cli_checkpoint.toml" > "$work/job.toml"
"$phistar" run "$work/job.toml" -o "$work/reference" > "$work/reference.log" 2>&1

"$phistar" run "$work/job.toml" -o "$disk/out" > "$work/full.log" 2> "$work/full.err" &
pid=$!
for _ in $(seq 1 600); do grep -q 'checkpoint  at' "$work/full.log" 2> /dev/null && break; sleep 0.05; done
# The disk fills while the run is stopped between two writes (no temporary file in the folder), so that
# the next writes find it full: the case the room checks decide, deterministically.
for _ in $(seq 1 200); do
  kill -STOP $pid
  ls "$disk/out/sample-0000/" | grep -q '\.tmp$' || break
  kill -CONT $pid; sleep 0.01
done
dd if=/dev/zero of="$disk/filler" bs=64k 2> /dev/null  # until the disk is full
kill -CONT $pid
wait $pid; rc=$?
check "checkpoints that no longer fit are skipped, one line each, and the run goes on" \
  "grep -q 'checkpoint  SKIPPED at' '$work/full.log' && grep -A1 'checkpoint  SKIPPED at' '$work/full.log' | grep -q '^ *tau '"
check "the failed final write: exit 1, one line, no HDF5 stack on the terminal" \
  "[ $rc -eq 1 ] && [ \$(wc -l < '$work/full.err') -eq 1 ] && grep -q 'checkpoints are kept' '$work/full.err' && ! grep -qi 'hdf5-diag' '$work/full.log' '$work/full.err'"
check "the checkpoints taken before the disk filled are kept" \
  "ls '$disk/out/sample-0000/' | grep -q '^checkpoint-.*\.h5$'"
"$phistar" seed "$work/job.toml" -o "$disk/seed.h5" > /dev/null 2> "$work/seed.err"; rc=$?
check "seed onto the full disk is refused before the work (exit 2, one line)" \
  "[ $rc -eq 2 ] && [ \$(wc -l < '$work/seed.err') -eq 1 ] && grep -q 'MB free' '$work/seed.err'"

rm -f "$disk/filler"
"$phistar" run "$work/job.toml" -o "$disk/out" > "$work/again.log" 2>&1; rc=$?
check "with room again, the rerun continues from the latest checkpoint" \
  "grep -q 'continuing from checkpoint-' '$work/again.log'"
check "and ends bitwise on the uninterrupted run" \
  "h5diff --exclude-path /parameters '$work/reference/sample-0000/final.h5' '$disk/out/sample-0000/final.h5' > /dev/null"
exit $fail
