#!/usr/bin/env bats
# The sweeps on a cluster (pipelines/Makefile: LAUNCH and SUBMIT): the paper
# sweep at a tiny size (small.toml with 0.025 m and 0.015 m bodies, t_end
# 4 ms, phi_sigma 0 and 0.05 at 12.5 m/s) made three times into folders of
# the test's own: as it is, behind a launcher that records its calls and
# runs the command, and with SUBMIT=sbatch through a fake sbatch on PATH
# that records its arguments and runs the --wrap'ed command as sbatch --wait
# would (its exit status, its output in the --output file). Checks the
# recorded calls, the digests, the same bits in every collide output, that
# nothing is submitted twice, and that a job killed mid-run resumes from its
# checkpoint to the same bits. The threshold and outcome rules are checked
# by a dry run (make -n). No Slurm is needed.
load common
bats_require_minimum_version 1.5.0

RUNS_OF=(sigma0_v12.5_seed1 sigma0.05_v12.5_seed1)

sweep() {  # sweep TAG [make arguments]: the tiny paper sweep into $BATS_FILE_TMPDIR/TAG
  local tag=$1; shift
  make --no-print-directory -C "$ROOT/pipelines" paper RUNS="$BATS_FILE_TMPDIR/$tag/runs" DOCS="$BATS_FILE_TMPDIR/$tag/docs" \
    SCENE=scenes/small.toml RES=scene SIGMAS="${SIGMAS:-0 0.05}" VELOCITIES=12.5 T_END=0.004 \
    EXTRA_SET="--set target.radius=0.025 --set projectile.radius=0.015" "$@"
}

setup_file() {
  F="$BATS_FILE_TMPDIR/fake"
  mkdir -p "$F"
  # A launcher: one line a call (OMP_NUM_THREADS, then the arguments); then,
  # its own options (those before the command, as srun's) left out, the command.
  cat > "$F/launch" <<'SH'
#!/bin/bash
{ printf 'OMP_NUM_THREADS=%s' "${OMP_NUM_THREADS-unset}"; printf ' %s' "$@"; echo; } >> "$FAKE_LOG/launch.log"
while [ "${1#-}" != "$1" ]; do shift; done
exec "$@"
SH
  # A launcher that kills its run after 3 steps (collide leaves its checkpoint, exits 1).
  cat > "$F/launch-kill" <<'SH'
#!/bin/bash
exec "$@" --set run.max_steps=3
SH
  # sbatch --wait: records its arguments, one to a line, a blank line after
  # each call; runs the --wrap command with sh in the working directory, its
  # output to --output (%j the job id), and exits with its status.
  cat > "$F/sbatch" <<'SH'
#!/bin/bash
n=$(( $(grep -c '^sbatch$' "$FAKE_LOG/sbatch.log" 2>/dev/null || true) + 1 ))
{ echo sbatch; printf '%s\n' "$@"; echo; } >> "$FAKE_LOG/sbatch.log"
out="slurm-%j.out"; wrap=""; wait=0
while [ $# -gt 0 ]; do
  case $1 in
    --wrap) wrap=$2; shift ;;
    --wrap=*) wrap=${1#--wrap=} ;;
    --output=*) out=${1#--output=} ;;
    --wait) wait=1 ;;
  esac
  shift
done
[ "$wait" = 1 ] || { echo "fake sbatch: only --wait" >&2; exit 2; }
echo "Submitted batch job $n"
out=${out//%j/$n}
sh -c "$wrap" > "$out" 2>&1
SH
  chmod +x "$F/launch" "$F/launch-kill" "$F/sbatch"
  export FAKE_LOG="$BATS_FILE_TMPDIR"
  cd "$ROOT"
  for t in plain launch submit; do
    case $t in
      plain)  sweep plain -j2 ;;
      launch) sweep launch -j2 LAUNCH="$F/launch --nodes=1" THREADS=2 ;;
      submit) PATH="$F:$PATH" sweep submit -j2 SUBMIT=sbatch SBATCH_ARGS="-c 1 -t 5" ;;
    esac > "$BATS_FILE_TMPDIR/$t.make.log" 2>&1 || { cat "$BATS_FILE_TMPDIR/$t.make.log" >&3; return 1; }
  done
}

@test "LAUNCH: each collide, and only collide, goes through the launcher once, with its threads and --resume" {
  run cat "$BATS_FILE_TMPDIR/launch.log"
  assert_equal "${#lines[@]}" 2
  P="$ROOT/pipelines"
  for d in "${RUNS_OF[@]}"; do
    R="$BATS_FILE_TMPDIR/launch/runs/scene/$d"
    in=$R/clumps.h5; [ "$d" = sigma0_v12.5_seed1 ] && in=$R/grid.h5
    run grep -cxF "OMP_NUM_THREADS=2 --nodes=1 ../bin/collide --force --resume $in -o $R/collide.h5 --set run.t_end=0.004 --set run.stop_when_settled=true --set run.settle_time=0.1" \
      "$BATS_FILE_TMPDIR/launch.log"
    assert_output 1
  done
  run grep -c -e mkgrid -e seedclumps -e fof -e fourpop "$BATS_FILE_TMPDIR/launch.log"
  assert_output 0
}

@test "LAUNCH and SUBMIT: the digests, and collide's particles the same bits as without them" {
  for t in plain launch submit; do
    for d in "${RUNS_OF[@]}"; do
      assert_file_exists "$BATS_FILE_TMPDIR/$t/docs/scene/paper/runs/$d.h5"
      assert_file_exists "$BATS_FILE_TMPDIR/$t/docs/scene/paper/table2.csv"
    done
  done
  for t in launch submit; do
    for d in "${RUNS_OF[@]}"; do
      run h5diff "$BATS_FILE_TMPDIR/plain/runs/scene/$d/collide.h5" "$BATS_FILE_TMPDIR/$t/runs/scene/$d/collide.h5" /particles
      assert_success
    done
  done
  run diff <(cut -d, -f1-13 "$BATS_FILE_TMPDIR/plain/docs/scene/paper/table2.csv") \
           <(cut -d, -f1-13 "$BATS_FILE_TMPDIR/submit/docs/scene/paper/table2.csv")
  assert_success
}

@test "SUBMIT=sbatch: one job a run, make waiting, named by its run folder, its output there, the job skipping a done collide" {
  L="$BATS_FILE_TMPDIR/sbatch.log"
  run grep -c '^sbatch$' "$L"
  assert_output 2
  for d in "${RUNS_OF[@]}"; do
    R="$BATS_FILE_TMPDIR/submit/runs/scene/$d"
    in=$R/clumps.h5; [ "$d" = sigma0_v12.5_seed1 ] && in=$R/grid.h5
    # the call of this run: its arguments in order
    run awk -v name="--job-name=$R" 'BEGIN { RS = "" } index($0, name "\n") { print }' "$L"
    assert_equal "${#lines[@]}" 11
    assert_equal "${lines[0]}" sbatch
    assert_equal "${lines[1]}" --wait
    assert_equal "${lines[2]}" "--job-name=$R"
    assert_equal "${lines[3]}" --dependency=singleton
    assert_equal "${lines[4]}" "--output=$R/slurm-%j.out"
    assert_equal "${lines[5]} ${lines[6]} ${lines[7]} ${lines[8]}" "-c 1 -t 5"
    assert_equal "${lines[9]}" --wrap
    assert_equal "${lines[10]}" "[ $R/collide.h5 -nt $in ] || OMP_NUM_THREADS=1  ../bin/collide --force --resume $in -o $R/collide.h5 --set run.t_end=0.004 --set run.stop_when_settled=true --set run.settle_time=0.1  > $R/collide.txt 2>> $R/collide.log"
    run ls "$R"
    assert_line --regexp '^slurm-[0-9]+\.out$'
    assert_file_exists "$R/collide.txt"
    run grep -c . "$R/collide.txt"
    refute_output 0
  done
  # The same job again (a second make's job that waited for this one): nothing to do.
  R="$BATS_FILE_TMPDIR/submit/runs/scene/sigma0.05_v12.5_seed1"
  wrap=$(awk -v name="--job-name=$R" 'BEGIN { RS = "" } index($0, name "\n") { print }' "$L" | sed -n '11,$p')
  before=$(stat -c %Y.%s "$R/collide.h5" "$R/collide.txt")
  (cd "$ROOT/pipelines" && sh -c "$wrap")
  assert_equal "$(stat -c %Y.%s "$R/collide.h5" "$R/collide.txt")" "$before"
}

@test "SUBMIT=sbatch: a second make has nothing to submit" {
  export FAKE_LOG="$BATS_TEST_TMPDIR"
  PATH="$BATS_FILE_TMPDIR/fake:$PATH" run sweep submit SUBMIT=sbatch
  assert_success
  assert_file_not_exists "$BATS_TEST_TMPDIR/sbatch.log"
}

@test "SUBMIT=sbatch: a job killed mid-run leaves its checkpoint; make again resumes it to the same bits" {
  export FAKE_LOG="$BATS_TEST_TMPDIR"
  export SIGMAS=0.05
  F="$BATS_FILE_TMPDIR/fake"
  R="$BATS_FILE_TMPDIR/killed/runs/scene/sigma0.05_v12.5_seed1"
  PATH="$F:$PATH" run sweep killed SUBMIT=sbatch LAUNCH="$F/launch-kill"
  assert_failure
  assert_output --partial "failed; the end of $R/collide.log"
  assert_file_exists "$R/collide.checkpoint.h5"
  assert_file_not_exists "$R/collide.h5"
  PATH="$F:$PATH" run sweep killed SUBMIT=sbatch
  assert_success
  assert_file_not_exists "$R/collide.checkpoint.h5"
  run grep -E "resuming from $R/collide\.checkpoint\.h5 at t = [0-9.e-]+ s, step 3\$" "$R/collide.log"
  assert_success
  run grep -c '^sbatch$' "$BATS_TEST_TMPDIR/sbatch.log"
  assert_output 2
  run h5diff "$BATS_FILE_TMPDIR/plain/runs/scene/sigma0.05_v12.5_seed1/collide.h5" "$R/collide.h5" /particles
  assert_success
  assert_file_exists "$BATS_FILE_TMPDIR/killed/docs/scene/paper/runs/sigma0.05_v12.5_seed1.h5"
}

@test "LAUNCH and SUBMIT empty: the collide commands are as before; threshold and outcome take the prefix and the job (dry run)" {
  P=(make --no-print-directory -C "$ROOT/pipelines" -n RUNS="$BATS_TEST_TMPDIR/runs" DOCS="$BATS_TEST_TMPDIR/docs")
  R="$BATS_TEST_TMPDIR/runs"
  # the paper sweep
  run "${P[@]}" paper SCENE=scenes/small.toml RES=scene SIGMAS=0 VELOCITIES=10 T_END=0.004
  assert_success
  assert_line --regexp "^OMP_NUM_THREADS=1 +\.\./bin/collide --force --resume $R/scene/sigma0_v10_seed1/grid.h5 -o "
  refute_output --partial sbatch
  # a threshold row
  T="$R/threshold/quarter_s0_default"
  run "${P[@]}" "$T/threshold.csv"
  assert_success
  assert_line --regexp "^ */usr/bin/python3 \.\./pipelines/threshold/threshold\.py --bin \.\./bin --scene scenes/paper\.toml --res quarter --sigma 0 "
  run "${P[@]}" "$T/threshold.csv" LAUNCH="srun -c16" SUBMIT=sbatch SBATCH_ARGS=-t60
  assert_success
  assert_line --regexp "^mkdir -p $T && sbatch --wait --job-name=$T --dependency=singleton --output=$T/slurm-%j\.out -t60 --wrap 'srun -c16 /usr/bin/python3 \.\./pipelines/threshold/threshold\.py "
  # an outcome run: its snapshot list quoted inside the job's command
  O="$R/outcome/quarter_v10_default"
  run "${P[@]}" "$O/outcome.csv" OUT_T_END=0.04
  assert_success
  assert_line --regexp "^ *\.\./bin/collide --quiet --resume --force $O/grid\.h5 -o $O/final\.h5 "
  run "${P[@]}" "$O/outcome.csv" OUT_T_END=0.04 LAUNCH=srun SUBMIT=sbatch
  assert_success
  assert_line --partial "sbatch --wait --job-name=$O --dependency=singleton --output=$O/slurm-%j.out  --wrap '[ $O/final.h5 -nt $O/grid.h5 ] || srun ../bin/collide --quiet --resume --force $O/grid.h5 -o $O/final.h5"
  assert_output --partial "--set '\''run.snapshots=[0.02,0.04]'\'' 2> $O/collide.log'"
}
