#!/usr/bin/python3
"""The body-at-rest check (docs/stability.md, item 3).

rest.py IN.h5 OUT.h5 [--fof FOF.h5] [--v-max V] [--plot PNG] [--json J]

OUT may be a run that continued from an earlier output of IN's run. From
the step log of OUT (collide's /log: E_kin against time) and the two
particle files: the largest kinetic energy, the largest particle speed at
the end, the drift of the centre of mass (against
where its initial velocity takes it), and, given the fof catalogue,
the number of fragments. Exits 1 on a non-finite value or when E_kin rises
above its initial value by more than 1e-3 (relative). With --v-max, exits 1 when a particle at the end
moves faster than V m/s, when the centre of mass moved more than 1e-9 m, or
when fof found more than one fragment.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("inp")
ap.add_argument("out")
ap.add_argument("--fof")
ap.add_argument("--v-max", type=float)
ap.add_argument("--plot")
ap.add_argument("--json")
a = ap.parse_args()


def com(p):
    m, x, v = p["mass"], p["position"], p["velocity"]
    return (m[:, None] * x).sum(0) / m.sum(), (m[:, None] * v).sum(0) / m.sum()


fi, fo = dustsph.read_particles(a.inp), dustsph.read_particles(a.out)
log = dustsph.read_log(a.out)
t, ke, dt = log["time"], log["kinetic_energy"], log["dt"][1:]
v = fo["velocity"]
speed = np.sqrt((v ** 2).sum(1))
m = fo["mass"]
r = dict(
    particles=int(len(m)), steps=int(fo.attrs["step"]), t_end=float(fo.attrs["time"]),
    dt_min=float(dt.min()), dt_max=float(dt.max()),
    # from IN, so that OUT may continue an earlier run
    ke_initial=float(0.5 * (fi["mass"] * (fi["velocity"] ** 2).sum(1)).sum()), ke_max=float(ke.max()), t_ke_max=float(t[ke.argmax()]), ke_end=float(ke[-1]),
    v_max_end=float(speed.max()), v_rms_end=float(np.sqrt((m * speed ** 2).sum() / m.sum())),
    # the centre of mass against where its initial velocity takes it
    com_drift=float(np.linalg.norm(com(fo)[0] - com(fi)[0] - com(fi)[1] * (fo.attrs["time"] - fi.attrs["time"]))),
    v_com_initial=float(np.linalg.norm(com(fi)[1])),
    density_min=float(log["density_min"].min()), density_max=float(log["density_max"].max()),
    density_min_0=float(log["density_min"][0]), density_max_0=float(log["density_max"][0]),
    finite=bool(all(np.isfinite(fo[k]).all() for k in fo if fo[k].dtype.kind == "f")),
    wall=float(dustsph.read_run(a.out)["wall_seconds"]),
)
if a.fof:
    r["fragments"] = int(dustsph.read_particles(a.fof, ("fragment",))["fragment"].max() + 1)
for k, val in r.items():
    print(f"{k}\t{val:.6g}" if isinstance(val, float) else f"{k}\t{val}")
if a.json:
    json.dump(r, open(a.json, "w"), indent=1)
if a.plot:
    plt = dustsph.plot.pyplot()
    crossing = 2 * 0.05 / 17.8
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.semilogy(t / crossing, np.maximum(ke, 1e-300), lw=1)
    ax.set_xlabel("time / sound-crossing time 2R/c_L (5.62 ms)")
    ax.set_ylabel("kinetic energy [J]")
    ax.set_title("clumpy sphere at rest (phi_sigma = 0.05, %d particles)" % r["particles"], fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.plot, dpi=120)
ok = r["finite"]
if r["ke_initial"] > 0 and r["ke_max"] > r["ke_initial"] * (1 + 1e-3):
    print("kinetic energy rose to %.6g x its initial value" % (r["ke_max"] / r["ke_initial"]), file=sys.stderr)
    ok = False
if a.v_max is not None:
    ok = ok and r["v_max_end"] <= a.v_max and r["com_drift"] <= 1e-9 and r.get("fragments", 1) == 1
sys.exit(0 if ok else 1)
