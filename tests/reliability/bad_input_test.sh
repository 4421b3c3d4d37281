#!/usr/bin/env bash
# Careless input that once crashed, hung silently or wrote half a result: each gives exit 2 and one line that
# names what is wrong, before any work, and writes nothing.
set -u
phistar=$1
source "$(dirname "$0")/../cli/lib.sh"
base=$fixtures/cli_tiny.toml

one_line() { [ "$(wc -l < "$1")" -eq 1 ] && ! grep -qi 'hdf5-diag\|sanitizer\|terminate\|segmentation' "$1"; }

mkdir "$work/a_dir.toml"
"$phistar" check "$work/a_dir.toml" 2> "$work/dir.err"; rc=$?
check "a directory given as the job file is said to be one" \
  "[ $rc -eq 2 ] && one_line '$work/dir.err' && grep -q 'is a directory, not a job file' '$work/dir.err'"

mkdir "$work/existing"
start=$(date +%s)
"$phistar" seed "$base" -o "$work/existing" > /dev/null 2> "$work/seed_dir.err"; rc=$?
check "seed -o an existing directory is refused before the seeding" \
  "[ $rc -eq 2 ] && one_line '$work/seed_dir.err' && grep -q 'is a directory; a file name is meant' '$work/seed_dir.err' && [ \$(( \$(date +%s) - start )) -lt 5 ]"
"$phistar" seed "$base" -o /proc/phistar-seed.h5 > /dev/null 2> "$work/seed_proc.err"; rc=$?
check "seed -o a file in /proc is refused before the seeding" \
  "[ $rc -eq 2 ] && one_line '$work/seed_proc.err' && grep -q 'cannot create a file in /proc' '$work/seed_proc.err'"

# A job that validates but cannot be seeded (the growth jams before its phi): exit 2, and no folder is left.
sed -e 's/^phi = 0.58$/phi = 0.7/' -e 's/^growth_rate = 0.05$/growth_rate = 1.0/' "$base" > "$work/jams.toml"
"$phistar" run "$work/jams.toml" -o "$work/refused" > "$work/jams.log" 2> "$work/jams.err"; rc=$?
check "a run refused at the seeding exits 2 with the job key's line" \
  "[ $rc -eq 2 ] && grep -q \"key 'agitation.phi'\" '$work/jams.err'"
check "a refused run writes nothing (no output folder left)" "[ ! -e '$work/refused' ]"
mkdir "$work/used"
"$phistar" run "$work/jams.toml" -o "$work/used" > /dev/null 2>&1
check "nor an empty sample folder in an existing output folder" "[ -z \"\$(ls -A '$work/used')\" ]"

# A job far too large for the machine (1e8 grains: ~100 GB to seed): refused with the estimate, before any
# allocation.
if [ "$(awk '/^MemAvailable:/ { print $2 }' /proc/meminfo)" -gt 95000000 ]; then
  echo "SKIPPED: this machine has the memory for 1e8 grains; the memory refusal was not tried"
else
sed -e 's/^n = 256$/n = 100000000/' "$base" > "$work/huge.toml"
"$phistar" seed "$work/huge.toml" -o "$work/huge.h5" > /dev/null 2> "$work/huge.err"; rc=$?
check "seed of 1e8 grains: refused with the memory estimate (exit 2, one line), not std::bad_alloc" \
  "[ $rc -eq 2 ] && one_line '$work/huge.err' && grep -q 'grains need about .* GB of memory' '$work/huge.err'"
"$phistar" run "$work/huge.toml" -o "$work/huge" > /dev/null 2> "$work/huge_run.err"; rc=$?
check "run of 1e8 grains too, and no folder is left" \
  "[ $rc -eq 2 ] && one_line '$work/huge_run.err' && grep -q 'need about' '$work/huge_run.err' && [ ! -e '$work/huge' ]"
fi

# A collision-target search that cannot land says so; target_miss = "fail" makes it fatal (exit 1).
sed -e 's/^growth_rate = 0.05$/collisions_per_grain = 20\ntarget_tolerance = 0.0001\nmax_iterations = 1/' \
  "$base" > "$work/miss.toml"
"$phistar" seed "$work/miss.toml" -o "$work/miss.h5" > "$work/miss.log" 2>&1; rc=$?
check "a missed collision target is reported as missed (and the closest run kept)" \
  "[ $rc -eq 0 ] && grep -q 'was MISSED; kept the closest run' '$work/miss.log'"
sed -e 's/^max_iterations = 1$/max_iterations = 1\ntarget_miss = "fail"/' "$work/miss.toml" > "$work/miss_fail.toml"
"$phistar" seed "$work/miss_fail.toml" -o "$work/miss2.h5" > /dev/null 2> "$work/miss2.err"; rc=$?
check "with target_miss = \"fail\" it stops the stage with exit 1, nothing written" \
  "[ $rc -eq 1 ] && one_line '$work/miss2.err' && grep -q 'collision target 20 per grain' '$work/miss2.err' && [ ! -e '$work/miss2.h5' ]"
# Accepted input at its limit runs: the largest time step allowed (0.1 of a contact; at 0.2, once allowed, no
# contact ever carried a force and every grain stayed a rattler) equilibrates the demo with a contact network.
sed -e 's/^stiffness = 1e4 .*/stiffness = 1e4\ntime_step_fraction = 0.1/' "$(dirname "$0")/../../jobs/demo.toml" > "$work/dt.toml"
"$phistar" run "$work/dt.toml" -o "$work/dt" > "$work/dt.log" 2>&1; rc=$?
check "time_step_fraction = 0.1 (the maximum): the demo equilibrates, z* near 6, few rattlers" \
  "[ $rc -eq 0 ] && grep -Eq 'z\\* = 6\\.[0-9]+ +rattlers = [0-9]\\.' '$work/dt.log'"
exit $fail
