#!/usr/bin/env bash
# Damaged and foreign state files (tests/reliability/damage_state.py makes them from a valid final state):
# `phistar stats` (1 and 2 ranks) and `phistar export` refuse each with exit 2 and one line naming the file,
# the dataset and what is wrong, and write nothing. A finished sample whose final.h5 was damaged is not kept:
# the rerun redoes it, bit for bit the original.
set -u
phistar=$1
mpiexec=$2
python=$3
source "$(dirname "$0")/../cli/lib.sh"

"$phistar" run "$fixtures/cli_tiny.toml" -o "$work/run" > "$work/run.log" 2>&1
good=$work/run/sample-0000/final.h5
check "a valid final state to damage" "[ -s '$good' ]"
cp "$good" "$work/original.h5"
"$python" "$(dirname "$0")/damage_state.py" "$good" "$work/bad" > "$work/list.txt"
check "damaged copies made" "[ \$(wc -l < '$work/list.txt') -ge 14 ]"

refused() {  # $1 log, $2 rc, $3 file, $4 expected text, $5 output that must not exist
  [ "$2" -eq 2 ] && [ "$(wc -l < "$1")" -eq 1 ] && grep -q "^error: $3: " "$1" && grep -qF -- "$4" "$1" &&
    [ ! -e "$5" ] && ! grep -qi 'hdf5-diag\|sanitizer\|segmentation' "$1"
}
while read -r name expected; do  # (the checks read $f, $expected, $rc: eval sees the variables)
  f=$work/bad/$name.h5
  "$phistar" stats "$f" -o "$work/bad/$name.json" > /dev/null 2> "$work/bad/$name.stats"; rc=$?
  check "stats refuses $name: exit 2, one line: $expected" \
    'refused "$work/bad/$name.stats" $rc "$f" "$expected" "$work/bad/$name.json"'
  "$phistar" export "$f" --format xyz -o "$work/bad/$name.xyz" > /dev/null 2> "$work/bad/$name.export"; rc=$?
  check "export refuses $name, writes nothing" \
    'refused "$work/bad/$name.export" $rc "$f" "$expected" "$work/bad/$name.xyz"'
done < "$work/list.txt"
for log in "$work"/bad/*.stats "$work"/bad/*.export; do echo "  $(basename "$log"): $(head -c 300 "$log")"; done
"$mpiexec" -n 2 "$phistar" stats "$work/bad/species_7.h5" > /dev/null 2> "$work/mpi.err"; rc=$?
check "on 2 ranks too (rank 0 reads, every rank stops)" "[ $rc -eq 2 ] && grep -q 'species: row 4 is 7' '$work/mpi.err'"

# A finished sample with a damaged final.h5 is redone, not kept.
cp "$work/bad/nan_position.h5" "$good"
"$phistar" run "$fixtures/cli_tiny.toml" -o "$work/run" > "$work/rerun.log" 2>&1; rc=$?
check "a finished sample with NaN positions is not kept: it is run again" \
  "[ $rc -eq 0 ] && grep -q 'not a finished sample (.*position: row 5 is not finite' '$work/rerun.log' && ! grep -q 'kept' '$work/rerun.log'"
check "and the redone sample is the original, bit for bit" \
  "h5diff --exclude-path /parameters '$work/original.h5' '$good' > /dev/null"
exit $fail
