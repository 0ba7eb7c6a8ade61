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

@test "threshold bodies: the row's start file at --lo, its masses and energies, no collision" {
  run $PY "$ROOT/pipelines/threshold/threshold.py" --bodies-only --bin "$ROOT/bin" --scene "$SCENES/paper.toml" \
    --res quarter --sigma 0.05 --lo 10 --work row --label x
  assert_success
  assert_file_not_exists row/bodies
  assert_file_not_exists row/threshold.csv
  # The same start file made by hand: masses by body, E_0 = m_p lo^2 / 2 and E_com = E_0 m_p / (m_p + m_t).
  mkgrid --quiet --config "$SCENES/paper.toml" --set lattice.spacing=10.4e-3 --set sph.smoothing_length=39e-3 \
    --set projectile.velocity=10 -o grid.h5
  seedclumps --quiet grid.h5 -o clumps.h5 --set clumps.sigma=0.05 --set clumps.seed=1 > /dev/null
  run $PY - <<'PY'
import csv, h5py, numpy as np
b = next(csv.DictReader(open("row/bodies.csv", newline="")))
with h5py.File("clumps.h5") as f:
    m, body = f["particles/mass"][:], f["particles/body"][:]
mp, mt = m[body == 1].sum(), m[body == 0].sum()
e0 = 0.5 * mp * 10.0**2
ok = [abs(float(b["m_projectile"]) / mp - 1) < 1e-8, abs(float(b["m_target"]) / mt - 1) < 1e-8, b["v_ref"] == "10",
      abs(float(b["E_0_ref"]) / e0 - 1) < 1e-8, abs(float(b["E_com_ref"]) / (e0 * mp / (mp + mt)) - 1) < 1e-8]
print(ok)
PY
  assert_output "[True, True, True, True, True]"
}

@test "threshold report: the page from the committed tables alone, E_left at v^2 of the bodies' reference" {
  printf 'resolution,phi_sigma,v_stick,v_frag\nhalf,0,12,13\n' > default.csv
  printf 'resolution,phi_sigma,v_stick,v_frag,label\nhalf,0.05,15,17,gated\n' > candidates.csv
  printf 'run,v0,m1_over_mtot,m2_over_mtot,N_pw,N_sr,E_tot,wall_s,threads,collide_version\r\n' > runs.csv
  printf 'half_s0.05_gated,15,0.99,0.00,0,1,3.000,100,1,abc\r\nhalf_s0.05_gated,17,0.5,0.2,4,12,5.000,100,1,abc\r\n' >> runs.csv
  printf 'half_s0_default,12,1.0,0.0,0,0,2.000,100,1,abc\r\nhalf_s0_default,13,0.6,0.1,7,4,2.500,100,1,abc\r\n' >> runs.csv
  printf 'row,m_projectile,m_target,v_ref,E_com_ref,E_0_ref\r\n' > bodies.csv
  printf 'half_s0.05_gated,0.5,2.5,10,1.0,6.0\r\nhalf_s0_default,0.5,2.5,10,1.0,6.0\r\n' >> bodies.csv
  echo "Notes." > notes.md
  run $PY "$ROOT/pipelines/threshold/threshold-report.py" --out page.md --figure fig.png --notes notes.md \
    --default default.csv --candidates candidates.csv --runs runs.csv --bodies bodies.csv
  assert_success
  assert_file_exists fig.png
  run cat page.md
  assert_line "| half | 0.05 | gated | 15 | 17 | 2 |"
  assert_line "| half | 0 | default | 12 | 13 | 2 |"
  # At 17 m/s E_com = 1.0 (17/10)^2 = 2.89 J, E_0 = 17.34 J: E_left 2.11 J of 14.45 J.
  assert_line "| half_s0.05_gated | 17 | 0.5 | 0.2 | 4 | 12 | 5.000 | 2.110 | 0.1460 | 100 | 1 | abc |"
  assert_line "Notes."
  # A row without runs is an error, not a silent gap.
  printf 'half,0.02,15,16,ownweight\n' >> candidates.csv
  run $PY "$ROOT/pipelines/threshold/threshold-report.py" --out page2.md --figure fig2.png \
    --default default.csv --candidates candidates.csv --runs runs.csv --bodies bodies.csv
  assert_failure
  assert_output --partial "no runs for the rows half_s0.02_ownweight"
  assert_file_not_exists page2.md
  # So is a run without its bodies.
  head -n -1 candidates.csv > c3.csv
  head -n -1 bodies.csv > b3.csv
  run $PY "$ROOT/pipelines/threshold/threshold-report.py" --out page3.md --figure fig3.png \
    --default default.csv --candidates c3.csv --runs runs.csv --bodies b3.csv
  assert_failure
  assert_output --partial "the run half_s0_default at 12 m/s has no bodies"
  assert_file_not_exists page3.md
}
