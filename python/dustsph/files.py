"""Readers of dustsph's HDF5 files: numpy arrays with their units.

Every reader returns a `Data`: a dict of the group's datasets (numpy arrays)
and, for the files whose numbers are attributes (fourpop, the run digest),
of those numbers too, with

  .units   dataset name -> its unit (the `units` attribute of
           docs/file-format.md; the run digest's `unit`)
  .attrs   the group's own attributes (strings decoded, numpy scalars as
           Python numbers)

Sub-groups are `Data` of their own under their name. The layouts are those
of docs/file-format.md (particle file, run digest) and docs/fof-fourpop.md
(fragment catalogue, four-population file).
"""
import re
import tomllib

import h5py
import numpy as np

PARTICLE_FORMAT = "dustsph-particles"
DIGEST_FORMAT = "dustsph-run-digest"


class Data(dict):
    """Named arrays of one HDF5 group, with .units and .attrs."""

    def __init__(self, items=(), units=None, attrs=None, path=""):
        super().__init__(items)
        self.units = dict(units or {})
        self.attrs = dict(attrs or {})
        self.path = path

    def unit(self, name):
        """The unit of dataset `name` ("" when it has none)."""
        return self.units.get(name, "")

    def group(self, path):
        """A sub-group by its path ("initial/slice")."""
        node = self
        for part in path.strip("/").split("/"):
            node = node[part]
        return node

    def flat(self):
        """The datasets and the attributes in one dict (sub-groups left out)."""
        out = {k: v for k, v in self.items() if not isinstance(v, Data)}
        out.update(self.attrs)
        return out


def value(x):
    """An attribute as Python sees it: bytes decoded, numpy scalars as numbers."""
    if isinstance(x, bytes):
        return x.decode()
    if isinstance(x, np.generic):
        return x.item()
    return x


def _attrs(obj):
    return {k: value(v) for k, v in obj.attrs.items()}


def _group(g, path, recursive=True):
    out = Data(attrs=_attrs(g), path=path)
    for name, obj in g.items():
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]
            u = obj.attrs.get("units", obj.attrs.get("unit"))
            if u is not None:
                out.units[name] = value(u)
        elif recursive:
            out[name] = _group(obj, path)
    return out


def read_group(path, group="/", recursive=True):
    """Every dataset and attribute of one group of any dustsph HDF5 file."""
    with h5py.File(path, "r") as f:
        if group not in f:
            raise KeyError("%s has no group %s" % (path, group))
        return _group(f[group], path, recursive)


def read_attrs(path, group="/"):
    """The attributes of one group (the root by default) as a dict."""
    with h5py.File(path, "r") as f:
        return _attrs(f[group])


def has(path, name):
    """Whether the file has the group or dataset `name`."""
    with h5py.File(path, "r") as f:
        return name in f


def _provenance(f):
    if "provenance" not in f:
        return []
    return [dict(_attrs(f["provenance"][k]), record=k) for k in sorted(f["provenance"])]


def _parameters(f):
    if "parameters" not in f:
        return ""
    return value(f["parameters"].attrs.get("toml", ""))


def read_provenance(path):
    """The /provenance records of any dustsph file: one dict a stage (tool,
    version, command_line, seed, threads, start_time, end_time, and record,
    its group name), in history order."""
    with h5py.File(path, "r") as f:
        return _provenance(f)


def read_parameters(path):
    """The effective scene (TOML text) in the /parameters of any dustsph file."""
    with h5py.File(path, "r") as f:
        return _parameters(f)


def read_particles(path, keys=None):
    """The particle file (any stage's): the /particles datasets (all, or
    `keys`) as arrays, .units, .attrs (root: time, step, smoothing_length,
    lattice_spacing, ...), .parameters (the scene's TOML text) and
    .provenance (one dict a stage, in history order)."""
    with h5py.File(path, "r") as f:
        fmt = value(f.attrs.get("format", ""))
        if fmt != PARTICLE_FORMAT:
            raise ValueError("%s is not a particle file (format %r)" % (path, fmt))
        p = f["particles"]
        names = list(p) if keys is None else list(keys)
        out = Data(attrs=_attrs(f), path=path)
        for k in names:
            out[k] = p[k][()]
            out.units[k] = value(p[k].attrs.get("units", ""))
        out.parameters = _parameters(f)
        out.provenance = _provenance(f)
        out.groups = {k: _attrs(f[k]) for k in f if isinstance(f[k], h5py.Group) and k not in ("particles",)}
    return out


def read_fragments(path):
    """The fragment catalogue of fof's output (or of a run digest): the
    /fragments datasets (mass, n_particles, centre_of_mass, velocity,
    mean_filling_factor, energy_*), .attrs (n_fragments, linking_length,
    rho_s, ...), .units."""
    return read_group(path, "fragments")


def read_fourpop(path):
    """fourpop's file (or a run digest): its root attributes (m1, E1, ...,
    kappa, mu, outcome, ...) as items, .attrs the same, /populations and
    /power_law as sub-Data, .parameters and .provenance."""
    with h5py.File(path, "r") as f:
        out = Data(_attrs(f), attrs=_attrs(f), path=path)
        for g in ("populations", "power_law"):
            if g in f:
                out[g] = _group(f[g], path)
        out.parameters = _parameters(f)
        out.provenance = _provenance(f)
    return out


def read_log(path):
    """collide's step log (/log) of its output: time, step, dt, energies,
    momentum, the energy ledger, ... as arrays with .units."""
    return read_group(path, "log")


def read_run(path):
    """collide's /run attributes of its output (wall_seconds, stop_reason,
    settled_since, ...) with the file's time and step."""
    with h5py.File(path, "r") as f:
        out = _attrs(f["run"]) if "run" in f else {}
        out["time"] = value(f.attrs["time"])
        out["step"] = value(f.attrs["step"])
    return out


def read_digest(path):
    """A run digest (docs/file-format.md, "The run digest of a sweep"): the
    fourpop numbers as items, and as sub-Data the groups populations,
    power_law, fragments, run (attributes), census, energy, initial (with
    slice) and final (with view); .parameters, .provenance, .attrs (root)
    and .name, the run's name (the root attribute `run`, which the group
    /run hides among the items)."""
    with h5py.File(path, "r") as f:
        fmt = value(f.attrs.get("format", ""))
        if fmt != DIGEST_FORMAT:
            raise ValueError("%s is not a run digest (format %r)" % (path, fmt))
        out = Data(_attrs(f), attrs=_attrs(f), path=path)
        for name, obj in f.items():
            if isinstance(obj, h5py.Group) and name not in ("parameters", "provenance"):
                out[name] = _group(obj, path)
        out.name = out.attrs.get("run", "")
        out.parameters = _parameters(f)
        out.provenance = _provenance(f)
    return out


# --- the scene stored in a file ----------------------------------------------

def scene(parameters):
    """The scene TOML text of a file's /parameters as a nested dict."""
    return tomllib.loads(parameters)


def scene_value(parameters, key, default=None):
    """One key ("material.rho_s") of the scene TOML text; `default` when absent."""
    node = scene(parameters)
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def rho_s(parameters):
    """material.rho_s of the scene (docs/model.md Sect. 1; 2000 kg/m^3 by default)."""
    return float(scene_value(parameters, "material.rho_s", 2000.0))


def filling_factor(particles):
    """phi = rho / rho_s of a read_particles() result."""
    return particles["density"] / rho_s(particles.parameters)


def collide_version(provenance):
    """The version (git describe) of the collide record of a provenance list; "?" if none."""
    return next((str(r.get("version", "?")) for r in provenance if r["record"].endswith("collide")), "?")


def run_name_values(name):
    """(phi_sigma, v0, seed) of a sweep run's name sigma<S>_v<V>_seed<N>."""
    m = re.search(r"sigma([^_]+)_v([^_]+)_seed(\d+)$", name)
    if not m:
        raise ValueError("%r is not a run name sigma<S>_v<V>_seed<N>" % name)
    return float(m.group(1)), float(m.group(2)), int(m.group(3))
