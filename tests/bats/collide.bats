#!/usr/bin/env bats
# collide end to end: conservation, determinism, exact resume, the guards,
# and bad input (docs/model.md Sect. 10; the collide issue's list).
load common
load clean_failure
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3
TINY=(--set target.radius=0.03 --set projectile.radius=0.02 --set run.t_end=0.004)

make_input() {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o in.h5 --quiet
}

@test "collide conserves mass exactly and momentum to 1e-12" {
  make_input
  run collide in.h5 -o out.h5 --quiet
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
a, b = h5py.File("in.h5"), h5py.File("out.h5")
assert b.attrs["time"] > 0.0039
m0, m1 = a["particles/mass"][:], b["particles/mass"][:]
assert m0.sum() == m1.sum(), "mass changed"
p = b["log/momentum"][:]
rel = np.abs(p - p[0]).max() / np.abs(p[0]).max()
print(rel)
assert rel < 1e-12, rel
PY
  assert_success
}

@test "collide gives the same bits for 1 and 2 threads" {
  make_input
  OMP_NUM_THREADS=1 collide in.h5 -o one.h5 --quiet
  OMP_NUM_THREADS=2 collide in.h5 -o two.h5 --quiet
  run h5diff one.h5 two.h5 /particles
  assert_success
  run h5diff one.h5 two.h5 /log
  assert_success
}

@test "an interrupted run resumes to the same final state, bit for bit" {
  make_input
  collide in.h5 -o whole.h5 --quiet
  run --separate-stderr collide in.h5 -o part.h5 --quiet --set run.max_steps=7
  assert_success
  assert_file_exists part.checkpoint.h5
  assert_file_not_exists part.h5
  run collide in.h5 -o part.h5 --quiet --resume
  assert_success
  assert_file_not_exists part.checkpoint.h5
  run h5diff whole.h5 part.h5 /particles
  assert_success
  run h5diff whole.h5 part.h5 /log
  assert_success
}

@test "SIGINT writes a checkpoint that --resume continues" {
  make_input
  collide in.h5 -o whole.h5 --quiet --set run.t_end=0.1
  collide in.h5 -o part.h5 --quiet --set run.t_end=0.1 &
  pid=$!
  sleep 0.4
  kill -INT $pid 2>/dev/null || true  # the run may have ended already
  wait $pid || true
  if [ -f part.h5 ]; then skip "the run ended before the signal"; fi
  assert_file_exists part.checkpoint.h5
  collide in.h5 -o part.h5 --quiet --set run.t_end=0.1 --resume
  run h5diff whole.h5 part.h5 /particles
  assert_success
}

@test "snapshots are written at the requested times" {
  make_input
  run collide in.h5 -o out.h5 --quiet --set 'run.snapshots=[0.001, 0.002]'
  assert_success
  assert_file_exists out.snap000.h5
  assert_file_exists out.snap001.h5
  run $PY -c "import h5py; print(h5py.File('out.snap001.h5').attrs['time'])"
  assert_output "0.002"
}

@test "the output carries the step log, the parameters and the provenance of every stage" {
  make_input
  collide in.h5 -o out.h5 --quiet
  run $PY - <<'PY'
import h5py
f = h5py.File("out.h5")
for k in ["time", "dt", "kinetic_energy", "momentum", "density_min", "density_max", "n_yielded"]:
    assert k in f["log"], k
tools = [f["provenance"][g].attrs["tool"] for g in sorted(f["provenance"])]
assert tools == ["mkgrid", "collide"], tools
assert "t_end = 0.004" in f["parameters"].attrs["toml"]
assert f["run"].attrs["stop_reason"] == "reached run.t_end"
PY
  assert_success
}

@test "a collapsing time step stops with a diagnosis and keeps the last good state" {
  make_input
  run --separate-stderr collide in.h5 -o out.h5 --quiet --set integrator.dt_min=1.0
  assert_clean_failure 1 collide out.h5 "time step collapsed"
  [[ "$stderr" == *"particle id"* ]]
  assert_file_exists out.lastgood.h5
  # the state before the failed step: the input's particles, time and step,
  # the provenance of both stages and the reason
  run $PY - <<'PY'
import h5py, numpy as np
a, g = h5py.File("in.h5"), h5py.File("out.lastgood.h5")
assert g.attrs["time"] == 0 and g.attrs["step"] == 0, (g.attrs["time"], g.attrs["step"])
for k in ["id", "position", "velocity", "density", "deviatoric_stress", "mass"]:
    assert np.array_equal(a["particles"][k][:], g["particles"][k][:]), k
tools = [g["provenance"][p].attrs["tool"] for p in sorted(g["provenance"])]
assert tools == ["mkgrid", "collide"], tools
assert "time step collapsed" in g["run"].attrs["stop_reason"], g["run"].attrs["stop_reason"]
PY
  assert_success
}

@test "speeds above the calibration give a warning" {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set projectile.velocity=50 -o fast.h5 --quiet
  run --separate-stderr collide fast.h5 -o out.h5 --quiet --set run.t_end=0.0005
  assert_success
  [[ "$stderr" == *"warning: particle speeds above 30 m/s"* ]]
}

@test "bad input: missing file, not HDF5, missing dataset, NaN" {
  run --separate-stderr collide nothere.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "no such file"
  run --separate-stderr collide "$DATA/not_hdf5.h5" -o out.h5
  assert_clean_failure 1 collide out.h5 "not an HDF5 file"
  run --separate-stderr collide "$DATA/missing_mass.h5" -o out.h5
  assert_clean_failure 1 collide out.h5 "/particles/mass"
  run --separate-stderr collide "$DATA/nan_position.h5" -o out.h5
  assert_clean_failure 1 collide out.h5 "non-finite"
}

@test "bad input: t_end <= 0, negative smoothing length, unknown key, existing output" {
  make_input
  run --separate-stderr collide in.h5 -o out.h5 --set run.t_end=0
  assert_clean_failure 1 collide out.h5 "run.t_end"
  run --separate-stderr collide in.h5 -o out.h5 --set sph.smoothing_length=-0.01
  assert_clean_failure 1 collide out.h5 "sph.smoothing_length"
  run --separate-stderr collide in.h5 -o out.h5 --set sph.nonsense=1
  assert_clean_failure 1 collide out.h5 "unknown key"
  touch out.h5
  run --separate-stderr collide in.h5 -o out.h5
  assert_failure 1
  [[ "$stderr" == *"--force"* ]]
}

@test "bad input: particles on top of each other, filling factor outside the model" {
  make_input
  $PY - <<'PY'
import h5py, shutil
shutil.copy("in.h5", "stack.h5"); shutil.copy("in.h5", "dense.h5")
with h5py.File("stack.h5", "r+") as f:
    f["particles/position"][1] = f["particles/position"][0]
with h5py.File("dense.h5", "r+") as f:
    d = f["particles/density"][:]; d[3] = 2500.0; f["particles/density"][:] = d
PY
  run --separate-stderr collide stack.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "on top of each other"
  run --separate-stderr collide dense.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "filling factor"
}

# A body at rest under the settle stop (census every 2 ms, 6 ms unchanged); extra --set options in "$@".
settle_at_rest() {
  mkgrid --config "$SCENES/small.toml" "${TINY[@]}" --set projectile.velocity=0 -o rest.h5 --quiet
  run collide rest.h5 -o out.h5 --quiet --set run.t_end=1 --set run.stop_when_settled=true \
    --set run.census_interval=0.002 --set run.settle_time=0.006 "$@"
}

@test "the stop criterion ends a run once the fragment census is unchanged" {
  settle_at_rest
  assert_success
  run $PY - <<'PY'
import h5py
f = h5py.File("out.h5")
t = f.attrs["time"]
assert 0.0059 < t < 0.0101, t
assert f["run"].attrs["stop_reason"].startswith("settled"), f["run"].attrs["stop_reason"]
n = f["census/n_fragments"][:]
assert (n == 2).all(), n
PY
  assert_success
}

@test "the settle stop waits for run.settle_after, with the census taken from the start" {
  settle_at_rest --set run.settle_after=0.02
  assert_success
  run $PY - <<'PY'
import h5py
f = h5py.File("out.h5")
t = f.attrs["time"]
assert 0.0199 < t < 0.0221, t
assert f["run"].attrs["stop_reason"].startswith("settled"), f["run"].attrs["stop_reason"]
c = f["census/time"][:]
assert c[0] < 0.0021 and len(c) >= 10, c
PY
  assert_success
}

@test "the leapfrog (default) and Heun's scheme: one and two force evaluations a step, the same trajectory to the time error" {
  make_input
  # Heun needs the switch's own pass (the default's lag is the leapfrog's)
  collide in.h5 -o leap.h5 --quiet --set sph.av_switch=balsara
  collide in.h5 -o heun.h5 --quiet --set sph.av_switch=balsara --set integrator.scheme=heun
  run $PY - <<'PY'
import h5py, numpy as np
a, b, g = h5py.File("leap.h5"), h5py.File("heun.h5"), h5py.File("in.h5")
assert a.attrs["step"] == b.attrs["step"], (a.attrs["step"], b.attrs["step"])
steps = a.attrs["step"]
# One evaluation a step plus the first; Heun two a step.
ia, ib = a["run"].attrs["interactions"], b["run"].attrs["interactions"]
assert abs(ia / ib - (steps + 1) / (2 * steps)) < 0.05, (ia, ib, steps)
def by_id(f):
    return f["particles/position"][:][np.argsort(f["particles/id"][:])]
xa, xb, x0 = by_id(a), by_id(b), by_id(g)
moved = np.sqrt(((xa - x0) ** 2).sum(1)).mean()
diff = np.sqrt(((xa - xb) ** 2).sum(1)).mean()
print(steps, ia, ib, moved, diff)
# Both second-order schemes at the same step: the same trajectory to well
# under 1 % of the displacement (about 0.4 % here: the time error).
assert 0 < diff < 1e-2 * moved, (diff, moved)
PY
  assert_success
}

@test "the plastic alternatives (square-root limiter, per-stage update) run and change the state" {
  make_input
  collide in.h5 -o paper.h5 --quiet
  run collide in.h5 -o root.h5 --set material.yield_limiter=sqrt
  assert_success
  assert_output --partial "square-root limiter"
  collide in.h5 -o stage.h5 --quiet --set integrator.plastic_update=stage
  collide in.h5 -o half.h5 --quiet --set integrator.courant=0.15 --set integrator.force_factor=0.15
  run $PY - <<'PY'
import h5py, numpy as np
def state(path):
    f = h5py.File(path)
    assert f["log/n_yielded"][1:].max() > 0, path
    i = np.argsort(f["particles/id"][:])
    s = f["particles/deviatoric_stress"][:][i]
    assert np.isfinite(s).all(), path
    j2 = (0.5 * (s[:, 0]**2 + s[:, 3]**2 + s[:, 5]**2) + s[:, 1]**2 + s[:, 2]**2 + s[:, 4]**2).mean()
    return j2, f["particles/reference_filling_factor"][:][i], f["particles/velocity"][:][i]
(paper, phi_p, v_p), (root, phi_r, v_r), (stage, phi_s, v_s), (_, phi_h, v_h) = (
    state(p) for p in ("paper.h5", "root.h5", "stage.h5", "half.h5"))
print(paper, root, stage)
# The paper's limiter pulls a yielded state inside the surface, the square
# root returns it onto the surface: more shear stress survives.
assert root > paper, (root, paper)
# The per-stage update commits phi0 on the state the rates are evaluated on
# as well: the compaction the run remembers moves (runs with the same
# settings give the same bits, so any change is the option's), but within a
# step, by less than half of what halving the step (the time error) moves
# it, in phi0 and in the velocities.
d_stage, d_half = np.abs(phi_s - phi_p).max(), np.abs(phi_h - phi_p).max()
dv_stage, dv_half = np.abs(v_s - v_p).max(), np.abs(v_h - v_p).max()
print(d_stage, d_half, dv_stage, dv_half)
assert d_stage > 1e-6, d_stage
assert d_stage < 0.5 * d_half and dv_stage < 0.5 * dv_half, (d_stage, d_half, dv_stage, dv_half)
PY
  assert_success
}

@test "the formulation alternatives (corrected gradient, mass continuity, viscosity without Balsara's switch) run, say so and change the state" {
  make_input
  collide in.h5 -o base.h5 --quiet
  run collide in.h5 -o corr.h5 --set sph.gradient_correction=velocity
  assert_success
  assert_output --partial "corrected velocity gradient"
  run collide in.h5 -o mass.h5 --set sph.continuity=mass
  assert_success
  assert_output --partial "continuity sum_b m_b"
  run collide in.h5 -o bals.h5 --set sph.av_switch=none
  assert_success
  refute_output --partial "Balsara switch"
  run collide in.h5 -o base2.h5
  assert_output --partial "Balsara switch"
  run collide in.h5 -o bad.h5 --quiet --set sph.av_switch=monaghan
  assert_failure 1
  assert_output --partial "sph.av_switch"
  collide in.h5 -o half.h5 --quiet --set integrator.courant=0.15 --set integrator.force_factor=0.15
  run $PY - <<'PY'
import h5py, numpy as np
def state(path):
    f = h5py.File(path)
    i = np.argsort(f["particles/id"][:])
    p = f["log/momentum"][:]
    return (f["particles/position"][:][i], f["particles/velocity"][:][i], f["log/kinetic_energy"][-1],
            np.abs(p - p[0]).max() / np.abs(p[0]).max())
g = h5py.File("in.h5")
x_in = g["particles/position"][:][np.argsort(g["particles/id"][:])]
x0, v0, ke0, _ = state("base.h5")
_, v_half, ke_half, _ = state("half.h5")
moved = np.sqrt(((x0 - x_in) ** 2).sum(1)).mean()
time_error = np.abs(v_half - v0).max()
for name in ("corr.h5", "mass.h5", "bals.h5"):
    x, v, ke, drift = state(name)
    assert np.isfinite(x).all() and np.isfinite(v).all(), name
    # another spatial discretisation: the velocities move by more than
    # halving the step moves them (the time error) ...
    assert np.abs(v - v0).max() > 3 * time_error, (name, np.abs(v - v0).max(), time_error)
    # ... in the same collision (the particles' paths within 2 % of their
    # mean displacement), and with the momentum equation unchanged the
    # momentum is kept to round-off
    assert np.sqrt(((x - x0) ** 2).sum(1)).mean() < 0.02 * moved, name
    assert drift < 1e-12, (name, drift)
# Without the switch the viscosity acts in shear as well: less kinetic
# energy is left, by more than the time error's change of it.
_, _, ke_none, _ = state("bals.h5")
print(ke0, ke_half, ke_none)
assert ke0 - ke_none > 3 * abs(ke_half - ke0), (ke0, ke_none, ke_half)
PY
  assert_success
}

@test "the lagged switch (default): says so, same bits on 1 and 2 threads, resumes bit for bit, differs from the pass by a first-order time error, leapfrog only" {
  make_input
  LAG=(--set sph.av_switch=balsara_lagged)
  PASS=(--set sph.av_switch=balsara)
  run env OMP_NUM_THREADS=1 collide in.h5 -o default.h5
  assert_success
  assert_output --partial "Balsara switch (lagged by one step)"
  run env OMP_NUM_THREADS=1 collide in.h5 -o one.h5 "${LAG[@]}"
  assert_success
  assert_output --partial "Balsara switch (lagged by one step)"
  OMP_NUM_THREADS=2 collide in.h5 -o two.h5 --quiet "${LAG[@]}"
  run h5diff one.h5 two.h5 /particles
  assert_success
  run h5diff one.h5 default.h5 /particles
  assert_success
  run --separate-stderr collide in.h5 -o part.h5 --quiet "${LAG[@]}" --set run.max_steps=7
  assert_success
  run $PY -c 'import h5py; f = h5py.File("part.checkpoint.h5"); s = f["integrator/av_switch"][:]; assert ((s >= 0) & (s <= 1)).all(), s; print(s.mean())'
  assert_success
  run collide in.h5 -o part.h5 --quiet "${LAG[@]}" --resume
  assert_success
  run h5diff one.h5 part.h5 /particles
  assert_success
  HALF=(--set integrator.courant=0.15 --set integrator.force_factor=0.15)
  collide in.h5 -o exact.h5 --quiet "${PASS[@]}"
  collide in.h5 -o exact_half.h5 --quiet "${PASS[@]}" "${HALF[@]}"
  collide in.h5 -o lag_half.h5 --quiet "${LAG[@]}" "${HALF[@]}"
  run $PY - <<'PY'
import h5py, numpy as np
def pos(path):  # in id order: the particles are sorted by cell
    f = h5py.File(path)
    return f["particles/position"][:][np.argsort(f["particles/id"][:])]
def rms(a, b):
    return np.sqrt((np.sum((pos(a) - pos(b))**2, axis=1)).mean())
lag, time_err, lag_half = rms("one.h5", "exact.h5"), rms("exact.h5", "exact_half.h5"), rms("lag_half.h5", "exact_half.h5")
print(lag, time_err, lag_half)
# The lag is an error of the time integration: at the default step it is of
# the size of the scheme's own (measured: 7.0e-6 against 8.8e-6 m rms), and
# it halves with the step (3.3e-6 m), i.e. it is of first order in dt.
assert 0 < lag < 1.5 * time_err, (lag, time_err)
assert lag_half < 0.7 * lag, (lag_half, lag)
PY
  assert_success
  run collide in.h5 -o heun.h5 --quiet "${LAG[@]}" --set integrator.scheme=heun
  assert_failure 1
  assert_output --partial "needs integrator.scheme"
  assert_file_not_exists heun.h5
  # the default with Heun's scheme: the same stop, and the message names the fix
  run collide in.h5 -o heun.h5 --quiet --set integrator.scheme=heun
  assert_failure 1
  assert_output --partial 'set sph.av_switch = "balsara"'
  assert_file_not_exists heun.h5
}

# The run with the options "$@" on one thread is one.h5: the same bits on two
# threads; a run stopped after 7 steps (part.h5 and its checkpoint); its
# resume gives one.h5's bits.
same_bits_on_two_threads() {
  OMP_NUM_THREADS=2 collide in.h5 -o two.h5 --quiet "$@"
  run h5diff one.h5 two.h5 /particles
  assert_success
}
stop_after_7_steps() {
  run --separate-stderr collide in.h5 -o part.h5 --quiet "$@" --set run.max_steps=7
  assert_success
}
resume_gives_one_h5() {
  run collide in.h5 -o part.h5 --quiet "$@" --resume
  assert_success
  run h5diff one.h5 part.h5 /particles
  assert_success
}

@test "the time-dependent viscosity (morris_monaghan): says so, same bits on 1 and 2 threads, resumes bit for bit, factors in [floor, 1] that the impact raises, leapfrog only" {
  make_input
  MM=(--set sph.av_switch=morris_monaghan)
  run env OMP_NUM_THREADS=1 collide in.h5 -o one.h5 "${MM[@]}"
  assert_success
  assert_output --partial "time-dependent viscosity coefficient (Morris & Monaghan)"
  same_bits_on_two_threads "${MM[@]}"
  # Other physics than the default's lagged switch.
  collide in.h5 -o default.h5 --quiet
  run h5diff -q one.h5 default.h5 /particles/velocity
  assert_failure
  stop_after_7_steps "${MM[@]}"
  run $PY - <<'PY'
import h5py
f = h5py.File("part.checkpoint.h5")
s = f["integrator/av_switch"][:]
# The floor 0.1 (sph.av_alpha_min / sph.alpha) and the top 1; the converging
# flow of the impact has raised some factors above the floor.
assert (s >= 0.1 - 1e-12).all() and (s <= 1.0).all(), (s.min(), s.max())
assert s.max() > 0.101, s.max()
PY
  assert_success
  resume_gives_one_h5 "${MM[@]}"
  run collide in.h5 -o heun.h5 --quiet "${MM[@]}" --set integrator.scheme=heun
  assert_failure 1
  assert_output --partial 'sph.av_switch = "morris_monaghan" needs integrator.scheme = "leapfrog"'
  run collide in.h5 -o floor.h5 --quiet "${MM[@]}" --set sph.av_alpha_min=2
  assert_failure 1
  assert_output --partial "sph.av_alpha_min <= sph.alpha"
}

@test "the time-dependent viscosity with Balsara's factor (morris_monaghan_balsara): says so, same bits on 1 and 2 threads, resumes bit for bit, factor = coefficient times Balsara's" {
  make_input
  MB=(--set sph.av_switch=morris_monaghan_balsara)
  run env OMP_NUM_THREADS=1 collide in.h5 -o one.h5 "${MB[@]}"
  assert_success
  assert_output --partial "time-dependent viscosity coefficient (Morris & Monaghan) times the lagged Balsara switch"
  same_bits_on_two_threads "${MB[@]}"
  collide in.h5 -o mm.h5 --quiet --set sph.av_switch=morris_monaghan
  run h5diff -q one.h5 mm.h5 /particles/velocity
  assert_failure
  stop_after_7_steps "${MB[@]}"
  run $PY - <<'PY'
import h5py
f = h5py.File("part.checkpoint.h5")
c, s = f["integrator/av_coefficient"][:], f["integrator/av_switch"][:]
assert (c >= 0.1 - 1e-12).all() and (c <= 1.0).all() and c.max() > 0.101, (c.min(), c.max())
assert (s >= 0).all() and (s <= c + 1e-15).all() and (s < c).any(), (s.min(), s.max())
PY
  assert_success
  resume_gives_one_h5 "${MB[@]}"
}

@test "the single-precision pair loop (sph.pair_precision = single): says so, same bits on 1 and 2 threads, resumes bit for bit, the double run's trajectory to 1e-7 of the displacement, and a clear error where it does not apply" {
  make_input
  SP=(--set sph.pair_precision=single)
  run env OMP_NUM_THREADS=1 collide in.h5 -o one.h5 "${SP[@]}"
  if [[ "$output" == *"this build has no AVX-512"* ]]; then
    skip "built without AVX-512: no vector pair loop, no single precision"
  fi
  assert_success
  assert_output --partial "pair loop in single precision"
  same_bits_on_two_threads "${SP[@]}"
  stop_after_7_steps "${SP[@]}"
  resume_gives_one_h5 "${SP[@]}"
  collide in.h5 -o double.h5 --quiet
  run $PY - <<'PY'
import h5py, numpy as np
a, b, g = h5py.File("one.h5"), h5py.File("double.h5"), h5py.File("in.h5")
def by_id(f):
    return f["particles/position"][:][np.argsort(f["particles/id"][:])]
xa, xb, x0 = by_id(a), by_id(b), by_id(g)
moved = np.sqrt(((xb - x0) ** 2).sum(1)).mean()
diff = np.sqrt(((xa - xb) ** 2).sum(1)).mean()
p = a["log/momentum"][:]
rel = np.abs(p - p[0]).max() / np.abs(p[0]).max()
print(moved, diff, rel)
# The float rounding of the pair sums (2.6e-7 of the largest rate) moves the
# trajectory by 5e-9 of the displacement, far less than the time error
# (about 4e-3, the leapfrog against Heun above); momentum is conserved to
# the float rounding of each particle's sums (1.8e-10; the double loop's
# 5e-15).
assert 0 < diff < 1e-7 * moved, (diff, moved)
assert rel < 1e-8, rel
PY
  assert_success
  run collide in.h5 -o x.h5 --quiet "${SP[@]}" --set sph.xsph=0.5
  assert_failure 1
  assert_output --partial 'sph.pair_precision = "single" covers only the vector pair loop'
  assert_output --partial "sph.xsph is on"
  assert_file_not_exists x.h5
}
