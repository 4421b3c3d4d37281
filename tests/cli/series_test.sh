#!/usr/bin/env bash
# Series runs end to end: `phistar run --samples M` writes M samples and series.csv (rows, mean, std); a rerun
# keeps finished samples; a corrupted sample is redone bit for bit; a series killed (SIGKILL) in the middle of a
# sample resumes and ends with the same results as an uninterrupted one; ensemble mode on 2 ranks (2 groups of 1
# rank) writes bitwise the samples of the sequential run; a sweep job runs one series per point.
set -u
phistar=$1
mpiexec=$2
source "$(dirname "$0")/lib.sh"

cp "$fixtures/cli_series.toml" "$work/job.toml"
columns() { cut -d, -f1-3 "$1"; }  # sample, equilibrated, phi_star (wall times differ between runs)

"$phistar" run "$work/job.toml" -o "$work/a" > "$work/a.log"; rc=$?
check "a series of 3 runs to the cap (exit 3)" "[ $rc -eq 3 ]"
check "series.csv: header, 3 rows, mean, std" "[ \$(wc -l < '$work/a/series.csv') -eq 6 ] && grep -q '^mean,' '$work/a/series.csv' && grep -q '^std,' '$work/a/series.csv'"
check "series.csv has the statistics and the code's revision" "head -1 '$work/a/series.csv' | grep -q 'steps.*collisions_per_grain.*z_star.*F_11.*q6.*,git_revision,job,job_identity\$'"
cp "$work/a/series.csv" "$work/first.csv"
"$phistar" run "$work/job.toml" -o "$work/a" > "$work/a2.log"
check "a rerun keeps every finished sample" "[ \$(grep -c 'finished before' '$work/a2.log') -eq 3 ]"
check "the rerun writes the same series.csv" "cmp -s '$work/first.csv' '$work/a/series.csv'"
cp "$work/a/sample-0001/final.h5" "$work/kept.h5"
echo '{"truncated": ' > "$work/a/sample-0001/result.json"
"$phistar" run "$work/job.toml" -o "$work/a" > "$work/a3.log"
check "a corrupted sample is redone, the others kept" "[ \$(grep -c 'finished before' '$work/a3.log') -eq 2 ] && grep -q '(sample 1,' '$work/a3.log'"
check "the redone sample is bitwise the same" "h5diff '$work/kept.h5' '$work/a/sample-0001/final.h5' /particles/all/position /particles/all/position > /dev/null"
"$phistar" run "$work/job.toml" -o "$work/a" --sample 1 --samples 2 2> "$work/err.txt"; rc=$?
check "--sample and --samples together exit 2" "[ $rc -eq 2 ]"

# Kill in the middle of sample 1, then resume.
"$phistar" run "$work/job.toml" -o "$work/b" > "$work/b.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -s "$work/b/sample-0000/result.json" ] && grep -q '(sample 1,' "$work/b.log" && break
  sleep 0.1
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
check "the kill landed inside sample 1" "[ ! -e '$work/b/sample-0001/result.json' ] && [ ! -e '$work/b/series.csv' ]"
"$phistar" run "$work/job.toml" -o "$work/b" > "$work/b2.log"
check "the resumed series keeps sample 0 and redoes 1 and 2" "[ \$(grep -c 'finished before' '$work/b2.log') -eq 1 ]"
check "interrupted + resumed = uninterrupted" "diff <(columns '$work/a/series.csv' | head -4) <(columns '$work/b/series.csv' | head -4)"
"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/e" --ranks-per-sample 1 > "$work/e.log" 2>&1
check "ensemble mode names its groups" "grep -q '2 groups of 1 rank' '$work/e.log'"
check "ensemble series = sequential series" "diff <(columns '$work/a/series.csv' | head -4) <(columns '$work/e/series.csv' | head -4)"
for k in 0 1 2; do
  check "ensemble sample $k bitwise = sequential" \
    "h5diff '$work/a/sample-000$k/final.h5' '$work/e/sample-000$k/final.h5' /particles/all/position /particles/all/position > /dev/null"
done
"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/f" --ranks-per-sample 3 2> "$work/err2.txt"; rc=$?
check "--ranks-per-sample that does not divide the ranks exits 2" "[ $rc -eq 2 ] && grep -q 'must divide' '$work/err2.txt'"
# A sweep: two values of N, each a series in its own folder; the n = 256 series is the plain job's sample 0.
{ sed '/^\[series\]/,$d' "$work/job.toml"; printf '[series]\nsamples = 1\n[sweep]\n"system.n" = [200, 256]\n'; } > "$work/sweep.toml"
"$phistar" check "$work/sweep.toml" > "$work/sweep_check.txt"
check "check lists the sweep's series" "grep -q 'a sweep of 2 series' '$work/sweep_check.txt' && grep -q '^#   n=200$' '$work/sweep_check.txt'"
"$phistar" run "$work/sweep.toml" -o "$work/s" > "$work/s.log"; rc=$?
check "the sweep runs (exit 3: time cap)" "[ $rc -eq 3 ]"
check "one folder per point, each a series" "[ -s '$work/s/n=200/series.csv' ] && [ -s '$work/s/n=256/series.csv' ]"
check "the points have their N" "grep -q '\"grains\": 200' '$work/s/n=200/sample-0000/result.json' && grep -q '\"grains\": 256' '$work/s/n=256/sample-0000/result.json'"
check "sweep.csv: header and a row per series" "[ \$(wc -l < '$work/s/sweep.csv') -eq 3 ] && head -1 '$work/s/sweep.csv' | grep -q '^system.n,samples,equilibrated,phi_star_mean' && grep -Eq ',n=256,([0-9a-f]{40}|unknown),[^,]*,[0-9a-f]{16}$' '$work/s/sweep.csv'"
check "the n = 256 point is bitwise the plain job's sample 0" \
  "h5diff '$work/a/sample-0000/final.h5' '$work/s/n=256/sample-0000/final.h5' /particles/all/position /particles/all/position > /dev/null"
"$phistar" run "$work/sweep.toml" -o "$work/s" > "$work/s2.log"
check "a rerun of the sweep keeps every finished sample" "[ \$(grep -c 'finished before' '$work/s2.log') -eq 2 ]"
"$phistar" seed "$work/sweep.toml" -o "$work/x.h5" 2> "$work/s_err.txt"; rc=$?
check "phistar seed refuses a sweep (exit 2, says why)" "[ $rc -eq 2 ] && grep -q 'is a sweep' '$work/s_err.txt'"
exit $fail
