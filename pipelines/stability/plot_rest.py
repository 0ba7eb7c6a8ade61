#!/usr/bin/python3
"""Kinetic energy against time for the body-at-rest runs (docs/stability.md).

plot_rest.py OUT.h5[+MORE.h5...]:LABEL [...] -o PNG [--radius R] [--c-l C]

Files joined with + are one run in pieces (a continuation from the
previous piece's output): their logs are drawn as one curve.

Time is in sound-crossing times 2R / c_L (R = 0.05 m, c_L = 17.8 m/s).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402

plt = dustsph.plot.pyplot()

ap = argparse.ArgumentParser()
ap.add_argument("runs", nargs="+")
ap.add_argument("-o", required=True)
ap.add_argument("--radius", type=float, default=0.05)
ap.add_argument("--c-l", type=float, default=17.8)
a = ap.parse_args()
crossing = 2 * a.radius / a.c_l
fig, ax = plt.subplots(figsize=(6.4, 3.8))
for spec in a.runs:
    paths, label = spec.split(":", 1)
    t, ke = [], []
    for path in paths.split("+"):
        log = dustsph.read_log(path)
        t.append(log["time"]), ke.append(log["kinetic_energy"])
    t, ke = np.concatenate(t), np.concatenate(ke)
    ax.semilogy(t / crossing, np.maximum(ke, 1e-40), lw=1, label=label)
ax.set_xlabel("time / sound-crossing time 2R/c_L (%.2f ms)" % (crossing * 1e3))
ax.set_ylabel("kinetic energy [J]")
ax.set_title("clumpy dust sphere at rest (R = %.2g m, phi_sigma = 0.05)" % a.radius, fontsize=10)
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(a.o, dpi=120)
