"""The readers of python/dustsph/files.py against files of data_small/ and
files the tools write, each checked against h5py reading the same file
directly and against docs/file-format.md and docs/fof-fourpop.md."""
import glob
import os

import h5py
import numpy as np
import pytest

import dustsph
from conftest import DATA, ROOT, tool

UNITS = {"id": "1", "body": "1", "position": "m", "velocity": "m/s", "mass": "kg", "density": "kg/m^3",
         "reference_filling_factor": "1", "deviatoric_stress": "Pa", "clump": "1"}


def test_particles_of_tiny_match_h5py_and_the_documented_units():
    path = os.path.join(DATA, "tiny.h5")
    p = dustsph.read_particles(path)
    assert set(p) == set(UNITS)
    assert p.units == UNITS
    with h5py.File(path, "r") as f:
        for k in UNITS:
            np.testing.assert_array_equal(p[k], f["particles"][k][()])
        assert p.attrs["time"] == f.attrs["time"]
    assert p.attrs["format"] == "dustsph-particles" and p.attrs["format_version"] == 1
    assert p.attrs["n_particles"] == len(p["id"]) == 52
    assert (p["body"] == 0).sum() == 33 and (p["body"] == 1).sum() == 19
    assert p["position"].shape == (52, 3) and p["deviatoric_stress"].shape == (52, 6)
    assert isinstance(p.attrs["lattice_spacing"], float) and p.attrs["lattice_spacing"] == pytest.approx(5.2e-3)


def test_particles_keys_scene_and_provenance():
    path = os.path.join(DATA, "tiny.h5")
    p = dustsph.read_particles(path, ("mass", "density"))
    assert set(p) == {"mass", "density"}
    assert dustsph.scene_value(p.parameters, "lattice.spacing") == pytest.approx(p.attrs["lattice_spacing"])
    assert dustsph.scene_value(p.parameters, "no.such_key", "absent") == "absent"
    assert dustsph.rho_s(p.parameters) == 2000.0
    # mkgrid's phi0 is the filling factor it built
    np.testing.assert_allclose(dustsph.filling_factor(p), dustsph.read_particles(path)["reference_filling_factor"])
    assert [r["tool"] for r in p.provenance] == ["mkgrid"]
    assert p.provenance[0]["record"] == "000_mkgrid"
    assert dustsph.read_provenance(path) == p.provenance
    assert dustsph.read_parameters(path) == p.parameters


@pytest.mark.parametrize("name, error", [("wrong_format.h5", ValueError), ("not_hdf5.h5", OSError),
                                         ("missing_mass.h5", KeyError)])
def test_particles_refuses_what_is_not_a_particle_file(name, error):
    with pytest.raises(error):
        dustsph.read_particles(os.path.join(DATA, name), ("position", "mass"))


def test_a_run_through_the_stages(run_dir):
    clumps = dustsph.read_particles(str(run_dir / "clumps.h5"))
    out = dustsph.read_particles(str(run_dir / "collide.h5"))
    fof = dustsph.read_particles(str(run_dir / "fof.h5"))
    assert [r["tool"] for r in fof.provenance] == ["mkgrid", "seedclumps", "collide", "fof"]
    assert clumps.groups["clumps"]["n_clumps"] > 0
    assert out.attrs["time"] == pytest.approx(0.002) and out.attrs["step"] > 0
    # the tools' version in the provenance is bin/collide --version's
    version = tool("collide", "--version").stdout.split()[-1]
    assert dustsph.collide_version(fof.provenance) == version
    assert fof.units["fragment"] == "1" and fof["fragment"].min() == 0

    log = dustsph.read_log(str(run_dir / "collide.h5"))
    assert log.unit("time") == "s" and log.unit("kinetic_energy") == "J"
    assert np.all(np.diff(log["time"]) > 0) and log["time"][-1] == pytest.approx(0.002)
    assert log["momentum"].shape == (len(log["time"]), 3)
    run = dustsph.read_run(str(run_dir / "collide.h5"))
    assert run["time"] == out.attrs["time"] and run["wall_seconds"] > 0 and isinstance(run["stop_reason"], str)

    frag = dustsph.read_fragments(str(run_dir / "fof.h5"))
    n = frag.attrs["n_fragments"]
    assert len(frag["mass"]) == n == fof["fragment"].max() + 1
    assert frag.unit("mass") == "kg" and frag.unit("velocity") == "m/s"
    np.testing.assert_allclose(frag["mass"].sum(), fof["mass"].sum(), rtol=1e-12)
    np.testing.assert_array_equal(frag["n_particles"], np.bincount(fof["fragment"]))

    pop = dustsph.read_fourpop(str(run_dir / "fourpop.h5"))
    with h5py.File(str(run_dir / "fourpop.h5"), "r") as f:
        assert pop["m1"] == f.attrs["m1"] and isinstance(pop["outcome"], str)
    np.testing.assert_allclose(pop["m1"] + pop["m2"] + pop["m_pw"] + pop["m_sr"], fof["mass"].sum(), rtol=1e-12)
    np.testing.assert_allclose(pop["populations"]["mass"], [pop["m1"], pop["m2"], pop["m_pw"], pop["m_sr"]])
    assert pop["populations"].unit("energy") == "J"


def test_committed_digests_read_with_their_groups():
    paths = sorted(glob.glob(os.path.join(ROOT, "docs", "paper", "runs", "*.h5")))
    assert len(paths) == 12
    for path in paths:
        d = dustsph.read_digest(path)
        sigma, v0, seed = dustsph.run_name_values(d.name)
        assert os.path.basename(path) == d.name + ".h5"
        assert d["phi_sigma"] == pytest.approx(sigma) and d["v0"] == pytest.approx(v0)
        m_tot = d["m_target"] + d["m_projectile"]
        assert d["m1"] + d["m2"] + d["m_pw"] + d["m_sr"] == pytest.approx(m_tot, rel=1e-9)
        assert d["fragments"]["mass"].sum() == pytest.approx(m_tot, rel=1e-9)
        assert d["energy"].unit("time") == "s" and d["energy"].unit("kinetic_com") == "J"
        assert np.all(np.diff(d["energy"]["time"]) > 0)
        assert d["run"].attrs["time"] == pytest.approx(d["energy"]["time"][-1])
        assert d["initial"]["phi_counts"].sum() == d["n_particles"]
        assert d.group("final/view")["fragment"].shape == (320, 320)
        assert "dx" in d.group("initial/slice").flat()
    with pytest.raises(ValueError):
        dustsph.read_digest(os.path.join(DATA, "tiny.h5"))


def test_run_name_values():
    assert dustsph.run_name_values("sigma0.03_v12.5_seed2") == (0.03, 12.5, 2)
    with pytest.raises(ValueError):
        dustsph.run_name_values("grid")

