#!/usr/bin/python3
"""The collision outcome against the end time of the run.

For each collide snapshot given, run fof and fourpop and collect m1/m_tot,
N_pw, N_sr and the outcome class, and the compaction (the mass fraction at
phi >= 0.42, the paper's Fig. 6 measure, and the largest phi); write a CSV. Used by `make -C pipelines outcome` (validation f of
collide: how long to simulate is measured, not guessed).

usage: outcome-vs-time.py --bin BIN --label LABEL --csv OUT.csv SNAP.h5...
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.stages import populations  # noqa: E402  (fof + fourpop of a snapshot)
from dustsph.tables import write_csv  # noqa: E402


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
        outcome = str(a.get("outcome", ""))
        rows.append({"label": args.label, "time": a["time"], "m1_over_mtot": a["m1"] / a["m_tot"],
                     "m2_over_mtot": a["m2"] / a["m_tot"], "N_pw": int(a["N_pw"]), "N_sr": int(a["N_sr"]),
                     "E_tot": a["E_tot"], "f_phi_ge_042": a["f_compact"], "phi_max": a["phi_max"],
                     "outcome": outcome})
    rows.sort(key=lambda r: r["time"])
    write_csv(args.csv, rows)
    for r in rows:
        print("%s\tt=%.3f\tm1/mtot=%.4f\tN_pw=%d\tN_sr=%d\t%s" % (r["label"], r["time"], r["m1_over_mtot"],
                                                                 r["N_pw"], r["N_sr"], r["outcome"]))


if __name__ == "__main__":
    sys.exit(main())
