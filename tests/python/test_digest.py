"""write_digest (python/dustsph/digest.py) on a run the tools made: the
digest holds its fourpop file unchanged and the condensed groups of
docs/file-format.md, "The run digest of a sweep"."""
import subprocess
import sys

import h5py
import numpy as np
import pytest

import dustsph
from conftest import ROOT
from dustsph.digest import FORMAT_VERSION, write_digest


@pytest.fixture(scope="module")
def digest(run_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("digest") / (run_dir.name + ".h5")
    write_digest(str(run_dir), str(out))
    return run_dir, out


def test_the_digest_holds_the_fourpop_file_and_the_run(digest):
    run_dir, out = digest
    d = dustsph.read_digest(str(out))
    pop = dustsph.read_fourpop(str(run_dir / "fourpop.h5"))
    assert d.attrs["format_version"] == FORMAT_VERSION and d.name == run_dir.name
    for k in ("m1", "m2", "m_pw", "m_sr", "E_tot", "N_pw", "N_sr", "outcome", "kappa"):
        assert d[k] == pop[k] or (np.isnan(d[k]) and np.isnan(pop[k]))
    np.testing.assert_array_equal(d["populations"]["mass"], pop["populations"]["mass"])
    assert d.parameters == pop.parameters and d.provenance == pop.provenance
    frag = dustsph.read_fragments(str(run_dir / "fof.h5"))
    np.testing.assert_array_equal(d["fragments"]["mass"], frag["mass"])
    run = dustsph.read_run(str(run_dir / "collide.h5"))
    assert d["run"].attrs == run


def test_the_digest_energy_and_histograms(digest):
    run_dir, out = digest
    d = dustsph.read_digest(str(out))
    log = dustsph.read_log(str(run_dir / "collide.h5"))
    clumps = dustsph.read_particles(str(run_dir / "clumps.h5"))
    m, v = clumps["mass"], clumps["velocity"]
    np.testing.assert_array_equal(d["energy"]["time"], log["time"])
    # at t = 0 the motion in the centre-of-mass frame is the bodies' approach
    assert d["energy"]["kinetic_com"][0] == pytest.approx(dustsph.kinetic_energy_com(m, v), rel=1e-9)
    for k in ("elastic_energy", "work_viscosity", "energy_error"):
        np.testing.assert_array_equal(d["energy"][k], log[k])
    assert d["initial"]["phi_counts"].sum() == len(m)
    final = dustsph.read_particles(str(run_dir / "fof.h5"))
    assert d["final"]["phi_mass"].sum() == pytest.approx(final["mass"].sum(), rel=1e-12)
    assert d["final"].unit("phi_mass") == "kg"
    view = d.group("final/view")
    assert view["fragment"].max() < len(view["fragment_n_particles"]) and view["fragment"].max() >= 0


def test_the_command_and_its_refusals(run_dir, tmp_path):
    script = ROOT + "/pipelines/paper/run-digest.py"
    out = tmp_path / "d.h5"
    r = subprocess.run([sys.executable, script, str(run_dir), str(out)], capture_output=True, text=True)
    assert r.returncode == 0 and "run-digest:" in r.stdout
    with h5py.File(out, "r") as f:
        assert f.attrs["format"] == "dustsph-run-digest"
    r = subprocess.run([sys.executable, script, str(tmp_path), str(tmp_path / "e.h5")], capture_output=True, text=True)
    assert r.returncode != 0 and "is missing (the run is not complete)" in r.stderr
    assert not (tmp_path / "e.h5").exists()
