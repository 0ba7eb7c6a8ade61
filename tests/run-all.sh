#!/usr/bin/env bash
# Runs the unit tests and the Bats end-to-end tests and prints one summary
# line "N passed, M failed, K skipped". It exits non-zero when a test fails,
# when a runner exits non-zero, or when a runner reports no result at all.
#
# The counts come from formats made for machines, never from the runners'
# human-readable output: GoogleTest's XML report (--gtest_output=xml) and
# Bats' TAP stream (skips are "ok N name # skip ..." and are counted apart).
#
# UNIT_TESTS (default build/unit_tests) and BATS_DIR (default tests/bats)
# name the runners' inputs; the harness's own test points them elsewhere.
set -uo pipefail
cd "$(dirname "$0")/.."
unit_bin=${UNIT_TESTS:-build/unit_tests}
bats_dir=${BATS_DIR:-tests/bats}
passed=0 failed=0 skipped=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

complain() { echo "run-all: $*" >&2; failed=$((failed + 1)); }

# --- GoogleTest: exit status and the XML report's per-test results --------
if [ ! -x "$unit_bin" ]; then
  complain "$unit_bin is missing (build it with make $unit_bin)"
else
  OMP_NUM_THREADS=2 "$unit_bin" --gtest_brief=1 --gtest_output="xml:$work/unit.xml"
  unit_status=$?
  if [ ! -s "$work/unit.xml" ]; then
    complain "$unit_bin wrote no XML report (exit status $unit_status)"
  else
    # One <testcase> a test; result="skipped" or a <skipped> child marks a
    # skip, a <failure> child a failure.
    read -r u_pass u_fail u_skip < <(python3 - "$work/unit.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
p = f = s = 0
for case in ET.parse(sys.argv[1]).getroot().iter("testcase"):
    if case.find("failure") is not None or case.find("error") is not None:
        f += 1
    elif case.get("result") == "skipped" or case.find("skipped") is not None:
        s += 1
    else:
        p += 1
print(p, f, s)
PY
    )
    if [ -z "${u_pass:-}" ]; then
      complain "the XML report of $unit_bin could not be read"
    else
      passed=$((passed + u_pass)); failed=$((failed + u_fail)); skipped=$((skipped + u_skip))
      [ $((u_pass + u_fail + u_skip)) -gt 0 ] || complain "$unit_bin ran no test"
      if [ "$unit_status" -ne 0 ] && [ "$u_fail" -eq 0 ]; then
        complain "$unit_bin exited with status $unit_status and reported no failed test"
      fi
    fi
  fi
fi

# --- Bats: exit status and the TAP stream ---------------------------------
bats --tap "$bats_dir" | tee "$work/bats.tap"
bats_status=${PIPESTATUS[0]}
b_plan=$(sed -n 's/^1\.\.\([0-9][0-9]*\)$/\1/p' "$work/bats.tap" | head -1)
b_skip=$(grep -cE '^ok [0-9]+ .*# skip' "$work/bats.tap")
b_ok=$(grep -cE '^ok [0-9]+ ' "$work/bats.tap")
b_fail=$(grep -cE '^not ok [0-9]+ ' "$work/bats.tap")
passed=$((passed + b_ok - b_skip)); failed=$((failed + b_fail)); skipped=$((skipped + b_skip))
if [ -z "$b_plan" ] || [ "$b_plan" -eq 0 ]; then
  complain "bats reported no test plan for $bats_dir"
elif [ $((b_ok + b_fail)) -ne "$b_plan" ]; then
  complain "bats planned $b_plan tests and reported $((b_ok + b_fail))"
fi
if [ "$bats_status" -ne 0 ] && [ "$b_fail" -eq 0 ]; then
  complain "bats exited with status $bats_status and reported no failed test"
fi

echo "${passed} passed, ${failed} failed, ${skipped} skipped"
[ "$failed" -eq 0 ]
