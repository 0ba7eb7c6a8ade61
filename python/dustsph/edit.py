"""Changing a particle file in place: the broken test inputs of data_small/,
the extreme states of the stability cases, initial velocity fields. The
attributes, /parameters and /provenance stay as they are (an edit is not
recorded), so an edited file is for tests and set-ups, not for results."""
import contextlib
import shutil

import h5py
import numpy as np


class Editor:
    """One open particle file; names are paths in it ("particles/mass")."""

    def __init__(self, f):
        self._f = f

    def get(self, name):
        """A dataset's values."""
        return self._f[name][()]

    def put(self, name, data):
        """Overwrite a dataset's values (same shape and type)."""
        self._f[name][...] = data

    def replace(self, name, data):
        """Replace a dataset by `data` (any shape or type), keeping its attributes."""
        attrs = dict(self._f[name].attrs)
        del self._f[name]
        d = self._f.create_dataset(name, data=data)
        for k, v in attrs.items():
            d.attrs[k] = v

    def set_value(self, name, index, value):
        """One element (flat index) of a dataset."""
        data = self.get(name)
        data.flat[index] = value
        self.replace(name, data)

    def delete(self, name):
        del self._f[name]

    def set_attr(self, name, value, group="/"):
        self._f[group].attrs[name] = value

    def names(self, group):
        return list(self._f[group])

    def empty_particles(self):
        """Every /particles dataset with no row, n_particles 0."""
        for name in self.names("particles"):
            d = self._f["particles"][name]
            self.replace("particles/" + name, np.zeros((0,) + d.shape[1:], dtype=d.dtype))
        self._f.attrs["n_particles"] = np.int64(0)


@contextlib.contextmanager
def edit(path, copy_from=None):
    """Open `path` for editing (copied from `copy_from` first if given); yields an Editor."""
    if copy_from is not None:
        shutil.copyfile(copy_from, path)
    with h5py.File(path, "r+") as f:
        yield Editor(f)
