#!/usr/bin/env bash
# Reruns into a used folder: a series of another job (another n, or only another seed) in OUT stops the run
# before any work — exit 2, one line naming the folder and the keys that differ, nothing in OUT changed —
# and --overwrite starts afresh. A job that differs only in keys that leave the trajectory alone (name, series
# size) keeps the samples. series.csv and sweep.csv carry the job's name and identity; every sample folder
# records its job (job.toml).
set -u
phistar=$1
source "$(dirname "$0")/../cli/lib.sh"

base=$fixtures/cli_tiny.toml
sed -e 's/^n = 256$/n = 300/' "$base" > "$work/bigger.toml"
{ cat "$base"; printf '[job]\nseed = 99\n'; } > "$work/reseeded.toml"
{ cat "$base"; printf '[job]\nname = "renamed"\n[series]\nsamples = 2\n'; } > "$work/renamed.toml"

"$phistar" run "$base" -o "$work/S" --samples 2 > "$work/a.log" 2>&1; rc=$?
check "a first series of 2 samples" "[ $rc -eq 0 ] && [ -s '$work/S/series.csv' ]"
check "each sample folder records its job" \
  "[ -s '$work/S/sample-0000/job.toml' ] && [ -s '$work/S/sample-0001/job.toml' ]"
identity=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "job_identity") c = i } NR == 2 { print $c }' "$work/S/series.csv")
check "series.csv carries the job and its identity (16 hex digits)" \
  "head -1 '$work/S/series.csv' | grep -q ',job,job_identity$' && echo '$identity' | grep -qE '^[0-9a-f]{16}$'"
check "result.json too" "grep -q \"\\\"job_identity\\\": \\\"$identity\\\"\" '$work/S/sample-0000/result.json'"
cp -r "$work/S" "$work/S0"

for other in bigger reseeded; do
  "$phistar" run "$work/$other.toml" -o "$work/S" --samples 2 > "$work/$other.log" 2> "$work/$other.err"; rc=$?
  check "$other: exit 2 before any work, one line naming the folder" \
    "[ $rc -eq 2 ] && [ \$(wc -l < '$work/$other.err') -eq 1 ] && grep -q '^error: $work/S/sample-0000 holds a sample of another job' '$work/$other.err' && ! grep -q 'LS growth\|kept' '$work/$other.log'"
  check "$other: nothing in the folder changed" "diff -r '$work/S' '$work/S0' > /dev/null"
done
check "the differing keys are named, with both values" \
  "grep -q 'system.n = 300 vs 256' '$work/bigger.err' && grep -q 'job.seed = 99 vs' '$work/reseeded.err'"

"$phistar" run "$work/renamed.toml" -o "$work/S" > "$work/renamed.log" 2>&1; rc=$?
check "a job differing only in its name and series size keeps the samples" \
  "[ $rc -eq 0 ] && [ \$(grep -c 'finished before' '$work/renamed.log') -eq 2 ]"

"$phistar" run "$work/bigger.toml" -o "$work/S" --samples 1 --overwrite > "$work/over.log" 2>&1; rc=$?
check "--overwrite starts afresh: the other job's samples are gone, the new one is run" \
  "[ $rc -eq 0 ] && grep -q 'LS growth' '$work/over.log' && [ ! -e '$work/S/sample-0001' ] && grep -q '^n = 300$' '$work/S/sample-0000/job.toml'"
"$phistar" run "$base" -o "$work/S" --overwrite --resume > /dev/null 2> "$work/both.err"; rc=$?
check "--overwrite and --resume exclude each other (exit 2, said)" \
  "[ $rc -eq 2 ] && grep -q 'excludes' '$work/both.err'"

# A sweep: each series folder is checked before the first series runs; sweep.csv names job and identity.
cat > "$work/sweep.toml" <<TOML
$(cat "$base")
[sweep]
"system.n" = [256, 300]
TOML
"$phistar" run "$work/sweep.toml" -o "$work/W" > "$work/w.log" 2>&1; rc=$?
check "a sweep's sweep.csv carries each series' job and identity" \
  "[ $rc -eq 0 ] && head -1 '$work/W/sweep.csv' | grep -q ',job,job_identity$' && [ \$(grep -cE ',[0-9a-f]{16}$' '$work/W/sweep.csv') -eq 2 ]"
printf '[job]\nseed = 5\n' >> "$work/sweep.toml"
"$phistar" run "$work/sweep.toml" -o "$work/W" > "$work/w2.log" 2> "$work/w2.err"; rc=$?
check "a sweep over a used folder of another job stops before its first series" \
  "[ $rc -eq 2 ] && grep -q 'job.seed = 5 vs' '$work/w2.err' && ! grep -q 'LS growth' '$work/w2.log'"
exit $fail
