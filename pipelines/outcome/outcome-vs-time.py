#!/usr/bin/python3
"""The collision outcome against the end time of the run.

For each collide snapshot given, run fof and fourpop and collect m1/m_tot,
N_pw, N_sr and the outcome class, and the compaction (the mass fraction at
phi >= 0.42, the paper's Fig. 6 measure, and the largest phi); write a CSV. Used by `make -C pipelines outcome` (validation f of
collide: how long to simulate is measured, not guessed).

usage: outcome-vs-time.py --bin BIN --label LABEL --csv OUT.csv SNAP.h5...
"""
import argparse
import csv
import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np

PHI_COMPACT = 0.42  # the paper's Fig. 6: > 85 % of the fragment mass ends above it


def rho_s(parameters):
    """material.rho_s of the scene TOML (MODEL.md Sect. 1 default 2000 kg/m^3)."""
    return float(tomllib.loads(parameters).get("material", {}).get("rho_s", 2000.0))


def populations(bin_dir, snap, work):
    """fof + fourpop on one snapshot; returns the fourpop root attributes."""
    stem = os.path.join(work, os.path.basename(snap)[:-3])
    frag, pop = stem + ".fof.h5", stem + ".pop.h5"
    subprocess.run([os.path.join(bin_dir, "fof"), "--force", "--quiet", snap, "-o", frag], check=True)
    subprocess.run([os.path.join(bin_dir, "fourpop"), "--force", "--quiet", frag, "-o", pop], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with h5py.File(pop) as f:
        a = dict(f.attrs)
    with h5py.File(snap) as f:
        a["time"] = float(f.attrs["time"])
        m = f["particles/mass"][:]
        a["m_tot"] = float(m.sum())
        toml = f["parameters"].attrs["toml"]
        phi = f["particles/density"][:] / rho_s(toml.decode() if isinstance(toml, bytes) else toml)
        a["f_compact"] = float(m[phi >= PHI_COMPACT].sum() / m.sum())
        a["phi_max"] = float(phi.max())
    return a


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--label", required=True, help="e.g. half_v12.5")
    ap.add_argument("--csv", required=True)
    ap.add_argument("snapshots", nargs="+")
    args = ap.parse_args()
    work = os.path.dirname(os.path.abspath(args.csv))
    rows = []
    for snap in args.snapshots:
        a = populations(args.bin, snap, work)
        outcome = a.get("outcome", b"")
        outcome = outcome.decode() if isinstance(outcome, bytes) else str(outcome)
        rows.append({"label": args.label, "time": a["time"], "m1_over_mtot": a["m1"] / a["m_tot"],
                     "m2_over_mtot": a["m2"] / a["m_tot"], "N_pw": int(a["N_pw"]), "N_sr": int(a["N_sr"]),
                     "E_tot": a["E_tot"], "f_phi_ge_042": a["f_compact"], "phi_max": a["phi_max"],
                     "outcome": outcome})
    rows.sort(key=lambda r: r["time"])
    tmp = args.csv + ".part"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, args.csv)
    for r in rows:
        print("%s\tt=%.3f\tm1/mtot=%.4f\tN_pw=%d\tN_sr=%d\t%s" % (r["label"], r["time"], r["m1_over_mtot"],
                                                                 r["N_pw"], r["N_sr"], r["outcome"]))


if __name__ == "__main__":
    sys.exit(main())
