# SPDX-License-Identifier: MIT
"""The pass/fail bookkeeping of the tool tests (tests/tools/test_*.py): each check prints one line, and finish()
exits 1 if any failed."""
import sys

failures = 0


def check(name, ok):
    global failures
    print(("ok: " if ok else "FAIL: ") + name)
    failures += 0 if ok else 1


def finish():
    sys.exit(1 if failures else 0)
