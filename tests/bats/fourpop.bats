#!/usr/bin/env bats
# fourpop end to end: the file it writes, its Table 2 and 3 rows, the
# outcome class, no fit when the pw population is too small, bad input.
load common
load clean_failure
load fragments_input
bats_require_minimum_version 1.5.0

# fof output of the clustered set: fragments of 300, 100 (pw: 40, 20, 20,
# 10, 5, 3, 2, 2) and 136 singles, all 0.0007 kg particles.
make_fof_clustered() {
  make_bodies bodies.h5 --set clumps.sigma=0.03 --set projectile.velocity=12.5
  make_clustered bodies.h5 clustered.h5
  fof clustered.h5 -o in.h5 --quiet
}

@test "fourpop: the populations, the fit and the file layout" {
  make_fof_clustered
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_success
  run $PY - <<'PY'
import h5py, numpy as np
f = h5py.File("out.h5")
a = f.attrs
assert a["format"] == "dustsph-fourpop" and a["format_version"] == 1
m = 0.0007
for key, want in [("m1", 300 * m), ("m2", 100 * m), ("m_pw", 102 * m), ("m_sr", 136 * m),
                  ("m_target", 515 * m), ("m_projectile", 123 * m)]:
    assert abs(a[key] - want) < 1e-12, (key, a[key], want)
assert a["N_pw"] == 8 and a["N_sr"] == 136
assert abs(a["phi_sigma"] - 0.03) < 1e-15 and a["v0"] == 12.5
c, p = h5py.File("in.h5")["fragments"], h5py.File("in.h5")["particles"]
E = 0.5 * (p["mass"][:] * (p["velocity"][:] ** 2).sum(1)).sum()
assert abs(a["E_tot"] - E) < 1e-12 * E
assert abs(a["E1"] + a["E2"] + a["E_pw"] + a["E_sr"] - a["E_tot"]) < 1e-12 * E
assert a["fit_status"] == "ok" and a["fit_points"] == 6
assert np.isfinite([a["kappa"], a["kappa_err"], a["mu"], a["mu_err"]]).all()
assert a["outcome"] == "fragmentation", a["outcome"]
pw = f["power_law"]
# Eq. 11: one point per distinct pw mass, y = cumulative pw mass / m_pw.
assert np.allclose(pw["x"][:] * 102, [2, 3, 5, 10, 20, 40], rtol=1e-12)
assert np.allclose(pw["y"][:] * 102, [4, 7, 12, 22, 62, 102], rtol=1e-12)
assert np.allclose(pw["mass"][:], np.array([2, 3, 5, 10, 20, 40]) * m, rtol=1e-12)
fm = pw["fragment_mass"][:]
assert len(fm) == 8 and (np.diff(fm) >= 0).all() and abs(fm.sum() - a["m_pw"]) < 1e-12
y_fit = (pw["x"][:] / a["mu"]) ** a["kappa"]
assert np.allclose(pw["y_fit"][:], y_fit, rtol=1e-12)
# The least-squares optimum: chi^2 does not fall when kappa or mu move.
chi2 = lambda k, mu: (((pw["x"][:] / mu) ** k - pw["y"][:]) ** 2).sum()
assert abs(chi2(a["kappa"], a["mu"]) - a["fit_chi2"]) < 1e-12
for dk, dm in [(1e-4, 0), (-1e-4, 0), (0, 1e-4), (0, -1e-4)]:
    assert chi2(a["kappa"] + dk, a["mu"] + dm) > a["fit_chi2"]
for g in ("populations", "power_law"):
    for name, d in f[g].items():
        assert "units" in d.attrs, (g, name)
assert list(f["populations/count"][:]) == [1, 1, 8, 136]
assert [g.attrs["tool"] for g in f["provenance"].values()] == ["mkgrid", "fof", "fourpop"]
assert "clumps" in f["parameters"].attrs["toml"]
PY
  assert_success
}

@test "fourpop: Table 2 and Table 3 rows on stdout, one header each, tab-separated" {
  make_fof_clustered
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_success
  [ "$(grep -c '^#table2' <<<"$output")" -eq 1 ]
  [ "$(grep -c '^table2' <<<"$output")" -eq 1 ]
  header=$(grep '^#table2' <<<"$output")
  [ "$header" = "$(printf '#table2\tphi_sigma\tv0\tE_tot\tm1\tE1\tm2\tE2\tm_pw\tE_pw\tN_pw\tm_sr\tE_sr\tN_sr')" ]
  row=$(awk -F'\t' '$1 == "table2"' <<<"$output")
  [ "$(awk -F'\t' '{print NF}' <<<"$row")" -eq 14 ]
  [ "$(awk -F'\t' '{print $2, $3, $11, $14}' <<<"$row")" = "0.03 12.5 8 136" ]
  [ "$(awk -F'\t' '{print $5}' <<<"$row")" = "0.21" ]
  header3=$(grep '^#table3' <<<"$output")
  [ "$header3" = "$(printf '#table3\tphi_sigma\tv0\tkappa\tkappa_err\tmu\tmu_err')" ]
  row3=$(awk -F'\t' '$1 == "table3"' <<<"$output")
  [ "$(awk -F'\t' '{print NF}' <<<"$row3")" -eq 7 ]
  grep -q $'^outcome\tfragmentation\t' <<<"$output"
  kappa=$(awk -F'\t' '{print $4}' <<<"$row3")
  run $PY -c "import h5py; k = h5py.File('out.h5').attrs['kappa']; assert abs(k - $kappa) < 1e-5 * k, k"
  assert_success
}

@test "fourpop: two bodies, no pw population: no fit, said on stderr, NaN with the reason" {
  make_bodies bodies.h5
  fof bodies.h5 -o in.h5 --quiet
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_success
  [[ "$stderr" == *"fourpop: warning: power-law fit: no fit: 0 distinct power-law masses"* ]] || fail "$stderr"
  row3=$(awk -F'\t' '$1 == "table3"' <<<"$output")
  [ "$(awk -F'\t' '{print $4, $5, $6, $7}' <<<"$row3")" = "nan nan nan nan" ]
  grep -q $'^outcome\tbouncing\t' <<<"$output"
  run $PY - <<'PY'
import h5py, numpy as np
a = h5py.File("out.h5").attrs
assert np.isnan(a["kappa"]) and np.isnan(a["mu_err"])
assert a["fit_status"].startswith("no fit"), a["fit_status"]
assert a["N_pw"] == 0 and a["N_sr"] == 0 and a["m_pw"] == 0
assert abs(a["m1"] + a["m2"] - a["m_target"] - a["m_projectile"]) < 1e-12
assert a["E1"] == 0 and abs(a["E2"] - 0.5 * a["m_projectile"] * 100) < 1e-9
PY
  assert_success
}

@test "fourpop: one merged body is sticking" {
  # The two bodies linked into one by a long linking length.
  make_bodies bodies.h5
  fof bodies.h5 -o in.h5 --quiet --set fof.linking_length=1.0
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_success
  grep -q $'^outcome\tsticking\t' <<<"$output"
  row=$(awk -F'\t' '$1 == "table2"' <<<"$output")
  [ "$(awk -F'\t' '{print $7, $11, $14}' <<<"$row")" = "0 0 0" ]
}

@test "fourpop: all single particles: 1 and 2 are singles, the rest sub-resolution" {
  make_bodies bodies.h5
  fof bodies.h5 -o in.h5 --quiet --set fof.linking_length=0.001
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_success
  row=$(awk -F'\t' '$1 == "table2"' <<<"$output")
  [ "$(awk -F'\t' '{print $11, $14}' <<<"$row")" = "0 636" ]
  grep -q $'^outcome\tfragmentation\t' <<<"$output"
}

@test "fourpop: a particle file without /fragments" {
  make_bodies in.h5
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_clean_failure 1 fourpop out.h5 "missing group /fragments"
  [[ "$stderr" == *"(in.h5)" ]] || fail "the message does not name the file: $stderr"
}

@test "fourpop: a catalogue that does not match the particles" {
  make_bodies bodies.h5
  fof bodies.h5 -o in.h5 --quiet
  $PY -c "import h5py; f = h5py.File('in.h5', 'r+'); f['particles/fragment'][0] = 1"
  run --separate-stderr fourpop in.h5 -o out.h5
  assert_clean_failure 1 fourpop out.h5 "does not match /particles/fragment"
}

@test "fourpop: a missing input file" {
  run --separate-stderr fourpop nothing.h5 -o out.h5
  assert_clean_failure 1 fourpop out.h5 "no such file (nothing.h5)"
}

@test "fourpop: not an HDF5 file" {
  run --separate-stderr fourpop "$DATA/not_hdf5.h5" -o out.h5
  assert_clean_failure 1 fourpop out.h5 "not an HDF5 file"
}

@test "fourpop: its own output is not valid input" {
  make_fof_clustered
  fourpop in.h5 -o fp.h5 >/dev/null 2>&1
  run --separate-stderr fourpop fp.h5 -o out.h5
  assert_clean_failure 1 fourpop out.h5 "not a dustsph particle file"
}

@test "fourpop: an existing output needs --force" {
  make_bodies bodies.h5
  fof bodies.h5 -o in.h5 --quiet
  echo keep > out.h5
  run --separate-stderr fourpop in.h5 -o out.h5
  [ "$status" -eq 1 ]
  [[ "$stderr" == "fourpop: error: output exists"* ]]
  [ "$(cat out.h5)" = keep ]
  run --separate-stderr fourpop in.h5 -o out.h5 --force
  assert_success
  h5ls out.h5 | grep -q power_law
}
