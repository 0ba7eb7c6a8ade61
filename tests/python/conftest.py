"""Shared fixtures of the dustsph package's tests: the repository's paths and
one tiny run of the pipeline made with the tools in bin/ (make builds them
before make test runs these tests)."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))

BIN = os.path.join(ROOT, "bin")
DATA = os.path.join(ROOT, "data_small")
SCENES = os.path.join(ROOT, "pipelines", "scenes")
# The tiny bodies of data_small/tiny.h5 (tests/make-test-data.py): 33 + 19 particles.
TINY = ["lattice.spacing=5.2e-3", "target.radius=0.0104", "projectile.radius=0.0078",
        "sph.smoothing_length=0.0195", "clumps.radius=0.0078"]


def tool(name, *args, **kw):
    path = os.path.join(BIN, name)
    if not os.path.exists(path):
        pytest.fail("%s is missing: build the tools with make first" % path)
    return subprocess.run([path, "--quiet", "--force"] + list(args), check=True, capture_output=True, text=True, **kw)


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory):
    """A complete run folder of the paper sweep's layout (grid, clumps,
    collide, fof, fourpop), tiny and short: the small scene's physics on 52
    particles at 10 m/s, to 2 ms."""
    d = tmp_path_factory.mktemp("run")
    sets = sum((["--set", s] for s in TINY), [])
    tool("mkgrid", "--config", os.path.join(SCENES, "small.toml"), *sets, "-o", str(d / "grid.h5"))
    tool("seedclumps", str(d / "grid.h5"), "-o", str(d / "clumps.h5"), "--set", "clumps.sigma=0.03")
    tool("collide", str(d / "clumps.h5"), "-o", str(d / "collide.h5"), "--set", "run.t_end=0.002")
    tool("fof", str(d / "collide.h5"), "-o", str(d / "fof.h5"))
    tool("fourpop", str(d / "fof.h5"), "-o", str(d / "fourpop.h5"))
    return d
