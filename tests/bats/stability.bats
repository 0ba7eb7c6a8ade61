#!/usr/bin/env bats
# Numerical stability on stiff and extreme cases (docs/stability.md). Each
# case either runs to its end with finite values and a kinetic energy that
# never rises above its initial value by more than 1e-3 (relative; the model
# has no energy source but the initial motion), or stops with a clear
# message, exit status 1 and no output file.
load common
load clean_failure
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3
STAB="$ROOT/pipelines/stability"
# The collision at a few hundred particles a body (0.03 m and 0.02 m, 1050
# particles), 4 ms: the impact and the first compression.
TINY=(--set target.radius=0.03 --set projectile.radius=0.02)
RUN=(--quiet --set run.log_interval=1)
T4=(--set run.t_end=0.004)
# The results do not depend on the thread count; a passive wait keeps these
# short runs fast on a loaded two-core machine.
export OMP_WAIT_POLICY=passive

# check OUT.h5: finite, bounded kinetic energy; prints the case's row.
check() {
  run $PY "$STAB/check.py" "$@"
  echo "$output"
  assert_success
}

# Removes the (asserted) speed warning from $stderr, for assert_clean_failure.
drop_speed_warning() {
  [[ "$stderr" == "collide: warning: particle speeds above 30 m/s"* ]] || fail "no speed warning: $stderr"
  stderr=$(grep -v '^collide: warning: ' <<<"$stderr")
}

# the largest step of the log, in s
dt_max() { $PY -c 'import h5py,sys; print(h5py.File(sys.argv[1])["log/dt"][1:].max())' "$1"; }

@test "stability: filling factor 0.57, near phi_max: runs, and the step shrinks with the stiffer K" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set material.phi_i=0.57 -o in.h5 --quiet
  collide in.h5 -o out.h5 "${RUN[@]}" "${T4[@]}"
  check out.h5 --name phi0.57
  # Courant: 0.3 h / (c_L + 0.6 alpha c_bulk) = 1.079e-4 s at phi = 0.57
  # (K = 9.383e5 Pa), against 2.24e-4 s at phi = 0.35.
  run $PY -c 'import sys; d=float(sys.argv[1]); print(d); assert abs(d/1.0794e-4-1) < 0.01' "$(dt_max out.h5)"
  assert_success
}

@test "stability: filling factor 0.15, near phi_min: runs" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set material.phi_i=0.15 -o in.h5 --quiet
  collide in.h5 -o out.h5 "${RUN[@]}" "${T4[@]}"
  check out.h5 --name phi0.15
}

@test "stability: 30 m/s gives no warning; 50 and 100 m/s run and warn that the model is outside its range" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set projectile.velocity=30 -o v30.h5 --quiet
  run --separate-stderr collide v30.h5 -o v30_out.h5 "${RUN[@]}" --set run.t_end=0.002
  assert_success
  [ -z "$stderr" ] || fail "unexpected stderr at 30 m/s: $stderr"
  for v in 50 100; do
    mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set projectile.velocity=$v -o v$v.h5 --quiet
    run --separate-stderr collide v$v.h5 -o v${v}_out.h5 "${RUN[@]}" "${T4[@]}"
    assert_success
    [[ "$stderr" == *"collide: warning: particle speeds above 30 m/s"*"outside its range"* ]] || fail "no warning at $v m/s: $stderr"
    # both compact some particles beyond the matrix density (phi 1.007 and 1.36)
    [[ "$stderr" == *"collide: warning: the filling factor reached 1."*"denser than the matrix"* ]] || fail "no phi warning at $v m/s: $stderr"
  done
  check v50_out.h5 --name v50
  # 100 m/s: the displacement limit of the step (no particle moves more than
  # C h relative to the centre of mass) keeps the projectile from crossing
  # the 21.5 mm gap in one step; without it E_kin jumped to 1.39 E_kin(0).
  check v100_out.h5 --name v100
}

@test "stability: phi_sigma 0.1 and 0.2 stop seedclumps by default; redraw and clip run" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o grid.h5 --quiet
  # R_c = dx: 378 clumps, so that even 0.1 draws outside [0.12, 0.58].
  for s in 0.1 0.2; do
    run --separate-stderr seedclumps grid.h5 -o bad.h5 --set clumps.sigma=$s --set clumps.radius=5.2e-3
    assert_clean_failure 1 seedclumps bad.h5 "clumps drew a filling factor outside [0.12, 0.58]"
    [[ "$stderr" == *'set clumps.policy = "redraw"'* ]] || fail "no hint: $stderr"
  done
  for policy in redraw clip; do
    seedclumps grid.h5 -o $policy.h5 --quiet --set clumps.sigma=0.2 --set clumps.radius=5.2e-3 --set clumps.policy=$policy
    collide $policy.h5 -o ${policy}_out.h5 "${RUN[@]}" "${T4[@]}"
    check ${policy}_out.h5 --name "sigma0.2-$policy"
  done
}

@test "stability: a stiff elastic sphere (K = 1 GPa): the step scales with 1/c" {
  for K in 1e9 1e7; do
    mkgrid --config "$SCENES/small.toml" --set scene.geometry=sphere --set target.radius=0.03 \
      --set material.model=elastic --set material.bulk_modulus=$K --set material.shear_modulus=$($PY -c "print($K/2)") \
      --set lattice.velocity_noise=0.01 -o el$K.h5 --quiet
    collide el$K.h5 -o el${K}_out.h5 "${RUN[@]}" --set run.t_end=1e-4
    check el${K}_out.h5 --name "elastic-K$K"
  done
  # dt_max = 0.3 h / (c_L + 0.6 c_bulk), rho = 700 kg/m^3, mu = K/2:
  # 2.588e-6 s at 1 GPa, 10 times that at 10 MPa.
  run $PY -c 'import sys; a,b=map(float,sys.argv[1:]); print(a,b); assert abs(a/2.588e-6-1)<0.01 and abs(b/a/10-1)<1e-3' \
    "$(dt_max el1e9_out.h5)" "$(dt_max el1e7_out.h5)"
  assert_success
}

@test "stability: bodies of one and two particles run" {
  mkgrid --config "$SCENES/small.toml" --set scene.geometry=box --set 'box.size=[5.2e-3,5.2e-3,5.2e-3]' \
    --set 'box.velocity=[1,0,0]' -o one.h5 --quiet
  collide one.h5 -o one_out.h5 "${RUN[@]}" "${T4[@]}"
  check one_out.h5 --name one
  mkgrid --config "$SCENES/small.toml" --set scene.geometry=box --set 'box.size=[10.4e-3,5.2e-3,5.2e-3]' -o two.h5 --quiet
  $PY "$STAB/edit.py" two.h5 two_10.h5 approach 10
  collide two_10.h5 -o two_out.h5 "${RUN[@]}" --set run.t_end=0.01
  check two_out.h5 --name two-approach-10
  run $PY -c 'import h5py; assert h5py.File("one_out.h5")["particles/id"].shape == (1,); assert h5py.File("two_out.h5")["particles/id"].shape == (2,)'
  assert_success
}

@test "stability: h larger than the body: every particle is a neighbour of every other" {
  mkgrid --config "$SCENES/small.toml" --set scene.geometry=sphere --set target.radius=0.03 \
    --set sph.smoothing_length=0.1 --set lattice.velocity_noise=0.01 -o in.h5 --quiet
  collide in.h5 -o out.h5 "${RUN[@]}" --set run.t_end=0.005
  check out.h5 --name h0.1
  # the leapfrog: one rate evaluation a step and one before the first, N (N - 1) pairs each
  run $PY -c 'import h5py; f=h5py.File("out.h5"); n=len(f["particles/id"]); s=f.attrs["step"]; i=f["run"].attrs["interactions"]; print(n,s,i); assert i == (s+1)*n*(n-1)'
  assert_success
}

@test "stability: one particle 1 km away costs no memory" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o in.h5 --quiet
  $PY "$STAB/edit.py" in.h5 far.h5 far 1000
  /usr/bin/time -f "%M" -o rss_near collide in.h5 -o near_out.h5 "${RUN[@]}" "${T4[@]}"
  /usr/bin/time -f "%M" -o rss_far collide far.h5 -o far_out.h5 "${RUN[@]}" "${T4[@]}"
  check far_out.h5 --name far-1km
  echo "peak RSS: near $(cat rss_near) KB, far $(cat rss_far) KB"
  [ "$(cat rss_far)" -lt $(( $(cat rss_near) + 8192 )) ] || fail "far particle: peak RSS $(cat rss_far) KB"
}

@test "stability: a particle thrown into the body at 1e4 m/s runs (dt follows the viscous signal)" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o in.h5 --quiet
  $PY "$STAB/edit.py" in.h5 fast.h5 fast -1e4
  run --separate-stderr collide fast.h5 -o out.h5 "${RUN[@]}" "${T4[@]}"
  assert_success
  check out.h5 --name fast-in-1e4
}

@test "stability: a particle leaving its neighbours at 100 m/s runs with finite values" {
  # Receding pairs get no viscous signal; before the displacement limit the
  # 2.24e-4 s step carried the particle 22 mm (> h), its density fell below
  # zero in the predictor and the run stopped at step 1 (docs/stability.md).
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o in.h5 --quiet
  $PY "$STAB/edit.py" in.h5 fast.h5 fast 100
  run --separate-stderr collide fast.h5 -o out.h5 "${RUN[@]}" "${T4[@]}"
  assert_success
  check out.h5 --name leaving-at-100
}

@test "stability: a collapsing time step stops the run with a diagnosis" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o in.h5 --quiet
  run --separate-stderr collide in.h5 -o out.h5 "${RUN[@]}" "${T4[@]}" --set integrator.dt_min=1e-4
  assert_clean_failure 1 collide out.h5 "the time step collapsed to"
  [[ "$stderr" == *"integrator.dt_min = 0.0001 s), limited by the Courant/displacement criterion at particle id"* ]] || fail "$stderr"
  assert_file_exists out.lastgood.h5
  # a state that drives dt below the default dt_min at once
  $PY "$STAB/edit.py" in.h5 fast.h5 fast -1e7
  run --separate-stderr collide fast.h5 -o out2.h5 "${RUN[@]}" "${T4[@]}"
  drop_speed_warning
  assert_clean_failure 1 collide out2.h5 "the time step collapsed to"
  [[ "$stderr" == *"(t = 0 s, step 0; last good state in out2.lastgood.h5)"* ]] || fail "$stderr"
}

@test "stability: a clumpy body at rest stays at rest for 3 sound-crossing times, with and without 1 mm/s noise" {
  # R = 0.03 m: 3 * 2R / c_L = 0.0101 s (the full check is `make stability`)
  for scene in rest rest_noise; do
    mkgrid --config "$STAB/$scene.toml" --set target.radius=0.03 -o grid_$scene.h5 --quiet
    seedclumps grid_$scene.h5 -o in_$scene.h5 --quiet >/dev/null
    collide in_$scene.h5 -o out_$scene.h5 --quiet --set run.t_end=0.0101
    fof out_$scene.h5 -o fof_$scene.h5 --quiet
  done
  run $PY "$STAB/rest.py" in_rest.h5 out_rest.h5 --fof fof_rest.h5 --v-max 1e-12
  echo "$output"
  assert_success
  run $PY "$STAB/rest.py" in_rest_noise.h5 out_rest_noise.h5 --fof fof_rest_noise.h5 --v-max 5e-3
  echo "$output"
  assert_success
}
