#!/usr/bin/python3
"""The fragment catalogue of a fof file as CSV, largest first.

One row a fragment: its mass and share of the total, particle count, mean
filling factor, and centre of mass and velocity relative to those of all
the mass (SI units). Small enough to commit beside a run's census.

usage: fragments-csv.py FOF.h5 OUT.csv [--top N]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.tables import write_csv  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("fof")
    ap.add_argument("out")
    ap.add_argument("--top", type=int, default=50, help="rows to keep (largest fragments)")
    args = ap.parse_args()
    g = dustsph.read_fragments(args.fof)
    m, n = g["mass"], g["n_particles"]
    x, v, phi = g["centre_of_mass"], g["velocity"], g["mean_filling_factor"]
    m_tot = m.sum()
    x_c, v_c = (x * m[:, None]).sum(0) / m_tot, (v * m[:, None]).sum(0) / m_tot
    rows = [[rank, "%.6g" % m[i], "%.5f" % (m[i] / m_tot), n[i], "%.4f" % phi[i]] +
            ["%.4f" % d for d in x[i] - x_c] + ["%.4f" % d for d in v[i] - v_c]
            for rank, i in enumerate(np.argsort(-m, kind="stable")[:args.top], start=1)]
    write_csv(args.out, rows, header=["rank", "mass_kg", "mass_over_mtot", "n_particles", "mean_phi",
                                      "dx_m", "dy_m", "dz_m", "dvx_m_s", "dvy_m_s", "dvz_m_s"], lineterminator="\n")


if __name__ == "__main__":
    sys.exit(main())
