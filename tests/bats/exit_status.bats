#!/usr/bin/env bats
# One exit-status convention for every tool (docs/exit-status.md): 0 done,
# 1 a failed run, 2 a usage error, 128 + the signal (130 for SIGINT) for an
# interrupted run, with a line on stderr that names the tool.
load common
load clean_failure
load interrupt
bats_require_minimum_version 1.5.0

TINY=(--set target.radius=0.03 --set projectile.radius=0.02 --set run.t_end=0.002)

grid() { mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o "$1" --quiet; }

# check_interrupted STATUS TOOL OUT: the status, the tool's line, no output.
check_interrupted() {
  [ "$status" -eq "$1" ] || fail "exit status $status, expected $1 (stderr: $stderr)"
  [[ "$stderr" == "$2: interrupted by SIG"* ]] || fail "no line from $2 on stderr: '$stderr'"
  [[ "$stderr" == *"no output written ($3)"* ]] || fail "the line does not say the output is not written: $stderr"
  assert_file_not_exists "$3"
  [ -z "$(find . -name '*.tmp-*')" ] || fail "temporary file left behind"
}

@test "mkgrid: 0 done, 1 failed, 2 usage, 130 on SIGINT and 143 on SIGTERM" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" -o ok.h5 --quiet
  [ "$status" -eq 0 ]
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set target.radius=-1 -o bad.h5
  assert_clean_failure 1 mkgrid bad.h5 "target.radius"
  run --separate-stderr mkgrid --no-such-option -o bad.h5
  assert_clean_failure 2 mkgrid bad.h5
  interrupt_waiting INT scene.toml mkgrid --config scene.toml -o out.h5
  check_interrupted 130 mkgrid out.h5
  rm scene.toml
  interrupt_waiting TERM scene.toml mkgrid --config scene.toml -o out.h5
  check_interrupted 143 mkgrid out.h5
}

@test "seedclumps: 0 done, 1 failed, 2 usage, 130 on SIGINT" {
  interrupt_waiting INT wait.h5 seedclumps wait.h5 -o out.h5 --set clumps.sigma=0.02
  check_interrupted 130 seedclumps out.h5
  grid g.h5
  run --separate-stderr seedclumps g.h5 -o ok.h5 --quiet --set clumps.sigma=0.02
  [ "$status" -eq 0 ]
  run --separate-stderr seedclumps nothere.h5 -o bad.h5
  assert_clean_failure 1 seedclumps bad.h5 "no such file"
  run --separate-stderr seedclumps g.h5 -o bad.h5 --set clumps.sigma
  assert_clean_failure 2 seedclumps bad.h5
}

@test "collide: 0 done, 0 for a planned stop, 1 failed, 2 usage, 130 on SIGINT before the work" {
  grid g.h5
  run --separate-stderr collide g.h5 -o ok.h5 --quiet
  [ "$status" -eq 0 ]
  run --separate-stderr collide g.h5 -o stop.h5 --quiet --set run.max_steps=3
  [ "$status" -eq 0 ] || fail "a planned stop exits $status: $stderr"
  [[ "$stderr" == "collide: stopped: run.max_steps = 3 steps done"* ]] || fail "$stderr"
  [[ "$stderr" != *"error"* ]] || fail "a planned stop is not an error: $stderr"
  assert_file_exists stop.checkpoint.h5
  assert_file_not_exists stop.h5
  run --separate-stderr collide g.h5 -o bad.h5 --set run.t_end=0
  assert_clean_failure 1 collide bad.h5 "run.t_end"
  run --separate-stderr collide g.h5
  [ "$status" -eq 2 ] || fail "no -o: exit $status"
  interrupt_waiting INT wait.h5 collide wait.h5 -o out.h5
  check_interrupted 130 collide out.h5
}

@test "collide: 130 on SIGINT during the run, after a checkpoint that --resume continues" {
  grid g.h5
  collide g.h5 -o part.h5 --set run.t_end=0.2 2> err.txt > /dev/null &
  pid=$!
  # the "physics:" line comes just before the time loop
  for i in $(seq 50); do grep -q '^collide: physics:' err.txt && break; sleep 0.2; done
  sleep 0.5
  kill -INT $pid 2>/dev/null || true
  status=0
  wait $pid || status=$?
  if [ -f part.h5 ]; then skip "the run ended before the signal"; fi
  [ "$status" -eq 130 ] || fail "exit status $status: $(cat err.txt)"
  grep -q '^collide: interrupted: SIGINT at t = .* checkpoint written, rerun with --resume' err.txt || fail "$(cat err.txt)"
  assert_file_exists part.checkpoint.h5
  run --separate-stderr collide g.h5 -o part.h5 --quiet --set run.t_end=0.2 --set run.max_steps=2 --resume
  [ "$status" -eq 0 ] || fail "$stderr"
}

@test "fof: 0 done, 1 failed, 2 usage, 130 on SIGINT" {
  grid g.h5
  run --separate-stderr fof g.h5 -o ok.h5 --quiet
  [ "$status" -eq 0 ]
  run --separate-stderr fof g.h5 -o bad.h5 --set fof.linking_length=0
  assert_clean_failure 1 fof bad.h5 "fof.linking_length"
  run --separate-stderr fof g.h5 -o bad.h5 --no-such-option
  assert_clean_failure 2 fof bad.h5
  interrupt_waiting INT wait.h5 fof wait.h5 -o out.h5
  check_interrupted 130 fof out.h5
}

@test "fourpop: 0 done, 1 failed, 2 usage, 130 on SIGINT" {
  grid g.h5
  fof g.h5 -o f.h5 --quiet
  run --separate-stderr fourpop f.h5 -o ok.h5 --quiet
  [ "$status" -eq 0 ]
  run --separate-stderr fourpop g.h5 -o bad.h5
  assert_clean_failure 1 fourpop bad.h5 "fragments"
  run --separate-stderr fourpop f.h5 -o bad.h5 --set
  assert_clean_failure 2 fourpop bad.h5
  interrupt_waiting INT wait.h5 fourpop wait.h5 -o out.h5
  check_interrupted 130 fourpop out.h5
}
