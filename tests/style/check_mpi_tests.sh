#!/usr/bin/env bash
# The MPI gtests never use a fatal assertion (ASSERT_*, FAIL()): one returning on one rank while the
# other waits in a collective is a hang until the timeout, not a failure (tests/mpi/mpi_main.cpp).
# usage: check_mpi_tests.sh SOURCE_DIR
set -euo pipefail
cd "$1"
if grep -nE '\b(ASSERT_[A-Z_]+|FAIL)\s*\(' tests/mpi/*.cpp; then
  echo "tests/mpi: use EXPECT_* (and reduce the verdict over the ranks), not a fatal assertion" >&2
  exit 1
fi
echo "tests/mpi: no fatal assertion"
