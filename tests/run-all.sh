#!/usr/bin/env bash
# Runs the unit tests, the Python package's tests and the Bats end-to-end
# tests and prints one summary line "N passed, M failed, K skipped". It exits non-zero when a test fails,
# when a runner exits non-zero, or when a runner reports no result at all.
#
# The counts come from formats made for machines, never from the runners'
# human-readable output: GoogleTest's XML report (--gtest_output=xml),
# pytest's JUnit XML report (--junitxml) and Bats' TAP stream (skips are
# "ok N name # skip ..." and are counted apart).
#
# UNIT_TESTS (default build/unit_tests), PYTEST_DIR (default tests/python)
# and BATS_DIR (default tests/bats) name the runners' inputs; the harness's
# own test points them elsewhere. PYTHON (default /usr/bin/python3, the
# Debian Python with numpy and h5py) runs pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
unit_bin=${UNIT_TESTS:-build/unit_tests}
bats_dir=${BATS_DIR:-tests/bats}
pytest_dir=${PYTEST_DIR:-tests/python}
python=${PYTHON:-/usr/bin/python3}
passed=0 failed=0 skipped=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

complain() { echo "run-all: $*" >&2; failed=$((failed + 1)); }

# counts FILE: "passed failed skipped" of a JUnit-style XML report (GoogleTest's
# and pytest's): one <testcase> a test; result="skipped" or a <skipped> child
# marks a skip, a <failure> or <error> child a failure.
counts() {
  python3 - "$1" <<'PY'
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
}

# add_report NAME STATUS XML: adds a runner's counts, or complains where its
# report is missing or unreadable, where it ran no test, or where it failed
# without a failed test.
add_report() {
  local name=$1 status=$2 xml=$3 r_pass r_fail r_skip
  if [ ! -s "$xml" ]; then
    complain "$name wrote no XML report (exit status $status)"
    return
  fi
  read -r r_pass r_fail r_skip < <(counts "$xml")
  if [ -z "${r_pass:-}" ]; then
    complain "the XML report of $name could not be read"
    return
  fi
  passed=$((passed + r_pass)); failed=$((failed + r_fail)); skipped=$((skipped + r_skip))
  [ $((r_pass + r_fail + r_skip)) -gt 0 ] || complain "$name ran no test"
  if [ "$status" -ne 0 ] && [ "$r_fail" -eq 0 ]; then
    complain "$name exited with status $status and reported no failed test"
  fi
}

# --- GoogleTest: exit status and the XML report's per-test results --------
if [ ! -x "$unit_bin" ]; then
  complain "$unit_bin is missing (build it with make $unit_bin)"
else
  OMP_NUM_THREADS=2 "$unit_bin" --gtest_brief=1 --gtest_output="xml:$work/unit.xml"
  add_report "$unit_bin" $? "$work/unit.xml"
fi

# --- pytest: the Python package's tests, exit status and JUnit XML ----------
if [ ! -d "$pytest_dir" ]; then
  complain "$pytest_dir is missing (the tests of python/dustsph)"
else
  "$python" -m pytest -q -p no:cacheprovider --junitxml="$work/pytest.xml" "$pytest_dir"
  add_report "pytest $pytest_dir" $? "$work/pytest.xml"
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
