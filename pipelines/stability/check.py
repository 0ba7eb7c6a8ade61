#!/usr/bin/python3
"""Checks one collide output of the stability cases (docs/stability.md).

check.py OUT.h5 [--ke-tol TOL] [--name NAME]

Asserts that every particle dataset is finite and that the kinetic energy
of the step log never rises above its initial value by more than the
relative tolerance TOL (the model has no energy source but the initial
motion). Prints one row: name, N, steps, dt min and max, max E_kin / E_kin(0),
final E_kin / E_kin(0), max speed, max filling factor, wall seconds.
Exits 1 when an assertion fails.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--ke-tol", type=float, default=1e-3)
ap.add_argument("--name", default="")
a = ap.parse_args()

p = dustsph.read_particles(a.out)
bad = [k for k in p if p[k].dtype.kind == "f" and not np.isfinite(p[k]).all()]
log = dustsph.read_log(a.out)
ke = log["kinetic_energy"]
dt = log["dt"][1:]  # row 0 is the initial state
rho_s = dustsph.rho_s(p.parameters)
v = p["velocity"]
row = dict(name=a.name or a.out, n=len(v), steps=int(p.attrs["step"]), dt_min=dt.min(), dt_max=dt.max(),
           ke_ratio=ke.max() / ke[0] if ke[0] > 0 else float("nan"),
           ke_end=ke[-1] / ke[0] if ke[0] > 0 else float("nan"),
           v_max=float(np.sqrt((v ** 2).sum(1)).max()), phi_max=float(log["density_max"].max() / rho_s),
           wall=float(dustsph.read_run(a.out)["wall_seconds"]))
print("{name}\tN={n}\tsteps={steps}\tdt=[{dt_min:.3g}, {dt_max:.3g}] s\tmax Ekin/Ekin0={ke_ratio:.6f}\t"
      "end Ekin/Ekin0={ke_end:.3g}\tv_max={v_max:.4g} m/s\tphi_max={phi_max:.3f}\twall={wall:.2f} s".format(**row))
ok = True
if bad:
    print("non-finite datasets:", bad, file=sys.stderr)
    ok = False
if ke[0] > 0 and ke.max() > ke[0] * (1 + a.ke_tol):
    print("kinetic energy rose to %.9g x its initial value (tolerance %g)" % (ke.max() / ke[0], a.ke_tol), file=sys.stderr)
    ok = False
sys.exit(0 if ok else 1)
