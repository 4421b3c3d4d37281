#!/usr/bin/env bash
# End-to-end checks of the phistar command line: help, a seed run, and bad input (exit 2, nothing written).
set -u
phistar=$1
src=$2
source "$(dirname "$0")/lib.sh"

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

cp "$fixtures/cli_tiny.toml" "$work/tiny.toml"
"$phistar" run "$work/tiny.toml" -o "$work/run" > "$work/run.txt"; rc=$?
check "run equilibrates and exits 0" "[ $rc -eq 0 ]"
check "run prints Phi*, z* and rattlers" "grep -q 'Phi\* = .*z\* = .*rattlers = ' '$work/run.txt'"
check "run writes result.json" "grep -q '\"equilibrated\": true' '$work/run/sample-0000/result.json'"
if command -v h5dump > /dev/null; then
  check "final.h5 holds the contact network" "h5dump -H -d /contacts/pairs '$work/run/sample-0000/final.h5' > /dev/null"
fi
"$phistar" stats "$work/run/sample-0000/final.h5" -o "$work/stats.json" > "$work/stats.txt"; rc=$?
check "stats recomputes the statistics of a final state" "[ $rc -eq 0 ] && grep -q 'z\* = ' '$work/stats.txt'"
count() { grep -o "\"$1\": [0-9]*" "$2" | head -1; }
check "stats finds the run's contacts and rattlers" \
  "[ \"\$(count contacts '$work/stats.json')\" = \"\$(count contacts '$work/run/sample-0000/result.json')\" ] && [ \"\$(count rattlers '$work/stats.json')\" = \"\$(count rattlers '$work/run/sample-0000/result.json')\" ]"
# A stiffness continuation 1e3 → 1e4: two stages in result.json; stats recomputes the forces at the final κ.
sed 's/^stiffness = 1e4/stiffness = 1e4\ncontinuation_start = 1e3/' "$work/tiny.toml" > "$work/cont.toml"
"$phistar" run "$work/cont.toml" -o "$work/cont" > "$work/cont.txt"; rc=$?
field() { /usr/bin/python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print($2)" "$1"; }
check "a continuation run equilibrates through two stages, printed and in result.json" \
  "[ $rc -eq 0 ] && grep -q '^  stiffness   equilibrated at kappa = 1000' '$work/cont.txt' && [ \"\$(field '$work/cont/sample-0000/result.json' \"[s['kappa'] for s in d['stiffness_stages']]\")\" = '[1000.0, 10000.0]' ]"
"$phistar" stats "$work/cont/sample-0000/final.h5" -o "$work/cont-stats.json" > /dev/null; rc=$?
check "stats of a continuation's final state: the run's forces (final κ, not the first stage's)" \
  "[ $rc -eq 0 ] && [ \"\$(field '$work/cont-stats.json' \"'%.6g' % d['statistics']['F']['11']\")\" = \"\$(field '$work/cont/sample-0000/result.json' \"'%.6g' % d['statistics']['F']['11']\")\" ]"
"$phistar" stats "$src/jobs/demo.toml" 2> "$work/err5.txt"; rc=$?
check "stats of a non-HDF5 file exits 2 and says so" "[ $rc -eq 2 ] && grep -q 'cannot open as an HDF5 file' '$work/err5.txt'"
"$phistar" stats "$work/demo.h5" > "$work/err6.txt" 2>&1; rc=$?
check "stats of a seed file says it is a hard-sphere state, with no contacts" \
  "[ $rc -eq 0 ] && grep -q 'a hard-sphere state' '$work/err6.txt' && grep -q 'Nc = 0 force-carrying' '$work/err6.txt'"
# Order parameters of a seed: an FCC lattice barely mixed (0.01 collisions per grain) keeps its 12
# bonds per grain (at Φ = 0.6 its neighbours sit at 1.07 d, inside the bonds' 1.2 d), Steinhardt's Q6
# of the lattice, 0.5745 (less a little for the thermal motion), and every grain crystal-like.
cat > "$work/fcc.toml" <<'TOML'
[job]
name = "fcc"
[system]
n = 500
[placement]
kind = "fcc"
phi = 0.6
[agitation]
mode = "mix"
collisions_per_grain = 0.01
TOML
"$phistar" seed "$work/fcc.toml" -o "$work/fcc.h5" > /dev/null && "$phistar" stats "$work/fcc.h5" -o "$work/fcc.json" > /dev/null; rc=$?
check "stats of an FCC seed: its 12 bonds per grain, Q6 of the lattice, every grain crystal-like" \
  "[ $rc -eq 0 ] && [ \"\$(field '$work/fcc.json' \"'%d %s %.3f %s' % (d['statistics']['bonds'], abs(d['statistics']['q6'] - 0.5745) < 0.02, d['statistics']['crystal_like_fraction'], d['hard_sphere_state'])\")\" = '3000 True 1.000 True' ]"
"$phistar" run "$work/tiny.toml" -o "$work/demo.h5/run" 2> "$work/err3.txt"; rc=$?  # a file in the way
check "run with an unwritable output exits 2" "[ $rc -eq 2 ]"
sed '/^\[dem\]/,$d' "$work/tiny.toml" > "$work/nodem.toml"
"$phistar" run "$work/nodem.toml" -o "$work/run2" 2> "$work/err4.txt"; rc=$?
check "run without [dem] exits 2 and says so" "[ $rc -eq 2 ] && grep -q 'missing table \[dem\]' '$work/err4.txt'"

exit $fail
