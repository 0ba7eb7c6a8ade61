#!/usr/bin/env bats
# collide's energy ledger (docs/collide.md, "The energy ledger"): an elastic
# collision books no plastic work and closes its balance, a piston's
# compaction books the work integral of Sigma(phi) dV, and a resumed run
# carries the same ledger bit for bit.
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

@test "ledger: an elastic collision books no plastic work and closes to 1e-3 at every log row" {
  # The small scene's spheres, linear elastic (K = 1 MPa, mu = 0.5 MPa, so
  # c_L = 50 m/s), at 2 m/s: contact, compression and rebound by 10 ms.
  mkgrid --quiet --config "$SCENES/small.toml" --set material.model=\"elastic\" --set material.bulk_modulus=1e6 \
    --set material.shear_modulus=5e5 --set projectile.velocity=2 -o in.h5
  run collide in.h5 -o out.h5 --quiet --set run.t_end=0.01
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
L = h5py.File("out.h5")["log"]
for k, u in [("kinetic_energy", "J"), ("elastic_energy", "J"), ("work_viscosity", "J"),
             ("work_plastic_compaction", "J"), ("work_plastic_tension", "J"), ("work_plastic_shear", "J"),
             ("work_shear_modulus", "J"), ("work_artificial_stress", "J"), ("energy_residual", "J"),
             ("energy_error", "1")]:
    assert L[k].attrs["units"] == u, k
for k in ("work_plastic_compaction", "work_plastic_tension", "work_plastic_shear"):
    assert (L[k][:] == 0).all(), k
ek, el = L["kinetic_energy"][:], L["elastic_energy"][:]
assert el.max() > 0.1 * ek[0], "the bodies must have been compressed"
assert L["work_viscosity"][-1] > 0.05 * ek[0], "the viscosity must have worked"
err = L["energy_error"][:]
assert np.abs(err).max() <= 1e-3, np.abs(err).max()
total = ek + el + L["work_viscosity"][:] + L["work_shear_modulus"][:] + L["work_artificial_stress"][:]
assert np.allclose(total - (ek[0] + el[0]), L["energy_residual"][:], rtol=0, atol=1e-12 * ek[0])
print(f"max |energy_error| {np.abs(err).max():.2e}")
PY
  assert_success
}

@test "ledger: the piston's compaction books the work integral of Sigma(phi) dV to 1 %" {
  # The compaction scene of the validation (pistons into a dust block) on a
  # lattice twice as coarse: 17 mm of piston travel compacts the block
  # along Eq. 9's Sigma branch.
  mkgrid --quiet --config "$ROOT/pipelines/validation/compaction.toml" --set lattice.spacing=5.2e-3 \
    --set sph.smoothing_length=19.5e-3 -o in.h5
  run collide in.h5 -o out.h5 --quiet --set run.snapshots=[]
  assert_success
  run $PY "$BATS_TEST_DIRNAME/helpers/compaction_work.py" in.h5 out.h5 0 1
  assert_success
  echo "$output"
  $PY -c "import sys; n, r = int(sys.argv[1]), float(sys.argv[2]); assert n > 500 and abs(r) <= 0.01, (n, r)" \
    "$(echo "$output" | awk '{print $2}')" "$(echo "$output" | awk '{print $8}')"
  # The pistons' work on the block is booked (work_kinematic_bodies); with it
  # and the energy the semi-discrete equations create, the balance closes to
  # 1e-3 of that work.
  run $PY - <<'PY'
import h5py
L = h5py.File("out.h5")["log"]
w = L["work_kinematic_bodies"][-1]
assert w > L["work_plastic_compaction"][-1] > 0, w
left = L["energy_residual"][-1] - L["energy_discretisation"][-1]
assert abs(left) <= 1e-3 * w, (left, w)
print(f"pistons {w:.4f} J, unaccounted {left:.2e} J")
PY
  assert_success
}

@test "ledger: a resumed dust collision carries the same ledger bit for bit" {
  mkgrid --quiet --config "$SCENES/small.toml" --set target.radius=0.03 --set projectile.radius=0.02 \
    --set projectile.velocity=12.5 -o in.h5
  run collide in.h5 -o whole.h5 --quiet --set run.t_end=0.006
  assert_success
  run collide in.h5 -o part.h5 --quiet --set run.t_end=0.006 --set run.max_steps=25
  [ -f part.checkpoint.h5 ] || fail "no checkpoint after run.max_steps: $output"
  run collide in.h5 -o part.h5 --quiet --set run.t_end=0.006 --set run.max_steps=0 --resume
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
a, b = h5py.File("whole.h5")["log"], h5py.File("part.h5")["log"]
for k in ("elastic_energy", "work_viscosity", "work_plastic_compaction", "work_plastic_tension",
          "work_plastic_shear", "work_shear_modulus", "energy_residual", "energy_discretisation"):
    assert np.array_equal(a[k][-1:], b[k][-1:]), k
assert a["work_plastic_compaction"][-1] > 0 and a["work_plastic_shear"][-1] > 0 and a["work_viscosity"][-1] > 0
PY
  assert_success
}

@test "ledger: the energy-consistent formulation closes a plastic dust collision to 1e-3; the default does not" {
  # The small scene at 10 m/s: compaction, tension, the von Mises limiter and
  # the viscosity all work. With the strain rate and the continuity weighted
  # as the momentum equation (m_b/rho_a) the semi-discrete system conserves
  # energy, and the balance closes to the time integration's error.
  mkgrid --quiet --config "$SCENES/small.toml" -o in.h5
  run collide in.h5 -o consistent.h5 --quiet --set run.t_end=0.012 --set sph.strain_rate_weight=\"own\" \
    --set sph.continuity=\"mass\"
  assert_success
  run collide in.h5 -o default.h5 --quiet --set run.t_end=0.012
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
c, d = h5py.File("consistent.h5")["log"], h5py.File("default.h5")["log"]
for k in ("work_plastic_compaction", "work_plastic_tension", "work_plastic_shear", "work_viscosity"):
    assert c[k][-1] > 0.001 * c["kinetic_energy"][0], k
assert np.abs(c["energy_error"][:]).max() <= 1e-3, np.abs(c["energy_error"][:]).max()
assert abs(d["energy_error"][-1]) > 1e-2, d["energy_error"][-1]
# The default's residual is the semi-discrete equations' (energy_discretisation):
# less it, the time integration's share closes to 1e-3 as the consistent one's;
# the consistent equations create no energy (to rounding).
e0 = d["kinetic_energy"][0] + d["elastic_energy"][0]
assert d["energy_discretisation"].attrs["units"] == "J" and d["energy_error_integration"].attrs["units"] == "1"
assert np.abs(d["energy_error_integration"][:]).max() <= 1e-3, np.abs(d["energy_error_integration"][:]).max()
assert d["energy_discretisation"][-1] > 0.9 * d["energy_residual"][-1] > 0, d["energy_discretisation"][-1]
assert np.allclose(d["energy_error"][:] - d["energy_discretisation"][:] / e0, d["energy_error_integration"][:],
                   rtol=0, atol=1e-12)
assert np.abs(c["energy_discretisation"][:]).max() <= 1e-12 * e0, np.abs(c["energy_discretisation"][:]).max()
print(f"consistent {np.abs(c['energy_error'][:]).max():.2e}, default {d['energy_error'][-1]:.2e}"
      f" (discretisation {d['energy_discretisation'][-1] / e0:.2e})")
PY
  assert_success
}

@test "ledger: the two controls of the clump effect create no energy in a plastic dust collision" {
  # The small scene at 10 m/s, as above: the viscosity everywhere with the
  # energy-consistent weights (nsconsistent), and the default's weights with
  # the momentum equation m_b (sigma_a + sigma_b)/(rho_a rho_b)
  # (sph.momentum = symmetric), with the default's switch and without it.
  mkgrid --quiet --config "$SCENES/small.toml" -o in.h5
  run collide in.h5 -o nsconsistent.h5 --quiet --set run.t_end=0.012 --set sph.strain_rate_weight=\"own\" \
    --set sph.continuity=\"mass\" --set sph.av_switch=\"none\"
  assert_success
  run collide in.h5 -o symmetric.h5 --set run.t_end=0.012 --set sph.momentum=\"symmetric\"
  assert_success
  assert_output --partial "momentum m_b (sigma_a + sigma_b)/(rho_a rho_b)"
  run collide in.h5 -o nssymmetric.h5 --quiet --set run.t_end=0.012 --set sph.momentum=\"symmetric\" \
    --set sph.av_switch=\"none\"
  assert_success
  run collide in.h5 -o default.h5 --quiet --set run.t_end=0.012
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
d = h5py.File("default.h5")
for name in ("nsconsistent", "symmetric", "nssymmetric"):
    f = h5py.File(name + ".h5")
    c = f["log"]
    e0 = c["kinetic_energy"][0] + c["elastic_energy"][0]
    assert c["work_plastic_compaction"][-1] > 0.001 * c["kinetic_energy"][0], name
    assert np.abs(c["energy_discretisation"][:]).max() <= 1e-12 * e0, (name, np.abs(c["energy_discretisation"][:]).max())
    assert np.abs(c["energy_error"][:]).max() <= 1e-3, (name, np.abs(c["energy_error"][:]).max())
    # and the state differs from the default's: the control changes the physics
    assert not np.array_equal(f["particles/velocity"][:], d["particles/velocity"][:]), name
print("ok")
PY
  assert_output "ok"
}

@test "collide: sph.momentum = symmetric is refused with every kernel gradient corrected and with single precision" {
  mkgrid --quiet --config "$SCENES/small.toml" -o in.h5
  run collide in.h5 -o out.h5 --quiet --set run.t_end=0.001 --set sph.momentum=\"symmetric\" \
    --set sph.gradient_correction=\"all\"
  assert_failure 1
  assert_output --partial "sph.momentum = \"symmetric\" is built for the uncorrected kernel gradient"
  assert_file_not_exists out.h5
  run collide in.h5 -o out.h5 --quiet --set run.t_end=0.001 --set sph.momentum=\"symmetric\" \
    --set sph.pair_precision=\"single\"
  assert_failure 1
  assert_output --partial "sph.momentum is \"symmetric\""
}

@test "ledger: energy.py adopt digests a run made elsewhere, its ledger row for row and its outcome" {
  # The energy page takes the ledger of an outcome run (an hour long at dx
  # 2.0 mm) from its output rather than running it again.
  mkgrid --quiet --config "$SCENES/small.toml" --set target.radius=0.03 --set projectile.radius=0.02 \
    --set projectile.velocity=12.5 -o in.h5
  run collide in.h5 -o final.h5 --quiet --set run.t_end=0.006
  assert_success
  run $PY "$ROOT/pipelines/energy/energy.py" adopt --bin "$ROOT/bin" --final final.h5 --res fine --v 12.5 \
    --label default --work w
  assert_success
  run $PY - <<'PY'
import csv, h5py, numpy as np
L = h5py.File("final.h5")["log"]
rows = list(csv.DictReader(open("w/ledger.csv")))
assert len(rows) == len(L["time"]) > 5, (len(rows), len(L["time"]))
for col, key in (("time", "time"), ("W_shear", "work_plastic_shear"), ("error", "energy_error"),
                 ("E_disc", "energy_discretisation"), ("error_int", "energy_error_integration")):
    got = np.array([float(r[col]) for r in rows])
    assert np.allclose(got, L[key][:], rtol=1e-6, atol=1e-12 * abs(L["kinetic_energy"][0])), col
o = list(csv.DictReader(open("w/outcome.csv")))[0]
assert (o["resolution"], o["v0"], o["label"]) == ("fine", "12.5", "default"), o
assert abs(float(o["t_end"]) - 0.006) < 1e-9 and 0 < float(o["m1_over_mtot"]) <= 1, o
PY
  assert_success
  # a missing run output is an error before any work, and makes no folder
  run $PY "$ROOT/pipelines/energy/energy.py" adopt --bin "$ROOT/bin" --final missing.h5 --res fine --v 12.5 \
    --label default --work w2
  assert_failure
  assert_output --partial "no run output missing.h5"
  [ ! -e w2 ]
}
