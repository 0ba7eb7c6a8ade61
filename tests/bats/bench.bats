#!/usr/bin/env bats
# The benchmark page (pipelines/bench/compare.py) from a raw benchmark file:
# the baseline's row is labelled by its commit and what it runs, the speed-ups
# are against it, and the page names its raw output.
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

@test "bench: the page labels another baseline by its commit, what it runs and its passes, and the single-precision rows where the raw file has them" {
  run $PY "$ROOT/pipelines/bench/compare.py" --baseline fa2c2ac --baseline-note "the default before the ledger" \
    --baseline-passes 1 "$ROOT/docs/bench/fa2c2ac/step_raw.txt"
  assert_success
  [[ "$output" == *"| baseline fa2c2ac (the default before the ledger) | 1 | "*"| 1.00 |"* ]] || fail "$output"
  [[ "$output" == *"Raw output: step_raw.txt, beside this page."* ]] || fail "$output"
  [[ "$output" == *"Median speed-up **"* ]] || fail "$output"
  # a raw file with the single-precision runs: their row and their median
  [[ "$output" == *"| today, sph.pair_precision = single (the default's pair loop in single precision) | 1 | "* ]] || fail "$output"
  [[ "$output" == *"The single-precision pair loop (sph.pair_precision = single), run after the default in each pair: median speed-up **"* ]] || fail "$output"
  # without the options: the first baseline's label, two passes a step
  run $PY "$ROOT/pipelines/bench/compare.py" --baseline 3406b4c "$ROOT/docs/bench/step_raw.txt"
  assert_success
  [[ "$output" == *"| baseline 3406b4c (Heun, the pair loop before; no switch) | 2 | "* ]] || fail "$output"
  # a raw file from before the single-precision loop renders without it
  [[ "$output" != *"pair_precision"* ]] || fail "$output"
}
