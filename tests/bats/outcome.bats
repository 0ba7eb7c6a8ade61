#!/usr/bin/env bats
# The outcome of a collision with the defaults, as a regression test: the
# quarter-resolution homogeneous bodies of the paper scene stick at the
# committed v_stick and fragment at the committed v_frag
# (docs/outcome/threshold.csv, row quarter,0). The two runs are the
# threshold sweep's own (pipelines/threshold.mk: pipelines/threshold/threshold.py, its
# end time, scene and classification: sticks at m1/m_tot >= 0.95,
# fragments at m1/m_tot <= 0.80), bracketed at the committed pair so that
# nothing else runs; a change of the defaults that moves the threshold
# fails here until the row is remade (make threshold) and committed.
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

@test "outcome: the quarter-resolution homogeneous bodies stick at v_stick and fragment at v_frag of docs/outcome/threshold.csv" {
  row=$(grep '^quarter,0,' "$ROOT/docs/outcome/threshold.csv")
  [ "$(wc -l <<< "$row")" -eq 1 ] || fail "not one quarter,0 row in docs/outcome/threshold.csv: $row"
  IFS=, read -r _ _ v_stick v_frag <<< "$row"
  [[ "$v_stick" =~ ^[0-9.]+$ && "$v_frag" =~ ^[0-9.]+$ ]] || fail "the committed row has no bracket: $row"
  tol=$($PY -c "print('%g' % ($v_frag - $v_stick))")
  [ "$($PY -c "print(int($tol > 0))")" -eq 1 ] || fail "v_frag <= v_stick in $row"
  # The sweep's rule for this row, with lo and hi at the committed speeds
  # (RUNS: the test's folder; the tools: this checkout's bin/).
  run env OMP_NUM_THREADS=2 make --no-print-directory -C "$ROOT/pipelines" RUNS="$BATS_TEST_TMPDIR/runs" \
    th_lo_quarter="$v_stick" th_hi_quarter="$v_frag" th_args_quarter_s0_default="--tol $tol" \
    "$BATS_TEST_TMPDIR/runs/threshold/quarter_s0_default/threshold.csv"
  assert_success
  W="$BATS_TEST_TMPDIR/runs/threshold/quarter_s0_default"
  # exactly the two runs, at the committed speeds, to the sweep's end time
  run ls "$W"
  assert_output "$(printf 'runs.csv\nthreshold.csv\nv%s\nv%s' "$v_frag" "$v_stick" | sort)"
  run sed -n 2p "$W/threshold.csv"
  assert_output "quarter,0,$v_stick,$v_frag,default"
  run $PY - "$W" "$v_stick" "$v_frag" "$ROOT/pipelines/threshold.mk" <<'PY'
import csv, re, sys, h5py
w, vs, vf, mk = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
rows = {float(r["v0"]): r for r in csv.DictReader(open(w + "/runs.csv"))}
assert sorted(rows) == [vs, vf], sorted(rows)
stick, frag = float(rows[vs]["m1_over_mtot"]), float(rows[vf]["m1_over_mtot"])
print("m1/m_tot %.4f at %g m/s, %.4f at %g m/s; wall %s s and %s s" % (stick, vs, frag, vf,
      rows[vs]["wall_s"], rows[vf]["wall_s"]), file=sys.stderr)
assert stick >= 0.95, ("does not stick", vs, rows[vs])
assert frag <= 0.80, ("does not fragment", vf, rows[vf])
# the runs: at the committed speeds, to the sweep's end time
t_end = float(re.search(r"^th_t_end_quarter\s*:=\s*(\S+)", open(mk).read(), re.M).group(1))
for v in (vs, vf):
    f = h5py.File("%s/v%g/grid.h5" % (w, v))
    assert abs(f["particles/velocity"][:, 0].max() - v) < 1e-12, v
    p = h5py.File("%s/v%g/pop.h5" % (w, v))
    assert abs(p.attrs["time"] - t_end) < 1e-9, (v, p.attrs["time"], t_end)
PY
  assert_success
}
