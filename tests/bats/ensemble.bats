#!/usr/bin/env bats
# pipelines/ensemble/ensemble.py: the threshold as a probability over
# realisations, on the small scene (docs/outcome/threshold.md, "The threshold
# as a probability").
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3
ENS="$ROOT/pipelines/ensemble/ensemble.py"

# A bin folder whose collide counts its calls in calls.txt (one line, the
# output file) and fails without running where the output's folder is named
# in the file fail_in, as an interrupted run does.
counting_bin() {
  mkdir -p cbin
  for t in mkgrid seedclumps fof fourpop; do ln -s "$ROOT/bin/$t" "cbin/$t"; done
  cat > cbin/collide <<SH
#!/bin/sh
out=""; prev=""
for a in "\$@"; do [ "\$prev" = "-o" ] && out=\$a; prev=\$a; done
echo "\$out" >> "$PWD/calls.txt"
if [ -f "$PWD/fail_in" ] && grep -qF "\$(basename "\$(dirname "\$out")")" "$PWD/fail_in"; then exit 143; fi
exec "$ROOT/bin/collide" "\$@"
SH
  chmod +x cbin/collide
}

ensemble() {
  $PY "$ENS" --bin cbin --scene "$SCENES/small.toml" --res scene --t-end 0.004 --census-interval 0.002 \
    --settle-window 0.002 --work ens --label small "$@"
}

@test "ensemble: one run a speed and realisation, every run a row, the fit's line" {
  counting_bin
  run ensemble --sigma 0 --speeds 8 12 --realisations 2
  assert_success
  run wc -l < calls.txt
  assert_output "4"
  run cat ens/runs.csv
  assert_line --index 0 --partial "v0,realisation,m1_over_mtot,m2_over_mtot,N_pw,N_sr,outcome,t_end,t_breakup,m1_change_last"
  assert_line --index 1 --regexp "^8,1,1.0000,.*,stick,0.004,"
  assert_line --index 4 --regexp "^12,2,"
  # Every run sticks: the interval of v50 is open above the fastest run.
  run cat ens/ensemble.csv
  assert_line --index 1 --regexp "^scene,0,,small,4,0,0,8 12,,12\.[0-9]+,inf,"
  # The homogeneous realisations differ by their seeded velocity noise (1e-6 v0 rms).
  run $PY - <<'PYEOF'
import dustsph, numpy as np
a = dustsph.read_particles("ens/v8_r1/grid.h5", ("velocity",))["velocity"]
b = dustsph.read_particles("ens/v8_r2/grid.h5", ("velocity",))["velocity"]
d = a - b
print(0 < np.sqrt((d ** 2).mean()) < 1e-4)
PYEOF
  assert_output "True"
}

@test "ensemble: an interrupted ensemble resumes without running a finished run again" {
  counting_bin
  echo v12_r1 > fail_in
  run ensemble --sigma 0.05 --speeds 8 12 --realisations 1
  assert_failure
  assert_file_exists ens/v8_r1/row.csv
  assert_file_not_exists ens/v12_r1/row.csv
  cp ens/v8_r1/row.csv row8.csv
  rm fail_in calls.txt
  run ensemble --sigma 0.05 --speeds 8 12 --realisations 1
  assert_success
  # Only the interrupted run ran again; the finished one is as it was.
  run cat calls.txt
  assert_output --partial "v12_r1/final.h5"
  refute_output --partial "v8_r1"
  run cmp row8.csv ens/v8_r1/row.csv
  assert_success
  # and a clumpy realisation is its clump pattern (seed r): clumps.h5 made with seed 1.
  run $PY -c 'import dustsph; print(dustsph.scene_value(dustsph.read_particles("ens/v12_r1/clumps.h5", ("mass",)).parameters, "clumps.seed"))'
  assert_output "1"
}

@test "ensemble: the clump radius h is the resolution's smoothing length; a bad one is refused" {
  run $PY "$ENS" --bin "$ROOT/bin" --scene "$SCENES/paper.toml" --res scene --sigma 0.05 --clump-radius h \
    --speeds 8 --t-end 0.01 --work ens --label x
  assert_failure
  assert_output --partial "--clump-radius"
  run $PY "$ENS" --bin "$ROOT/bin" --scene "$SCENES/paper.toml" --res half --sigma 0.05 --clump-radius 2cm \
    --speeds 8 --t-end 0.01 --work ens --label x
  assert_failure
  assert_output --partial "--clump-radius: a radius in m or h"
  assert_file_not_exists ens/v8_r1/grid.h5
}

@test "ensemble report: the fits and the figure from the committed runs; the threshold page shows them" {
  mkdir -p committed/ensemble
  h="v0,realisation,m1_over_mtot,m2_over_mtot,N_pw,N_sr,outcome,t_end,t_breakup,m1_change_last,f_above_phi_max,phi_max_end,wall_s,threads,collide_version"
  { echo "$h"
    for r in 1 2 3; do echo "12,$r,1.0000,0.0,0,0,stick,0.3,,0.0,0.0,0.55,100,1,abc"; done
    echo "13,1,0.9000,0.1,0,0,between,0.3,,0.0,0.0,0.55,100,1,abc"
    for r in 2 3; do echo "13,$r,0.6000,0.1,5,0,fragment,0.3,0.230,0.0,0.01,0.59,100,1,abc"; done
    for r in 1 2 3; do echo "14,$r,0.5000,0.1,9,0,fragment,0.3,0.150,0.0,0.02,0.60,100,1,abc"; done
  } > committed/ensemble/half_s0_default_runs.csv
  { echo "$h"; for v in 15 17; do echo "$v,1,1.0000,0.0,0,0,stick,0.3,,0.0,0.0,0.55,100,1,abc"; done
  } > committed/ensemble/half_s0.05_noswitch_rch_runs.csv
  run $PY "$ROOT/pipelines/ensemble/ensemble-report.py" --out committed/ensemble.csv --figure fig.png \
    committed/ensemble/half_s0_default_runs.csv committed/ensemble/half_s0.05_noswitch_rch_runs.csv
  assert_success
  assert_file_exists fig.png
  run cat committed/ensemble.csv
  assert_line --index 0 --partial "row,resolution,phi_sigma,clump_radius,label,n,n_fragment,n_between,speeds,v50,v50_lo,v50_hi"
  # the default's 4 of 6 fragmented at 13 and above: v50 between 12 and 13, the runs named
  assert_line --index 1 --regexp "^half_s0_default,half,0,,default,9,5,1,12 13 14,12\.[0-9]+,12\.[0-9]+,1[23]\.[0-9]+,"
  assert_line --index 1 --partial ",0.3,0.230,0.0000,0.0200,abc"
  assert_line --index 2 --regexp "^half_s0.05_noswitch_rch,half,0.05,h,noswitch,2,0,0,15 17,,17\.[0-9]+,inf,"
  run $PY "$ROOT/pipelines/ensemble/ensemble-report.py" --out x.csv --figure x.png committed/ensemble/half_s0.05_runs.csv
  assert_failure
  # The threshold page with the ensembles' section.
  printf 'resolution,phi_sigma,v_stick,v_frag\nhalf,0,12,13\n' > default.csv
  printf 'resolution,phi_sigma,v_stick,v_frag,label\n' > candidates.csv
  printf 'run,v0,m1_over_mtot,m2_over_mtot,N_pw,N_sr,E_tot,wall_s,threads,collide_version\r\n' > runs.csv
  printf 'half_s0_default,12,1.0,0.0,0,0,2.000,100,1,abc\r\nhalf_s0_default,13,0.6,0.1,7,4,2.500,100,1,abc\r\n' >> runs.csv
  printf 'row,m_projectile,m_target,v_ref,E_com_ref,E_0_ref\r\nhalf_s0_default,0.5,2.5,10,1.0,6.0\r\n' > bodies.csv
  echo "Ensemble notes." > notes.md
  run $PY "$ROOT/pipelines/threshold/threshold-report.py" --out committed/page.md --figure committed/th.png \
    --default default.csv --candidates candidates.csv --runs runs.csv --bodies bodies.csv \
    --ensemble committed/ensemble.csv --ensemble-figure fig.png --ensemble-notes notes.md
  assert_success
  run cat committed/page.md
  assert_line "## The threshold as a probability"
  assert_line --partial "| half_s0.05_noswitch_rch | half | 0.05 | h | noswitch | 2 (0, 0) | 15 17 | – | > 17."
  assert_line "Ensemble notes."
  assert_line --partial "| half_s0_default | 13 | 1 | 0.9000 | 0.1 | 0 | 0 | between |"
  assert_line "## Thresholds of the bisection"
}
