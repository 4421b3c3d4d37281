#!/usr/bin/env bash
# The sanitizer pass of the test command (README.md, CI): builds phistar with AddressSanitizer and
# UndefinedBehaviorSanitizer (Debug, -O1; every finding is fatal) in BUILD-sanitize, runs the serial and 2-rank
# tests, the CLI checks and the reliability suite there, then runs the demo with both builds and compares
# the final states bit for bit: a Debug build computes the Release build's bits (the floating-point flags of
# the bitwise contract apply to every build type).
# Usage: tests/sanitize/run.sh [RELEASE_BUILD (default build)]     (from the repository root, after that build)
set -euo pipefail
cd "$(dirname "$0")/../.."
release=${1:-build}
sanitized=$release-sanitize
[ -x "$release/app/phistar" ] || { echo "$0: build $release first" >&2; exit 2; }

cmake -S . -B "$sanitized" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
  -DPHISTAR_SANITIZE=ON -DPHISTAR_WERROR=ON -DPHISTAR_BUILD_BENCH=OFF -DPHISTAR_TEST_TIME_SCALE=4 > /dev/null
cmake --build "$sanitized" -j2
# Leaks inside the MPI and HDF5 libraries (their one-time set-up) are theirs, not ours.
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$sanitized" --output-on-failure -L 'serial|mpi|integration|reliability'

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$release/app/phistar" run jobs/demo.toml -o "$work/release" > "$work/release.log"
"$sanitized/app/phistar" run jobs/demo.toml -o "$work/debug" > "$work/debug.log"
if h5diff --exclude-path /parameters "$work/release/sample-0000/final.h5" "$work/debug/sample-0000/final.h5" > "$work/diff"; then
  echo "sanitize: the demo's final state is the same bits in the Release and the sanitized Debug build"
else
  echo "sanitize: FAIL: the Release and Debug builds computed different final states:" >&2
  head -20 "$work/diff" >&2
  exit 1
fi
