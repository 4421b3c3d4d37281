#!/usr/bin/env bash
# End-to-end checks of the phistar command line: help, a seed run, and bad input (exit 2, nothing written).
set -u
phistar=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

"$phistar" --help > "$work/help.txt"; rc=$?
check "--help exits 0" "[ $rc -eq 0 ]"
check "--help lists seed" "grep -q seed '$work/help.txt'"

"$phistar" seed "$src/jobs/demo.toml" -o "$work/demo.h5" > "$work/seed.txt"; rc=$?
check "seed demo exits 0" "[ $rc -eq 0 ]"
check "seed writes the file" "[ -s '$work/demo.h5' ]"
check "seed reports phi1" "grep -q 'phi1 = 0.680000000000' '$work/seed.txt'"
check "no temporary left" "[ -z \"\$(ls '$work' | grep tmp)\" ]"
if command -v h5dump > /dev/null; then
  check "h5dump reads it" "h5dump -d /observables/packing_fraction '$work/demo.h5' > /dev/null"
fi

"$phistar" seed "$src/tests/data/bad_jobs/unknown_key.toml" -o "$work/bad.h5" 2> "$work/err.txt"; rc=$?
check "bad job exits 2" "[ $rc -eq 2 ]"
check "bad job writes nothing" "[ ! -e '$work/bad.h5' ]"
check "bad job message names file and line" "grep -q 'unknown_key.toml:7: key' '$work/err.txt'"
check "bad job message is one line" "[ \$(wc -l < '$work/err.txt') -eq 1 ]"

"$phistar" seed "$src/jobs/demo.toml" -o /nonexistent-dir/x.h5 2> "$work/err2.txt"; rc=$?
check "unwritable output exits 2 before running" "[ $rc -eq 2 ] && grep -q 'does not exist' '$work/err2.txt'"

"$phistar" seed 2> /dev/null; rc=$?
check "missing arguments exit 2" "[ $rc -eq 2 ]"

"$phistar" check "$src/jobs/paper/B10.toml" > "$work/resolved.toml"; rc=$?
check "check prints the resolved job" "[ $rc -eq 0 ] && grep -q 'n_large = 104' '$work/resolved.toml'"
"$phistar" check "$work/resolved.toml" > "$work/resolved2.toml"
check "resolved job is a valid job, and a fixed point" "cmp -s '$work/resolved.toml' '$work/resolved2.toml'"

exit $fail
