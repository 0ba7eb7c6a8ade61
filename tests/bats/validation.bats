#!/usr/bin/env bats
# collide's validation scenes (pipelines/validation/, docs/validation.md) at
# a reduced size: each asserts the scene's quantitative acceptance at a
# looser tolerance. `make validate` runs the full-size versions.
load common
bats_require_minimum_version 1.5.0

VAL="$ROOT/pipelines/validation"
VPY=(/usr/bin/python3 "$VAL/validate.py")
# A few hundred to a few thousand particles: one thread is as fast, and it
# does not stall when the machine is busy.
export OMP_NUM_THREADS=1

@test "validation (a): off-centre collision keeps mass exact, momentum to 1e-12, angular momentum to 2 %" {
  mkgrid --config "$VAL/conservation.toml" --quiet -o in.h5 \
    --set target.radius=0.03 --set projectile.radius=0.02 --set projectile.impact_parameter=0.02
  collide in.h5 -o out.h5 --quiet --set run.t_end=0.004 --set 'run.snapshots=[0.002]'
  run "${VPY[@]}" conservation in.h5 out.h5 out.snap000.h5 --json a.json
  assert_success
  assert_output --partial "mass_exact=True"
  run /usr/bin/python3 -c 'import json; d = json.load(open("a.json")); assert d["angular_momentum_drift_over_L0_max"] < 0.02, d'
  assert_success
}

@test "validation (b): a clumpy dust sphere at rest stays one body and its kinetic energy does not grow" {
  mkgrid --config "$VAL/rest.toml" --quiet -o grid.h5 --set target.radius=0.03
  seedclumps grid.h5 -o in.h5 --quiet --set clumps.sigma=0.05 > /dev/null
  # 10 crossing times of this sphere: 10 * 2 * 0.03 / 17.8 = 0.0337 s
  collide in.h5 -o out.h5 --quiet --set run.t_end=0.0338
  fof out.h5 -o fof.h5 --quiet
  run "${VPY[@]}" rest in.h5 out.h5 fof.h5 --min-crossings 10
  assert_success
  assert_output --partial "fragments=1 "
}

@test "validation (c): a P pulse in an elastic block travels at sqrt((K + 4 mu/3)/rho) within 3 %" {
  mkgrid --config "$VAL/wave.toml" --quiet -o grid.h5 --set lattice.spacing=4e-3 --set sph.smoothing_length=15e-3
  "${VPY[@]}" wave-init grid.h5 -o in.h5 --width 15e-3 --start 3
  collide in.h5 -o out.h5 --quiet
  run "${VPY[@]}" wave out.snap00?.h5 --tol 0.03 --json c.json
  assert_success
  # and not the bar speed sqrt(E/rho) = 100 m/s, 9.5 % below
  run /usr/bin/python3 -c 'import json; d = json.load(open("c.json")); assert d["rel_error_vs_bar"] > 0.06, d'
  assert_success
}

@test "validation (d): rubber rings with artificial stress rebound and separate intact; without it they stay stuck" {
  mkgrid --config "$VAL/rings.toml" --quiet -o in.h5 \
    --set lattice.spacing=5e-3 --set sph.smoothing_length=15e-3
  # the scene's own end time, 16 ms: the rings have rebounded and parted
  collide in.h5 -o out.h5 --quiet --set 'run.snapshots=[0.004,0.008]'
  fof out.h5 -o fof.h5 --quiet
  # the validator's acceptance: the relative velocity reverses, exactly the
  # two rings as fragments, each whole, no single particle
  run "${VPY[@]}" rings in.h5 out.h5 fof.h5 out.snap000.h5 out.snap001.h5 --json d.json
  assert_success
  assert_output --partial "rings_intact=True"
  run /usr/bin/python3 -c '
import json; d = json.load(open("d.json"))
assert d["t_end"] == 0.016 and d["artificial_stress"] == 0.3, d
assert d["fragments"] == 2 and d["singles"] == 0 and d["rings_intact"], d
assert d["v_rel_initial"] < -11 and d["restitution"] > 0.6, d'
  assert_success
  # Without the artificial stress the tensile instability holds the rings
  # together (Gray et al. 2001): one fragment, and the validator fails.
  mkgrid --config "$VAL/rings.toml" --quiet -o in0.h5 \
    --set lattice.spacing=5e-3 --set sph.smoothing_length=15e-3 --set sph.artificial_stress=0
  collide in0.h5 -o out0.h5 --quiet --set 'run.snapshots=[0.004,0.008]'
  fof out0.h5 -o fof0.h5 --quiet
  run "${VPY[@]}" rings in0.h5 out0.h5 fof0.h5 out0.snap000.h5 out0.snap001.h5 --json d0.json
  assert_failure 1
  assert_output --partial "rings_intact=False"
  run /usr/bin/python3 -c '
import json; d, d0 = json.load(open("d.json")), json.load(open("d0.json"))
assert d0["artificial_stress"] == 0 and d0["fragments"] == 1, d0
assert d0["restitution"] < d["restitution"] - 0.05, (d0["restitution"], d["restitution"])'
  assert_success
}

@test "validation (e): dust compacted between pistons follows Sigma(phi) within 10 %" {
  mkgrid --config "$VAL/compaction.toml" --quiet -o in.h5 --set lattice.spacing=5.2e-3 \
    --set sph.smoothing_length=19.5e-3 --set 'box.size=[0.09,0.1,0.1]' --set box.piston_speed=1.0
  collide in.h5 -o out.h5 --quiet --set run.t_end=0.008 --set 'run.snapshots=[0.002,0.004,0.006]'
  run "${VPY[@]}" compaction in.h5 out.snap00?.h5 out.h5 --tol 0.10 --phi-need 0.39
  assert_success
}
