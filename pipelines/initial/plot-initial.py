#!/usr/bin/python3
"""Figures of the initial conditions, after the paper's Fig. 1 and Fig. 2.

Reads the seedclumps outputs sigma_<s>.h5 in --runs and writes
  fig1_phi_distribution.png  the volume-weighted filling-factor distribution
                             n(phi) of target and projectile, binned and
                             cumulative, one curve per phi_sigma > 0
  fig2_target_slice.png      the target cut at z = 0, coloured by phi, one
                             panel per phi_sigma
into --out. Used by `make initial` (pipelines/Makefile).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import RHO_S  # noqa: E402  (matrix density [kg/m^3], docs/model.md Sect. 1)
from dustsph.plot import pyplot  # noqa: E402

plt = pyplot()


def load(path):
    p = dustsph.read_particles(path, ("position", "body", "mass", "density"))
    return {
        "pos": p["position"],
        "body": p["body"],
        "mass": p["mass"],
        "phi": p["density"] / RHO_S,
        "volume": p["mass"] / p["density"],
        "dx": float(p.attrs["lattice_spacing"]),
    }


def fig1(data, sigmas, path):
    """n(phi): the volume fraction per unit phi, binned and cumulative."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 7.0), sharex=True)
    edges = np.linspace(0.15, 0.55, 81)
    for s in sigmas:
        if s == 0:
            continue
        d = data[s]
        w = d["volume"] / d["volume"].sum()
        n, _ = np.histogram(d["phi"], bins=edges, weights=w, density=False)
        n /= np.diff(edges)
        top.step(edges[:-1], n, where="post", label=f"$\\phi_\\sigma$ = {s:.2f}")
        order = np.argsort(d["phi"])
        bottom.plot(d["phi"][order], np.cumsum(w[order]), label=f"$\\phi_\\sigma$ = {s:.2f}")
    top.set_ylabel("$n(\\phi)$ (volume fraction per unit $\\phi$)")
    top.set_title("Initial filling factors, target and projectile (volume-weighted)")
    top.legend(fontsize=8)
    bottom.set_xlabel("filling factor $\\phi$")
    bottom.set_ylabel("cumulative volume fraction")
    bottom.set_xlim(edges[0], edges[-1])
    bottom.set_ylim(0, 1.02)
    for ax in (top, bottom):
        ax.axvline(0.35, color="0.6", lw=0.6, ls=":")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def fig2(data, sigmas, path):
    """The target's z = 0 lattice layer as an image, coloured by phi on one scale."""
    cols = 3
    rows = (len(sigmas) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols + 1.2, 3.6 * rows), squeeze=False,
                             constrained_layout=True)
    vmin, vmax = 0.20, 0.50
    for n, (ax, s) in enumerate(zip(axes.flat, sigmas)):
        d = data[s]
        dx = d["dx"]
        cut = (d["body"] == 0) & (np.abs(d["pos"][:, 2]) < 0.5 * dx)
        # The target is centred on a lattice point: integer lattice indices.
        i = np.rint(d["pos"][cut, 0] / dx).astype(int)
        j = np.rint(d["pos"][cut, 1] / dx).astype(int)
        m = max(np.abs(i).max(), np.abs(j).max())
        img = np.full((2 * m + 1, 2 * m + 1), np.nan)
        img[j + m, i + m] = d["phi"][cut]
        extent = np.array([-m - 0.5, m + 0.5, -m - 0.5, m + 0.5]) * dx * 100  # cm
        im = ax.imshow(img, origin="lower", extent=extent, cmap="RdYlBu_r", vmin=vmin, vmax=vmax,
                       interpolation="nearest")
        ax.set_title(f"({'abcdef'[n] if n < 6 else n}) $\\phi_\\sigma$ = {s:.2f}")
        ax.set_xlabel("x [cm]")
        if n % cols == 0:
            ax.set_ylabel("y [cm]")
    for ax in list(axes.flat)[len(sigmas):]:
        ax.set_visible(False)
    fig.colorbar(im, ax=axes, shrink=0.8, label="filling factor $\\phi$")
    fig.suptitle("Target cut at z = 0 (one clump pattern, seed 1)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", required=True, help="folder with sigma_<s>.h5")
    ap.add_argument("--sigmas", nargs="+", required=True, help="phi_sigma values as in the file names")
    ap.add_argument("--out", required=True, help="folder for the PNG files")
    a = ap.parse_args()
    data = {float(s): load(os.path.join(a.runs, f"sigma_{s}.h5")) for s in a.sigmas}
    sigmas = sorted(data)
    os.makedirs(a.out, exist_ok=True)
    fig1(data, sigmas, os.path.join(a.out, "fig1_phi_distribution.png"))
    fig2(data, sigmas, os.path.join(a.out, "fig2_target_slice.png"))
    print("wrote", os.path.join(a.out, "fig1_phi_distribution.png"), os.path.join(a.out, "fig2_target_slice.png"))


if __name__ == "__main__":
    main()
