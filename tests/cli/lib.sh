# Shared by the CLI checks (sourced): a scratch folder removed on exit, and check NAME CONDITION, which prints
# ok/FAIL and remembers a failure in $fail (the scripts end with `exit $fail`).
work=${PHISTAR_TEST_WORK:-$(mktemp -d)}
[ -n "${PHISTAR_TEST_WORK:-}" ] || trap 'rm -rf "$work"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
fixtures=$(cd "$(dirname "${BASH_SOURCE[0]}")/../data/jobs" && pwd)  # the job files of these checks
