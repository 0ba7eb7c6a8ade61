"""The shared helpers of the reports: tables, CSV files, the paper's
values, the physics helpers, the editor and the later stages."""
import math
import os

import numpy as np
import pytest
from scipy.stats import spearmanr

import dustsph
from conftest import BIN, DATA
from dustsph import paper, tables
from dustsph.edit import edit
from dustsph.stages import populations


def test_number_formats():
    assert tables.short(0.123456) == "0.123" and tables.short(12345.6) == "12346" and tables.short(math.nan) == "–"
    assert tables.signed(0.5) == "+0.5" and tables.signed(-2e-5) == "-2e-05" and tables.signed(None) == "–"
    assert tables.fmt(3) == "3" and tables.fmt(2000.0) == "2000" and tables.fmt(0.1234567) == "0.123457"
    assert tables.fmt(math.nan) == "nan"


def test_markdown_table():
    assert tables.markdown_table(["a", "b"], [[1, "x"], [2.5, "y"]]) == [
        "| a | b |", "|---|---|", "| 1 | x |", "| 2.5 | y |"]


def test_csv_round_trip_is_atomic(tmp_path):
    path = str(tmp_path / "t.csv")
    tables.write_csv(path, [{"v0": "10", "m1": "0.5"}, {"v0": "12.5", "m1": "0.25"}])
    assert open(path, newline="").read() == "v0,m1\r\n10,0.5\r\n12.5,0.25\r\n"
    assert not os.path.exists(path + ".part")
    assert tables.read_csv(path) == [{"v0": "10", "m1": "0.5"}, {"v0": "12.5", "m1": "0.25"}]
    tables.write_csv(path, [[1, 2]], header=["a", "b"], lineterminator="\n")
    assert open(path).read() == "a,b\n1,2\n"


def test_paper_values():
    rows = paper.paper_values()
    assert len(rows) == 12
    assert sorted({k[1] for k in rows}) == [10.0, 12.5]
    assert sorted({k[0] for k in rows}) == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]
    # the paper's homogeneous bodies: m1/m_tot 1.00 at 10 m/s and 0.54 at 12.5 m/s (Table 2)
    m_tot = paper.M_TARGET + paper.M_PROJECTILE
    for v0, (ratio, n_pw) in paper.HOMOGENEOUS.items():
        row = rows[(0.0, float(v0))]
        assert row["m1"] / m_tot == pytest.approx(ratio, abs=0.01)
        assert row["N_pw"] == n_pw
    assert paper.RESOLUTIONS["full"] == (2.6e-3, 9.75e-3)
    for name, (dx, h) in paper.RESOLUTIONS.items():
        assert h / dx == pytest.approx(5.0 if name.endswith("-h5dx") else 3.75), name
    assert paper.RESOLUTIONS["quarter-h5dx"][1] == paper.RESOLUTIONS["quarter"][1]


def test_spearman_and_energies():
    rng = np.random.default_rng(3)
    x, y = rng.normal(size=40), rng.normal(size=40)
    y[::5] = y[0]  # ties
    assert dustsph.spearman(x, y) == pytest.approx(spearmanr(x, y)[0], rel=1e-12)
    assert dustsph.spearman([1, 2], [3, 3]) == 0.0 and math.isnan(dustsph.spearman([1], [2]))
    m, v = rng.uniform(1, 2, 50), rng.normal(size=(50, 3))
    e_com, e_kin = dustsph.bulk_energy(m, v)
    assert e_com + dustsph.kinetic_energy_com(m, v) == pytest.approx(e_kin, rel=1e-12)
    log = {"kinetic_energy": np.array([e_kin]), "momentum": (m[:, None] * v).sum(0)[None, :]}
    assert dustsph.log_kinetic_com(log, m.sum())[0] == pytest.approx(dustsph.kinetic_energy_com(m, v), rel=1e-9)


def test_edit_changes_only_what_it_is_told(tmp_path):
    path = str(tmp_path / "e.h5")
    with edit(path, copy_from=os.path.join(DATA, "tiny.h5")) as f:
        f.set_value("particles/mass", 3, -1.0)
        v = f.get("particles/velocity")
        v[:, 0] = 7.0
        f.put("particles/velocity", v)
    before, after = dustsph.read_particles(os.path.join(DATA, "tiny.h5")), dustsph.read_particles(path)
    assert after["mass"][3] == -1.0 and np.all(after["velocity"][:, 0] == 7.0)
    assert np.array_equal(np.delete(after["mass"], 3), np.delete(before["mass"], 3))
    assert after.units == before.units and after.parameters == before.parameters
    # the tools refuse the edited file: the edit is real
    import subprocess
    r = subprocess.run([os.path.join(BIN, "fof"), path, "-o", str(tmp_path / "f.h5")], capture_output=True, text=True)
    assert r.returncode == 1 and "mass" in r.stderr


def test_populations_of_a_snapshot(run_dir, tmp_path):
    a = populations(BIN, str(run_dir / "collide.h5"), str(tmp_path))
    pop = dustsph.read_fourpop(str(run_dir / "fourpop.h5"))
    assert a["m1"] == pop["m1"] and a["N_sr"] == pop["N_sr"]
    p = dustsph.read_particles(str(run_dir / "collide.h5"))
    assert a["m_tot"] == pytest.approx(p["mass"].sum())
    assert a["time"] == pytest.approx(0.002)
    assert 0 <= a["f_compact"] <= 1 and a["phi_max"] == pytest.approx(dustsph.filling_factor(p).max())
