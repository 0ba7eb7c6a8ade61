#!/usr/bin/python3
"""Makes the small particle files the Bats tests read (data_small/).

Starts from a tiny two-body mkgrid file (52 particles) and writes one broken
copy per validation rule of the particle file (docs/file-format.md). Run from
the repository root after `make`:

    tests/make-test-data.py            # writes data_small/*.h5

The files are committed, so the tests do not need this script; rerun it
when the file format changes.
"""
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from dustsph.edit import edit  # noqa: E402

OUT = "data_small"

# Target of 2 dx and projectile of 1.5 dx on the small scene's 5.2 mm
# lattice: 33 + 19 particles, kilobytes a file.
TINY_SETTINGS = [
    "lattice.spacing=5.2e-3", "target.radius=0.0104", "projectile.radius=0.0078",
    "sph.smoothing_length=0.0195", "clumps.radius=0.0078",
]


def make_tiny(path):
    cmd = ["bin/mkgrid", "--quiet", "--force", "-o", path]
    for s in TINY_SETTINGS:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)


def broken(name, change):
    """Copies tiny.h5 to `name` and lets `change` edit it (a dustsph.edit.Editor)."""
    path = os.path.join(OUT, name)
    with edit(path, copy_from=os.path.join(OUT, "tiny.h5")) as f:
        change(f)
    print("wrote", path)


def main():
    if not os.path.exists("bin/mkgrid"):
        sys.exit("make-test-data: run `make` first (bin/mkgrid is missing)")
    os.makedirs(OUT, exist_ok=True)
    make_tiny(os.path.join(OUT, "tiny.h5"))
    print("wrote", os.path.join(OUT, "tiny.h5"))

    with open(os.path.join(OUT, "not_hdf5.h5"), "w") as f:
        f.write("this is a text file, not HDF5\n")
    print("wrote", os.path.join(OUT, "not_hdf5.h5"))

    broken("wrong_format.h5", lambda f: f.set_attr("format", "other-particles"))
    broken("wrong_version.h5", lambda f: f.set_attr("format_version", np.int64(2)))
    broken("missing_mass.h5", lambda f: f.delete("particles/mass"))
    broken("wrong_shape.h5", lambda f: f.replace("particles/velocity", f.get("particles/velocity")[:, :2]))
    broken("nan_position.h5", lambda f: f.set_value("particles/position", 7, np.nan))
    broken("inf_velocity.h5", lambda f: f.set_value("particles/velocity", 4, np.inf))
    broken("zero_particles.h5", lambda f: f.empty_particles())
    broken("negative_mass.h5", lambda f: f.set_value("particles/mass", 3, -1.0e-4))
    broken("zero_density.h5", lambda f: f.set_value("particles/density", 0, 0.0))
    broken("duplicate_ids.h5", lambda f: f.set_value("particles/id", 5, 0))


if __name__ == "__main__":
    main()
