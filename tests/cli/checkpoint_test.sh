#!/usr/bin/env bash
# Checkpoint / restart end to end (issue #6). A 2-rank run with a checkpoint at every progress line is killed
# (SIGKILL to its whole process group) once two checkpoints exist; the rerun continues from the latest one and
# writes bitwise the final state of an uninterrupted run — on 2 ranks, and on 1 rank from the 2-rank checkpoint.
# A truncated or corrupted latest checkpoint is reported and the previous one is used, again bitwise. Checkpoints
# do not change the trajectory; an equilibrated sample keeps none, one stopped by the time cap keeps its state there,
# which a rerun with a larger max_time continues, bitwise. The kill comes on a stiffness-continuation ramp. The
# trajectory file (a frame every 1500 steps) of a resumed run is bitwise the uninterrupted one's (frames after the
# checkpoint are dropped on resume).
set -u
phistar=$1
mpiexec=$2
source "$(dirname "$0")/lib.sh"

write_job() {  # $1 file, $2 checkpoint_steps, $3 trajectory_steps
  sed -e "s/^checkpoint_steps = 1$/checkpoint_steps = $2/" -e "s/^trajectory_steps = 1500$/trajectory_steps = $3/" \
    "$fixtures/cli_checkpoint.toml" > "$1"
}
write_job "$work/job.toml" 1 1500
write_job "$work/plain.toml" 0 0
final() { echo "$work/$1/sample-0000/final.h5"; }
same() {  # whole final states and trajectories, bit for bit, but the rank count they record
  h5diff --exclude-path /parameters/ranks "$(final "$1")" "$(final "$2")" > /dev/null &&
    h5diff "$work/$1/sample-0000/trajectory.h5" "$work/$2/sample-0000/trajectory.h5" > /dev/null
}

"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/a" > "$work/a.log" 2>&1
check "the uninterrupted 2-rank run ends at the cap (exit 3) and took checkpoints" "[ $? -eq 3 ] && grep -q 'checkpoint  at' '$work/a.log'"
steps=$(h5dump -d /particles/all/position/step -y -w 0 "$work/a/sample-0000/trajectory.h5" | grep -A1 DATA | tail -1 | tr -d ' ')
check "the trajectory has a frame every 1500 steps from step 0 (H5MD step dataset)" "[ \"\$(echo '$steps' | cut -d, -f1-3)\" = '0,1500,3000' ]"
check "the settling drag switched on before the first checkpoint" \
  "grep -n 'settling\|checkpoint  at' '$work/a.log' | head -1 | grep -q settling"
check "the second stiffness stage began, and checkpoints were taken on its ramp" \
  "grep -A100000 '^  stiffness' '$work/a.log' | grep -q 'checkpoint  at'"
check "a sample stopped by the time cap keeps its state at the cap as a checkpoint" \
  "grep -q '(the time cap): checkpoint-' '$work/a.log' && ls '$work/a/sample-0000/' | grep -q '^checkpoint-.*\.h5\$'"
cp1=$(ls "$work/a/sample-0000/"checkpoint-*.h5 | head -1)
"$phistar" stats "$cp1" > "$work/stats-cp.txt" 2>&1; rc=$?
check "stats of a checkpoint exits 2 and says run continues it (it is neither a final state nor a seed)" \
  "[ $rc -eq 2 ] && grep -q 'a checkpoint, not a final state' '$work/stats-cp.txt'"
"$phistar" run "$work/plain.toml" -o "$work/p" > "$work/p.log" 2>&1
check "checkpoints do not change the trajectory (plain 1-rank run = checkpointed 2-rank run)" \
  "h5diff --exclude-path /parameters/ranks --exclude-path /parameters/job '$(final a)' '$(final p)' > /dev/null"

sed 's/^checkpoint_steps = 0/checkpoint_steps = 0\ncheckpoint_minutes = 0/' "$work/plain.toml" > "$work/off.toml"
"$phistar" run "$work/off.toml" -o "$work/o" > "$work/o.log" 2>&1
check "with checkpoints off, a sample stopped by the cap keeps none" \
  "grep -q '\"equilibrated\": false' '$work/o/sample-0000/result.json' && ! ls '$work/o/sample-0000/' | grep -q checkpoint"

# A larger cap continues the capped sample from its checkpoint (max_time does not change the trajectory), bitwise
# the run made with that cap from the start; the same cap again keeps it.
sed 's/^max_time = 40/max_time = 46/' "$work/job.toml" > "$work/longer.toml"
cp -r "$work/a" "$work/x"
"$mpiexec" -n 2 "$phistar" run "$work/longer.toml" -o "$work/x" > "$work/x.log" 2>&1; rc=$?
"$phistar" run "$work/longer.toml" -o "$work/l" > "$work/l.log" 2>&1
check "a larger max_time continues the capped sample from its checkpoint at the cap" \
  "[ $rc -eq 3 ] && grep -q 'stopped at the time cap before (tau 40.0): on to max_time = 46 tau' '$work/x.log' && grep -q 'continuing from checkpoint-' '$work/x.log'"
check "continued to the larger cap = one run with that cap, bitwise (the trajectory keeps the first run's job text)" \
  "h5diff --exclude-path /parameters/ranks '$(final x)' '$(final l)' > /dev/null && h5diff --exclude-path /parameters/job '$work/x/sample-0000/trajectory.h5' '$work/l/sample-0000/trajectory.h5' > /dev/null"
"$phistar" run "$work/longer.toml" -o "$work/x" > "$work/x2.log" 2>&1
check "the same cap again keeps the sample" "grep -q 'finished before (Phi\* = [0-9.]*, not equilibrated at the time cap): kept' '$work/x2.log'"
# A cap just past the saved one (no check on the way: the saved last check is reported), and a rerun that finds no
# result.json beside the checkpoint at the cap (killed while writing the outputs): that checkpoint is passed over.
sed 's/^max_time = 40/max_time = 40.2/' "$work/job.toml" > "$work/nudge.toml"
cp -r "$work/a" "$work/y"
"$phistar" run "$work/nudge.toml" -o "$work/y" > "$work/y.log" 2>&1
"$phistar" run "$work/nudge.toml" -o "$work/n" > "$work/n.log" 2>&1
check "continued past the cap without a check on the way = one run with that cap, bitwise (the last check restored)" \
  "grep -q 'continuing from checkpoint-' '$work/y.log' && h5diff --exclude-path /parameters/ranks '$(final y)' '$(final n)' > /dev/null && [ \"\$(grep -o '\"criteria\".*' '$work/y/sample-0000/result.json')\" = \"\$(grep -o '\"criteria\".*' '$work/n/sample-0000/result.json')\" ]"
cp -r "$work/a" "$work/z" && rm "$work/z/sample-0000/result.json"
"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/z" > "$work/z.log" 2>&1
check "a checkpoint at or past the job's cap is passed over (kept), the one before it used, bitwise" \
  "grep -q 'not before this job.s max_time = 40 tau: kept, not used' '$work/z.log' && grep -q 'continuing from checkpoint-' '$work/z.log' && same a z"

"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/b" > "$work/b.log" 2>&1 &
pid=$!
for _ in $(seq 1 1200); do  # two checkpoints on the ramp
  [ "$(grep -A100000 '^  stiffness' "$work/b.log" 2> /dev/null | grep -c 'checkpoint  at')" -ge 2 ] && break
  sleep 0.05
done
# SIGKILL to mpiexec and to both ranks at once (Open MPI puts the ranks in process groups of their own), and
# nothing goes on until none of them is left.
pkill -9 -f -- "-o $work/b" 2> /dev/null
wait $pid 2> /dev/null
for _ in $(seq 1 100); do pgrep -f -- "-o $work/b" > /dev/null || break; sleep 0.05; done
check "the kill landed between checkpoints, before the end" \
  "[ ! -e '$work/b/sample-0000/result.json' ] && [ \$(ls '$work/b/sample-0000/' | grep -c '^checkpoint-.*\.h5\$') -ge 2 ]"
for c in c d e g; do cp -r "$work/b" "$work/$c"; done

"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/b" --resume > "$work/b2.log" 2>&1
check "the rerun continues from the latest checkpoint" "grep -q 'continuing from checkpoint-' '$work/b2.log'"
check "killed + resumed on 2 ranks = uninterrupted, bitwise" "same a b"

"$phistar" run "$work/job.toml" -o "$work/c" > "$work/c2.log" 2>&1
check "resumed on 1 rank from the 2-rank checkpoint = uninterrupted, bitwise" "grep -q 'continuing from' '$work/c2.log' && same a c"

latest=$(ls "$work/d/sample-0000/"checkpoint-*.h5 | sort | tail -1)
truncate -s $(( $(stat -c %s "$latest") * 6 / 10 )) "$latest"
"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/d" > "$work/d2.log" 2>&1
check "a truncated checkpoint is reported and the previous one used" \
  "grep -q \"$(basename "$latest"): not usable\" '$work/d2.log' && grep -q 'continuing from checkpoint-' '$work/d2.log'"
check "resumed from the previous checkpoint = uninterrupted, bitwise" "same a d"

latest=$(ls "$work/e/sample-0000/"checkpoint-*.h5 | sort | tail -1)
size=$(stat -c %s "$latest")
printf '\xff\xff\xff\xff\xff\xff\xff\xff' | dd of="$latest" bs=1 seek=$(( size / 2 )) conv=notrunc status=none
"$phistar" run "$work/job.toml" -o "$work/e" > "$work/e2.log" 2>&1
check "a corrupted checkpoint (8 bytes overwritten) is reported" "grep -q \"$(basename "$latest"): not usable\" '$work/e2.log'"
check "and the run resumed from the previous one = uninterrupted, bitwise" "same a e"

write_job "$work/other.toml" 1 1500
sed -i -e 's/stiffness = 1e4/stiffness = 5e3/' -e 's/continuation_start = 1e3/continuation_start = 5e2/' \
  "$work/other.toml"  # a longer time step: its checkpoints have fewer steps than the rejected ones
cp -r "$work/g" "$work/g0"
"$phistar" run "$work/other.toml" -o "$work/g" > "$work/g1.log" 2>&1; rc=$?
check "a sample folder of another job stops the run before any work (exit 2), naming the keys that differ" \
  "[ $rc -eq 2 ] && grep -q 'holds a sample of another job' '$work/g1.log' && grep -q 'dem.stiffness = 5000.0 vs 10000.0' '$work/g1.log' && diff -r '$work/g' '$work/g0' > /dev/null"
# A checkpoint of another job in a folder recorded as this job's (copied there by hand): set aside, never used.
"$phistar" check "$work/other.toml" > "$work/g/sample-0000/job.toml"
"$phistar" run "$work/other.toml" -o "$work/g" > "$work/g2.log" 2>&1
check "a checkpoint of a different job is not used: the sample starts again" \
  "grep -q 'made by a different job' '$work/g2.log' && ! grep -q 'continuing from' '$work/g2.log' && grep -q 'LS growth' '$work/g2.log'"
check "the rejected checkpoints are set aside, and the new run's own are not deleted because of them" \
  "[ \$(ls '$work/g/sample-0000/' | grep -c '\.rejected\$') -ge 2 ] && grep -q 'checkpoint  at' '$work/g2.log' && ! grep -q ' 0.00 MB' '$work/g2.log'"
old="$(dirname "$0")/../data/checkpoints/format3"  # a checkpoint of the format before the stiffness continuation
mkdir -p "$work/f3/sample-0000" && cp "$old/checkpoint-000000009004.h5" "$work/f3/sample-0000/"
"$phistar" run "$old/job.toml" -o "$work/f3" > "$work/f3.log" 2>&1; rc=$?
check "a format-3 checkpoint (no stiffness stages) is continued to the end" \
  "[ $rc -eq 0 ] && grep -q 'continuing from checkpoint-000000009004.h5' '$work/f3.log' && grep -q '\"equilibrated\": true' '$work/f3/sample-0000/result.json'"
check "an equilibrated sample keeps no checkpoint" "! ls '$work/f3/sample-0000/' | grep -q checkpoint"
# Formats 4 and 5, made by the phistar of their day at the time cap of a run of the same job: continued, they
# end bitwise on a fresh run of the current phistar (the physics has not changed since they were made).
formats="$(dirname "$0")/../data/checkpoints"
"$phistar" run "$formats/format5/job.toml" -o "$work/fresh" > "$work/fresh.log" 2>&1
for f in 4 5; do
  mkdir -p "$work/f$f/sample-0000" && cp "$formats/format$f/checkpoint-000000009454.h5" "$work/f$f/sample-0000/"
  "$mpiexec" -n 2 "$phistar" run "$formats/format$f/job.toml" -o "$work/f$f" > "$work/f$f.log" 2>&1; rc=$?
  check "a format-$f checkpoint is continued on 2 ranks, bitwise to a fresh run's end" \
    "[ $rc -eq 0 ] && grep -q 'continuing from checkpoint-000000009454.h5' '$work/f$f.log' && h5diff --exclude-path /parameters '$(final fresh)' '$(final f$f)' > /dev/null"
done
"$phistar" run "$work/job.toml" -o "$work/nothing-here" --resume 2> "$work/r.err"; rc=$?
check "--resume with nothing to continue exits 2 and says so" "[ $rc -eq 2 ] && grep -q 'holds no earlier run' '$work/r.err'"
exit $fail
