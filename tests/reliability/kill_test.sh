#!/usr/bin/env bash
# kill -9 at random moments of a run that writes a checkpoint at every progress line (so that many kills land
# inside a checkpoint write), then a resume: every resumed run ends bitwise on the uninterrupted one, and no
# half-written file is ever taken for a checkpoint. The random delays come from $RANDOM seeded by
# PHISTAR_KILL_SEED (default 1), printed so that a failure can be replayed.
set -u
phistar=$1
source "$(dirname "$0")/../cli/lib.sh"
seed=${PHISTAR_KILL_SEED:-1}
RANDOM=$seed
echo "kill seed $seed"

sed -e 's/^trajectory_steps = 1500$/trajectory_steps = 0/' "$fixtures/cli_checkpoint.toml" > "$work/job.toml"
"$phistar" run "$work/job.toml" -o "$work/reference" > /dev/null 2>&1

for k in 1 2 3 4; do
  out=$work/killed$k
  "$phistar" run "$work/job.toml" -o "$out" > "$work/k$k.log" 2>&1 &
  pid=$!
  wanted=$(( 1 + RANDOM % 4 ))  # checkpoints before the kill, then up to 30 ms more
  for _ in $(seq 1 1200); do
    [ "$(grep -c 'checkpoint  at' "$work/k$k.log" 2> /dev/null || true)" -ge "$wanted" ] 2> /dev/null && break
    sleep 0.01
  done
  sleep "0.0$(( RANDOM % 3 ))$(( RANDOM % 10 ))"
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null; killed=$?
  check "kill $k landed before the run's end (status 137)" "[ $killed -eq 137 ]"
  left=$(ls "$out/sample-0000/" 2> /dev/null | tr '\n' ' ')
  "$phistar" run "$work/job.toml" -o "$out" > "$work/r$k.log" 2>&1
  check "kill $k (after $wanted checkpoints; left: $left): the resumed run ends bitwise on the uninterrupted one" \
    "h5diff --exclude-path /parameters '$work/reference/sample-0000/final.h5' '$out/sample-0000/final.h5' > /dev/null"
done
exit $fail
