#!/usr/bin/env bats
# fof end to end: the fragments and catalogue it writes, the link rule,
# determinism, and every bad input (docs/model.md Sect. 10).
load common
load clean_failure
load fragments_input
bats_require_minimum_version 1.5.0

@test "fof: two separated bodies are two fragments, numbered by mass" {
  make_bodies in.h5
  run --separate-stderr fof in.h5 -o out.h5
  assert_success
  [[ "$stderr" == *"fof: timing: read "*", grid "*", union-find "*", catalogue "* ]] || fail "no timing: $stderr"
  assert_output --regexp "^fof: 638 particles, 2 fragments \(0 single particles\), largest 515 particles"
  assert_file_exists out.xmf
  grep -q 'fragment' out.xmf
  run $PY - <<'PY'
import h5py, numpy as np
f = h5py.File("out.h5")
p, c = f["particles"], f["fragments"]
frag, body = p["fragment"][:], p["body"][:]
assert (frag == body).all(), "fragment 0 must be the target, 1 the projectile"
assert c.attrs["n_fragments"] == 2 and c.attrs["link_rule"] == "distance < linking_length"
assert abs(c.attrs["linking_length"] - 0.021) < 1e-15
units = {"n_particles": "1", "mass": "kg", "centre_of_mass": "m", "velocity": "m/s",
         "mean_filling_factor": "1", "energy_translational": "J", "energy_rotational": "J",
         "energy_librational": "J"}
for name, u in units.items():
    assert c[name].attrs["units"] == u, name
    assert c[name].shape[0] == 2, name
assert p["fragment"].attrs["units"] == "1"
assert list(c["n_particles"][:]) == [515, 123]
m, x, v = p["mass"][:], p["position"][:], p["velocity"][:]
for k in range(2):
    s = frag == k
    M = m[s].sum()
    assert abs(c["mass"][k] - M) < 1e-12 * M
    assert np.allclose(c["centre_of_mass"][k], (m[s, None] * x[s]).sum(0) / M, rtol=0, atol=1e-12)
    assert abs(c["mean_filling_factor"][k] - 0.35) < 1e-12
    E = 0.5 * (m[s] * (v[s] ** 2).sum(1)).sum()
    got = c["energy_translational"][k] + c["energy_rotational"][k] + c["energy_librational"][k]
    assert abs(got - E) <= 1e-12 * max(E, 1e-300), (got, E)
# Projectile moves at v0 = 10 m/s, target rests: all of it translational.
assert abs(c["energy_translational"][1] - 0.5 * c["mass"][1] * 100) < 1e-9
assert c["energy_translational"][0] == 0
tools = [g.attrs["tool"] for g in f["provenance"].values()]
assert tools == ["mkgrid", "fof"], tools
assert "linking_length" in f["parameters"].attrs["toml"]
PY
  assert_success
}

@test "fof: the catalogue of a clustered set, energies summing to sum m v^2/2" {
  make_bodies bodies.h5
  make_clustered bodies.h5 in.h5
  run fof in.h5 -o out.h5 --quiet
  assert_success
  assert_output ""
  run $PY - <<'PY'
import h5py, numpy as np
f = h5py.File("out.h5")
c, p = f["fragments"], f["particles"]
n = c["n_particles"][:]
assert list(n[:10]) == [300, 100, 40, 20, 20, 10, 5, 3, 2, 2], n[:10]
assert (n[10:] == 1).all() and len(n) == 146
frag, m, v = p["fragment"][:], p["mass"][:], p["velocity"][:]
assert list(np.bincount(frag)) == list(n)
E = np.bincount(frag, 0.5 * m * (v ** 2).sum(1))
got = c["energy_translational"][:] + c["energy_rotational"][:] + c["energy_librational"][:]
assert np.all(np.abs(got - E) <= 1e-12 * E), np.abs(got - E).max()
assert (c["energy_rotational"][10:] == 0).all()
PY
  assert_success
}

@test "fof: a linking length just below the lattice spacing links nothing, just above links each body" {
  make_bodies in.h5
  run fof in.h5 -o below.h5 --set fof.linking_length=0.0099999 --quiet
  assert_success
  run $PY -c 'import h5py; print(h5py.File("below.h5")["fragments/n_particles"][:].max())'
  assert_output 1
  run --separate-stderr fof in.h5 -o at.h5 --set fof.linking_length=0.0099999
  assert_success
  assert_output --partial "638 fragments (638 single particles)"
  run --separate-stderr fof in.h5 -o above.h5 --set fof.linking_length=0.0100001
  assert_success
  assert_output --partial "2 fragments"
}

@test "fof: same bits with 1 and 2 threads" {
  make_bodies bodies.h5
  make_clustered bodies.h5 in.h5
  OMP_NUM_THREADS=1 fof in.h5 -o one.h5 --quiet
  OMP_NUM_THREADS=2 fof in.h5 -o two.h5 --quiet
  run h5diff one.h5 two.h5 /fragments
  assert_success
  run h5diff one.h5 two.h5 /particles
  assert_success
}

@test "fof: its output is valid input again (the catalogue is rebuilt)" {
  make_bodies in.h5
  fof in.h5 -o a.h5 --quiet
  run --separate-stderr fof a.h5 -o b.h5 --set fof.linking_length=0.005
  assert_success
  assert_output --partial "638 fragments"
}

@test "fof: a zero linking length" {
  make_bodies in.h5
  run --separate-stderr fof in.h5 -o out.h5 --set fof.linking_length=0
  assert_clean_failure 1 fof out.h5 "fof.linking_length"
  printf '[fof]\nlinking_length = 0.0\n' > zero.toml
  run --separate-stderr fof in.h5 -o out.h5 --config zero.toml
  assert_clean_failure 1 fof out.h5 "zero.toml"
}

@test "fof: a negative linking length" {
  make_bodies in.h5
  run --separate-stderr fof in.h5 -o out.h5 --set fof.linking_length=-0.01
  assert_clean_failure 1 fof out.h5 "must be in (0.0, inf)"
}

@test "fof: an existing output needs --force" {
  make_bodies in.h5
  echo keep > out.h5
  run --separate-stderr fof in.h5 -o out.h5
  [ "$status" -eq 1 ]
  [[ "$stderr" == "fof: error: output exists"* ]]
  [ "$(cat out.h5)" = keep ]
  run fof in.h5 -o out.h5 --force --quiet
  assert_success
  h5ls out.h5/fragments | grep -q energy_rotational
}

@test "fof: a missing input file" {
  run --separate-stderr fof nothing.h5 -o out.h5
  assert_clean_failure 1 fof out.h5 "no such file (nothing.h5)"
}

check_bad() {
  run --separate-stderr fof "$DATA/$1" -o out.h5
  assert_clean_failure 1 fof out.h5 "$2"
  [[ "$stderr" == *"($DATA/$1)" ]] || fail "the message does not name the file: $stderr"
}

@test "fof: not an HDF5 file" { check_bad not_hdf5.h5 "not an HDF5 file"; }
@test "fof: a wrong format name" { check_bad wrong_format.h5 "not a dustsph particle file"; }
@test "fof: a wrong format version" { check_bad wrong_version.h5 "unsupported format version 2"; }
@test "fof: a missing dataset" { check_bad missing_mass.h5 "missing dataset /particles/mass"; }
@test "fof: a NaN position" { check_bad nan_position.h5 "non-finite value"; }
@test "fof: zero particles" { check_bad zero_particles.h5 "the file holds no particles (N = 0)"; }
@test "fof: a negative mass" { check_bad negative_mass.h5 "non-positive value"; }
