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
import shutil
import subprocess
import sys

import h5py
import numpy as np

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


def broken(name, edit):
    """Copies tiny.h5 to `name` and lets `edit` change it through h5py."""
    path = os.path.join(OUT, name)
    shutil.copyfile(os.path.join(OUT, "tiny.h5"), path)
    with h5py.File(path, "r+") as f:
        edit(f)
    print("wrote", path)


def replace(f, name, data):
    """Replaces dataset `name` by `data`, keeping its attributes."""
    attrs = dict(f[name].attrs)
    del f[name]
    d = f.create_dataset(name, data=data)
    for k, v in attrs.items():
        d.attrs[k] = v


def with_value(f, name, index, value):
    data = f[name][...]
    data.flat[index] = value
    replace(f, name, data)


def zero_particles(f):
    for name in list(f["particles"]):
        d = f["particles"][name]
        replace(f, "particles/" + name, np.zeros((0,) + d.shape[1:], dtype=d.dtype))
    f.attrs["n_particles"] = np.int64(0)


def main():
    if not os.path.exists("bin/mkgrid"):
        sys.exit("make-test-data: run `make` first (bin/mkgrid is missing)")
    os.makedirs(OUT, exist_ok=True)
    make_tiny(os.path.join(OUT, "tiny.h5"))
    print("wrote", os.path.join(OUT, "tiny.h5"))

    with open(os.path.join(OUT, "not_hdf5.h5"), "w") as f:
        f.write("this is a text file, not HDF5\n")
    print("wrote", os.path.join(OUT, "not_hdf5.h5"))

    broken("wrong_format.h5", lambda f: f.attrs.__setitem__("format", "other-particles"))
    broken("wrong_version.h5", lambda f: f.attrs.__setitem__("format_version", np.int64(2)))
    broken("missing_mass.h5", lambda f: f.__delitem__("particles/mass"))
    broken("wrong_shape.h5", lambda f: replace(f, "particles/velocity", f["particles/velocity"][:, :2]))
    broken("nan_position.h5", lambda f: with_value(f, "particles/position", 7, np.nan))
    broken("inf_velocity.h5", lambda f: with_value(f, "particles/velocity", 4, np.inf))
    broken("zero_particles.h5", zero_particles)
    broken("negative_mass.h5", lambda f: with_value(f, "particles/mass", 3, -1.0e-4))
    broken("zero_density.h5", lambda f: with_value(f, "particles/density", 0, 0.0))
    broken("duplicate_ids.h5", lambda f: with_value(f, "particles/id", 5, 0))


if __name__ == "__main__":
    main()
