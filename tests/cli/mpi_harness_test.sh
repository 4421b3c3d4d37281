#!/usr/bin/env bash
# The MPI test harness (tests/mpi/mpi_main.cpp): an MPI test binary refuses any rank count but 2 with
# a clear message, and a check that fails on rank 1 only is printed prefixed "[rank 1]", named by
# rank 0 and fails the run.
set -u
binary=$1
mpiexec=$2
source "$(dirname "$0")/lib.sh"

out=$("$mpiexec" -n 1 "$binary" 2>&1); rc=$?
check "1 rank is refused" "[ $rc -ne 0 ]"
check "with a message naming the rank count" "grep -q 'run on exactly 2 ranks' <<< \"\$out\""
out=$("$mpiexec" -n 3 "$binary" 2>&1); rc=$?
check "3 ranks are refused" "[ $rc -ne 0 ] && grep -q 'not on 3' <<< \"\$out\""

out=$("$mpiexec" -n 2 "$binary" --gtest_also_run_disabled_tests \
      --gtest_filter='Harness.*' 2>&1); rc=$?
check "a failure on rank 1 only fails the run" "[ $rc -ne 0 ]"
check "it is printed prefixed with its rank" "grep -q '^\[rank 1\] .*test_communicator.cpp:[0-9]*: Failure' <<< \"\$out\""
check "with its message" "grep -q 'a deliberate failure on rank 1' <<< \"\$out\""
check "rank 0 names the test" "grep -q 'Harness.DISABLED_FailsOnRankOneOnly failed on 1 other rank' <<< \"\$out\""
check "rank 0 prints nothing as its own failure" "! grep -q '^\[rank 0\] .*: Failure' <<< \"\$out\""
[ $fail -eq 0 ] || echo "$out"
exit $fail
