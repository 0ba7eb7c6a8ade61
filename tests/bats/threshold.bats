#!/usr/bin/env bats
# pipelines/threshold/threshold-row.py: the threshold row from runs at fixed speeds (the
# full-resolution outcome runs), with the criteria of pipelines/threshold/threshold.py.
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

# An outcome run directory at speed $1 whose final census has m1/m_tot $2:
# a real collide final file (for its provenance and wall time) and an
# outcome.csv as outcome-vs-time.py writes it.
fake_run() {
  mkdir -p "run$1"
  mkgrid --config "$SCENES/small.toml" --set target.radius=0.03 --set projectile.radius=0.02 \
    --set run.t_end=0.001 -o "run$1/grid.h5" --quiet
  collide "run$1/grid.h5" -o "run$1/final.h5" --quiet
  printf 'label,time,m1_over_mtot,m2_over_mtot,N_pw,N_sr,E_tot,f_phi_ge_042,phi_max,outcome\n' > "run$1/outcome.csv"
  printf 'x,0.15,1.0,0.0,0,0,9.0,0.8,0.56,sticking\n' >> "run$1/outcome.csv"
  printf 'x,0.3,%s,0.1,3,8,9.0,0.8,0.56,x\n' "$2" >> "run$1/outcome.csv"
}

@test "threshold row: the last census decides; stick below, fragment above" {
  fake_run 10 0.999
  fake_run 12.5 0.185
  run $PY "$ROOT/pipelines/threshold/threshold-row.py" --res full --label default --work th 10=run10 12.5=run12.5
  assert_success
  assert_output "full,0,10,12.5,default"
  run cat th/threshold.csv
  assert_line --index 1 "full,0,10,12.5,default"
  run cat th/runs.csv
  assert_line --index 1 --partial "10,0.9990,"
  assert_line --index 2 --partial "12.5,0.1850,0.1000,3,8,"
  assert_file_exists th/v12.5/row.csv
  assert_file_exists th/v12.5/grid.h5
}

@test "threshold row: no bracket gives < and > marks; between 0.8 and 0.95 is neither" {
  fake_run 10 0.9
  fake_run 12.5 0.9
  run $PY "$ROOT/pipelines/threshold/threshold-row.py" --res full --label x --work th 10=run10 12.5=run12.5
  assert_success
  assert_output "full,0,<10,>12.5,x"
}
