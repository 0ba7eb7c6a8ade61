#!/usr/bin/python3
"""A threshold row from runs at fixed speeds (the outcome runs of outcome.mk).

At full resolution a run to 0.3 s takes about an hour on two cores, so the
threshold there is bracketed by the outcome runs at the paper's two speeds
(with snapshots, so that the census is seen to settle) instead of bisected by
pipelines/threshold/threshold.py. Each RUN is SPEED=DIR, DIR holding outcome.csv (the
census at every snapshot, the last one at the end time) and final.h5. With
the criteria of pipelines/threshold/threshold.py (stick m1/m_tot >= 0.95, fragment <= 0.80):
  v_stick  the highest speed that sticks below every speed that does not
  v_frag   the lowest speed that fragments
or "<v" / ">v" where no run holds. Writes WORK/runs.csv (one row a speed,
the columns of threshold.py's runs.csv), WORK/v<speed>/row.csv with a link
to the run's grid (as threshold.py's run directories) and WORK/threshold.csv:
  resolution,phi_sigma,v_stick,v_frag,label

usage: threshold-row.py --res full --sigma 0 --label default --work DIR 10=RUN10 12.5=RUN12.5
"""
import argparse
import os
import sys


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.tables import read_csv, write_csv  # noqa: E402  (CSV files, written atomically)
from threshold import FRAG, STICK, collide_version  # noqa: E402  (the bisection's criteria)


def run_row(v, d):
    """The final census of one outcome run, in threshold.py's row format."""
    last = read_csv(os.path.join(d, "outcome.csv"))[-1]
    final = os.path.join(d, "final.h5")
    wall = float(dustsph.read_run(final)["wall_seconds"])
    version = collide_version(final)
    return {"v0": "%g" % v, "m1_over_mtot": "%.4f" % float(last["m1_over_mtot"]),
            "m2_over_mtot": "%.4f" % float(last["m2_over_mtot"]), "N_pw": last["N_pw"], "N_sr": last["N_sr"],
            "E_tot": "%.3f" % float(last["E_tot"]), "wall_s": "%.0f" % wall,
            "threads": os.environ.get("OMP_NUM_THREADS", ""), "collide_version": version}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--res", required=True)
    ap.add_argument("--sigma", type=float, default=0.0)
    ap.add_argument("--label", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("runs", nargs="+", help="SPEED=DIR")
    args = ap.parse_args()
    rows = sorted((run_row(float(s.split("=", 1)[0]), s.split("=", 1)[1]) for s in args.runs),
                  key=lambda r: float(r["v0"]))
    m1 = [(float(r["v0"]), float(r["m1_over_mtot"])) for r in rows]
    not_stick = [v for v, m in m1 if m < STICK]
    sticks = [v for v, m in m1 if m >= STICK and (not not_stick or v < min(not_stick))]
    frags = [v for v, m in m1 if m <= FRAG]
    v_stick = "%g" % max(sticks) if sticks else "<%g" % m1[0][0]
    v_frag = "%g" % min(frags) if frags else ">%g" % m1[-1][0]
    os.makedirs(args.work, exist_ok=True)
    for r, spec in zip(rows, sorted(args.runs, key=lambda a: float(a.split("=", 1)[0]))):
        # each speed as a run directory of threshold.py (its row, and its
        # grid for the report's centre-of-mass energy)
        d = os.path.join(args.work, "v" + r["v0"])
        os.makedirs(d, exist_ok=True)
        write_csv(os.path.join(d, "row.csv"), [list(r.values())], header=list(r), lineterminator="\n")
        link = os.path.join(d, "grid.h5")
        if not os.path.lexists(link):
            os.symlink(os.path.relpath(os.path.join(spec.split("=", 1)[1], "grid.h5"), d), link)
    write_csv(os.path.join(args.work, "runs.csv"), [list(r.values()) for r in rows], header=list(rows[0]),
              lineterminator="\n")
    write_csv(os.path.join(args.work, "threshold.csv"), [[args.res, "%g" % args.sigma, v_stick, v_frag, args.label]],
              header=["resolution", "phi_sigma", "v_stick", "v_frag", "label"], lineterminator="\n")
    print("%s,%g,%s,%s,%s" % (args.res, args.sigma, v_stick, v_frag, args.label))


if __name__ == "__main__":
    sys.exit(main())
