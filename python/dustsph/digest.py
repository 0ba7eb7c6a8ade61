"""The run digest of a sweep run (docs/file-format.md, "The run digest of a
sweep"): what the tables and figures of pipelines/paper.mk need from one
run folder, a few tens of kB committed in place of its particle files.

write_digest(run_dir, out) makes it; dustsph.read_digest reads it.

The digest is the run's fourpop.h5 (its attributes, /populations,
/power_law, /parameters and /provenance, unchanged) with, added:

  /fragments   the fof catalogue of the final state
  /run         collide's /run attributes, the final time and step
  /census      collide's fragment census against time (empty if none)
  /energy      from collide's step log: time and the kinetic energy in the
               centre-of-mass frame, E_kin - |P|^2 / (2 M) (J), and
               collide's energy ledger where its log has one
  /initial     the collide input: phi histogram and the central lattice
               plane of the target (the paper's Fig. 2)
  /final       the final state: phi histogram of the particle mass and
               the view along the impact direction (the paper's Fig. 3)
"""
import os
import re

import h5py
import numpy as np

from . import files

FORMAT, FORMAT_VERSION = "dustsph-run-digest", 3
LEDGER = ("kinetic_energy", "elastic_energy", "work_viscosity", "work_plastic_compaction", "work_plastic_tension",
          "work_plastic_shear", "work_shear_modulus", "work_artificial_stress", "energy_residual", "energy_error",
          "energy_discretisation", "energy_error_integration")
PHI_EDGES = np.linspace(0.0, 1.0, 2001)  # bins of 5e-4
VIEW_PIXELS = 320


def rho_s_of(toml, path):
    m = re.search(r"\[material\][^\[]*?^rho_s\s*=\s*([-+0-9.eE]+)", toml, re.M | re.S)
    if not m:
        raise SystemExit("run-digest: error: no material.rho_s in the /parameters of %s" % path)
    return float(m.group(1))


def read_particles(path, keys):
    p = files.read_particles(path, tuple(keys) + ("density",))
    out = {k: p[k] for k in keys}
    out["phi"] = p["density"] / rho_s_of(p.parameters, path)
    return out


def impact_axis(p):
    """Unit vector of the projectile's (body 1) mean velocity; x if at rest."""
    sel = p["body"] == 1
    v = p["velocity"][sel].mean(axis=0) if sel.any() else np.array([1.0, 0, 0])
    n = np.linalg.norm(v)
    return v / n if n > 0 else np.array([1.0, 0, 0])


def perp_basis(e):
    a = np.array([0, 0, 1.0]) if abs(e[2]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(e, a)
    u /= np.linalg.norm(u)
    return u, np.cross(e, u)


def write(g, name, data, unit):
    d = g.create_dataset(name, data=data, compression="gzip", compression_opts=6, shuffle=True)
    d.attrs["unit"] = unit


def initial_group(out, inp):
    p = read_particles(inp, ("position", "velocity", "density", "body"))
    g = out.create_group("initial")
    g.attrs["source"] = os.path.basename(inp)
    write(g, "phi_edges", PHI_EDGES, "1")
    write(g, "phi_counts", np.histogram(p["phi"], bins=PHI_EDGES)[0].astype(np.int64), "1")
    e = impact_axis(p)
    u, w = perp_basis(e)
    t = p["body"] == 0
    x = p["position"][t]
    c = x.mean(axis=0)
    dx = float(np.median(np.diff(np.unique(np.round(x[:, 0], 9)))))
    sel = np.abs((x - c) @ w) < 0.5 * dx + 1e-12
    s = g.create_group("slice")
    s.attrs["dx"] = dx
    write(s, "along", ((x[sel] - c) @ e).astype(np.float32), "m")
    write(s, "across", ((x[sel] - c) @ u).astype(np.float32), "m")
    write(s, "phi", p["phi"][t][sel].astype(np.float32), "1")
    return e


def view_raster(x, depth_axis, u, w, frag, spacing):
    """Fragment of the particle nearest the viewer per pixel; each particle
    covers a disc of radius 0.75 lattice spacings (a square lattice seen
    face-on leaves no hole: its widest gap is dx / sqrt(2) from a particle)."""
    c = x.mean(axis=0)
    a, b = (x - c) @ u, (x - c) @ w
    lim = max(0.05, 1.15 * float(np.percentile(np.hypot(a, b), 99.5)))
    n = VIEW_PIXELS
    pix = 2 * lim / n
    depth = (x - c) @ depth_axis
    r = max(0, int(np.ceil(0.75 * spacing / pix)))
    i0 = np.floor((a + lim) / pix).astype(np.int64)
    j0 = np.floor((b + lim) / pix).astype(np.int64)
    zbuf = np.full(n * n, -np.inf)
    offs = [(di, dj) for di in range(-r, r + 1) for dj in range(-r, r + 1) if di * di + dj * dj <= r * r + r]
    for di, dj in offs:
        i, j = i0 + di, j0 + dj
        ok = (i >= 0) & (i < n) & (j >= 0) & (j < n)
        np.maximum.at(zbuf, (j[ok] * n + i[ok]), depth[ok])
    img = np.full(n * n, -1, dtype=np.int64)
    for di, dj in offs:
        i, j = i0 + di, j0 + dj
        ok = (i >= 0) & (i < n) & (j >= 0) & (j < n)
        k = j[ok] * n + i[ok]
        top = depth[ok] >= zbuf[k]
        img[k[top]] = frag[ok][top]
    return img.reshape(n, n), lim


def final_group(out, fof, e):
    p = read_particles(fof, ("position", "density", "mass", "fragment"))
    with h5py.File(fof, "r") as f:
        spacing = float(f.attrs["lattice_spacing"])
        out.copy(f["fragments"], "fragments")
    g = out.create_group("final")
    write(g, "phi_edges", PHI_EDGES, "1")
    write(g, "phi_mass", np.histogram(p["phi"], bins=PHI_EDGES, weights=p["mass"])[0], "kg")
    u, w = perp_basis(e)
    img, lim = view_raster(p["position"], e, u, w, p["fragment"], spacing)
    v = g.create_group("view")
    v.attrs["extent"] = lim
    v.attrs["axes"] = "rows: the second axis across the impact direction, columns: the first; -1: empty"
    write(v, "fragment", img.astype(np.int32), "1")
    write(v, "fragment_n_particles", np.bincount(p["fragment"]).astype(np.int64), "1")


def run_group(out, collide):
    with h5py.File(collide, "r") as f:
        g = out.create_group("run")
        for k, val in f["run"].attrs.items():
            g.attrs[k] = val
        g.attrs["time"] = f.attrs["time"]
        g.attrs["step"] = f.attrs["step"]
        if "census" in f:
            out.copy(f["census"], "census")
        else:
            out.create_group("census")
        energy_group(out, f)


def energy_group(out, f):
    """Kinetic energy in the centre-of-mass frame against time, from the step
    log of collide's output f: E_kin - |P|^2 / (2 M), the bulk motion taken
    out (it is conserved; Koenig's theorem splits E_kin into the two), so
    what is left is the motion that can still compact, heat or break the
    bodies. dustsph.kinetic_energy_com is the same difference."""
    g = out.create_group("energy")
    log = f["log"]
    total_mass = float(f["particles/mass"][()].sum())
    momentum = log["momentum"][()]
    write(g, "time", log["time"][()], "s")
    write(g, "kinetic_com", log["kinetic_energy"][()] - (momentum**2).sum(axis=1) / (2 * total_mass), "J")
    for k in LEDGER:  # collide's energy ledger, where the run has one
        if k in log:
            write(g, k, log[k][()], log[k].attrs["units"])


def write_digest(run_dir, out_path):
    """The digest of run folder run_dir (fourpop.h5, fof.h5, collide.h5 and
    clumps.h5 or grid.h5) written to out_path (atomically)."""
    d = run_dir
    paths = {k: os.path.join(d, k + ".h5") for k in ("fourpop", "fof", "collide")}
    inp = os.path.join(d, "clumps.h5")
    if not os.path.exists(inp):
        inp = os.path.join(d, "grid.h5")
    for path in list(paths.values()) + [inp]:
        if not os.path.exists(path):
            raise SystemExit("run-digest: error: %s is missing (the run is not complete)" % path)
    if os.path.abspath(out_path) in {os.path.abspath(x) for x in list(paths.values()) + [inp]}:
        raise SystemExit("run-digest: error: the output would overwrite an input")
    tmp = out_path + ".part"
    with h5py.File(paths["fourpop"], "r") as src, h5py.File(tmp, "w") as out:
        for k, val in src.attrs.items():
            out.attrs[k] = val
        for k in src:
            src.copy(src[k], out, k)
        out.attrs["format"] = FORMAT
        out.attrs["format_version"] = FORMAT_VERSION
        out.attrs["run"] = os.path.basename(os.path.normpath(d))
        e = initial_group(out, inp)
        final_group(out, paths["fof"], e)
        run_group(out, paths["collide"])
    os.replace(tmp, out_path)
    return out_path
