#!/usr/bin/python3
"""The fragmentation threshold as a probability: an ensemble of realisations.

For one resolution, one phi_sigma and one set of scene overrides, run at
each speed of --speeds the realisations 1..--realisations (mkgrid
[+ seedclumps], collide to --t-end, fof, fourpop):
  clumpy bodies (phi_sigma > 0)  the clump pattern clumps.seed = r
  homogeneous bodies             random particle velocities of rms
                                 --noise times v0 (lattice.velocity_noise,
                                 seeded by clumps.seed = r), a perturbation
                                 at the level of rounding
Each run lives in WORK/v<speed>_r<r>/ and is kept (row.csv, its census
and its start file); a finished run is never run again, and an interrupted
collide resumes from its checkpoint, so an interrupted ensemble resumes
where it stopped. Every run is a row of WORK/runs.csv:
  v0,realisation,m1_over_mtot,m2_over_mtot,N_pw,N_sr,outcome,t_end,
  t_breakup,m1_change_last,f_above_phi_max,phi_max_end,wall_s,threads,
  collide_version
outcome is fragment (m1/m_tot <= 0.8), stick (>= 0.95) or between;
t_breakup the first census time at which the largest fragment holds at
most 0.8 of the mass (empty if never); m1_change_last the change of the
census's largest mass fraction over the last --settle-window of the run
(how settled the outcome is at the end); f_above_phi_max the mass fraction
at or above phi_max at the end (where Sigma is infinite) and phi_max_end
the largest filling factor. The logistic fit of
P(fragment | v) (python/dustsph/ensemble.py) is WORK/ensemble.csv:
  resolution,phi_sigma,clump_radius,label,n,n_fragment,n_between,speeds,
  v50,v50_lo,v50_hi,width,width_lo,width_hi,t_end,t_breakup_max,
  m1_change_max,f_above_phi_max_max,collide_version
(python/dustsph/ensemble.py, summarise).

usage: ensemble.py --bin BIN --scene paper.toml --res half --sigma 0.05
                   --speeds 14 16 18 --realisations 3 --t-end 0.3
                   --work runs/ensemble/half_s0.05_default --label default
                   [--clump-radius 19.5e-3] [--jobs 2] [--set key=value ...]
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph import ensemble, stages  # noqa: E402
from dustsph.paper import RESOLUTIONS as RES  # noqa: E402  (lattice spacing dx, smoothing length h [m])
from dustsph.tables import read_csv, write_csv  # noqa: E402

RUN_COLUMNS = ["v0", "realisation", "m1_over_mtot", "m2_over_mtot", "N_pw", "N_sr", "outcome", "t_end",
               "t_breakup", "m1_change_last", "f_above_phi_max", "phi_max_end", "wall_s", "threads", "collide_version"]


def run_dir(args, v, r):
    return os.path.join(args.work, "v%g_r%d" % (v, r))


def start_file(args, v, r, d):
    """The start file of realisation r at speed v (mkgrid [+ seedclumps]), made unless it exists."""
    b = lambda tool: os.path.join(args.bin, tool)
    sets = ["--set", "projectile.velocity=%g" % v, "--set", "clumps.seed=%d" % r]
    if args.res != "scene":  # "scene": the scene's own lattice and smoothing length
        dx, h = RES[args.res]
        sets = ["--set", "lattice.spacing=%g" % dx, "--set", "sph.smoothing_length=%g" % h] + sets
    if args.sigma == 0 and args.noise > 0:
        sets += ["--set", "lattice.velocity_noise=%.6g" % (args.noise * v)]
    for s in args.set:
        sets += ["--set", s]
    grid = os.path.join(d, "grid.h5")
    if not os.path.exists(grid):
        subprocess.run([b("mkgrid"), "--quiet", "--force", "--config", args.scene] + sets + ["-o", grid], check=True)
    if args.sigma == 0:
        return grid
    start = os.path.join(d, "clumps.h5")
    if not os.path.exists(start):
        clump = ["--set", "clumps.sigma=%g" % args.sigma, "--set", "clumps.seed=%d" % r]
        if args.clump_radius > 0:
            clump += ["--set", "clumps.radius=%g" % args.clump_radius]
        subprocess.run([b("seedclumps"), "--quiet", "--force", grid, "-o", start] + clump,
                       check=True, stdout=subprocess.DEVNULL)
    return start


def census_measures(final, t_end, window):
    """From collide's /census: the first time the largest fragment holds at most
    FRAG of the mass (nan if never), and the change of its mass fraction over
    the last `window` seconds of the run."""
    census = dustsph.read_group(final, "census")
    t, m = census["time"], census["m_largest"]
    frac = m / dustsph.read_particles(final, ("mass",))["mass"].sum()
    broken = np.nonzero(frac <= ensemble.FRAG)[0]
    t_break = float(t[broken[0]]) if len(broken) else float("nan")
    earlier = np.nonzero(t <= t[-1] - window + 1e-9)[0]
    change = float(abs(frac[-1] - frac[earlier[-1]])) if len(earlier) else float("nan")
    return t_break, change


def run(args, v, r):
    """Realisation r at speed v; returns its row (cached in its row.csv)."""
    d = run_dir(args, v, r)
    row_file = os.path.join(d, "row.csv")
    if os.path.exists(row_file):
        return read_csv(row_file)[0]
    os.makedirs(d, exist_ok=True)
    start = start_file(args, v, r, d)
    b = lambda tool: os.path.join(args.bin, tool)
    final = os.path.join(d, "final.h5")
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads)) if args.threads else os.environ
    t0 = time.time()
    with open(os.path.join(d, "collide.log"), "a") as log:
        # The census is kept with the settle stop only; it stops no run before t_end.
        subprocess.run([b("collide"), "--quiet", "--resume", "--force", start, "-o", final,
                        "--set", "run.t_end=%g" % args.t_end, "--set", "run.census_interval=%g" % args.census_interval,
                        "--set", "run.stop_when_settled=true", "--set", "run.settle_after=%g" % args.t_end],
                       check=True, stderr=log, env=env)
    wall = time.time() - t0
    a = stages.populations(args.bin, final, d)  # fof + fourpop, and the filling factors at the end
    m_tot = a["m1"] + a["m2"] + a["m_pw"] + a["m_sr"]
    m1 = a["m1"] / m_tot
    t_break, change = census_measures(final, args.t_end, args.settle_window)
    f_above, phi_top = a["f_above_phi_max"], a["phi_max"]
    row = {"v0": "%g" % v, "realisation": r, "m1_over_mtot": "%.4f" % m1, "m2_over_mtot": "%.4f" % (a["m2"] / m_tot),
           "N_pw": int(a["N_pw"]), "N_sr": int(a["N_sr"]), "outcome": ensemble.outcome(m1),
           "t_end": "%g" % args.t_end, "t_breakup": "" if np.isnan(t_break) else "%.3f" % t_break,
           "m1_change_last": "%.4f" % change, "f_above_phi_max": "%.4f" % f_above, "phi_max_end": "%.4f" % phi_top,
           "wall_s": "%.0f" % wall,
           "threads": env.get("OMP_NUM_THREADS", ""), "collide_version": dustsph.collide_version(
               dustsph.read_provenance(final))}
    for big in (final, os.path.join(d, "final.fof.h5")):  # keep the small files only
        os.remove(big)
    write_csv(row_file, [row], header=RUN_COLUMNS)
    print("%s %s sigma=%g v=%g r=%d: m1/m_tot %s (%s), t_breakup %s (%s s)" % (
        args.label, args.res, args.sigma, v, r, row["m1_over_mtot"], row["outcome"], row["t_breakup"] or "-",
        row["wall_s"]), file=sys.stderr)
    return row


def fit_row(args, rows):
    """The ensemble's line of ensemble.csv from its runs."""
    return {"resolution": args.res, "phi_sigma": "%g" % args.sigma,
            "clump_radius": "%g" % args.clump_radius if args.sigma > 0 and args.clump_radius > 0 else "",
            "label": args.label, **ensemble.summarise(rows)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--res", choices=sorted(RES) + ["scene"], required=True,
                    help="a sweep resolution, or scene for the scene's own lattice and smoothing length")
    ap.add_argument("--sigma", type=float, default=0.0, help="phi_sigma (0: homogeneous)")
    ap.add_argument("--clump-radius", default="0",
                    help="R_c [m], or h for the resolution's smoothing length (0: the scene's)")
    ap.add_argument("--speeds", type=float, nargs="+", required=True, help="impact speeds [m/s]")
    ap.add_argument("--realisations", type=int, default=3, help="realisations a speed (seeds 1..N)")
    ap.add_argument("--noise", type=float, default=1e-6,
                    help="homogeneous bodies: rms random velocity in units of v0 (the realisations' perturbation)")
    ap.add_argument("--t-end", type=float, required=True, help="simulated end time [s]")
    ap.add_argument("--census-interval", type=float, default=0.01, help="collide's census interval [s]")
    ap.add_argument("--settle-window", type=float, default=0.05,
                    help="time over which the largest fragment's change at the end is measured [s]")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time")
    ap.add_argument("--threads", type=int, default=0, help="OpenMP threads a run (0: the environment's)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--label", required=True)
    ap.add_argument("--set", action="append", default=[], help="scene override key=value (repeatable)")
    args = ap.parse_args()
    if args.realisations < 1 or args.jobs < 1:
        ap.error("--realisations and --jobs must be at least 1")
    try:
        args.clump_radius = RES[args.res][1] if args.clump_radius == "h" else float(args.clump_radius)
    except (ValueError, KeyError):
        ap.error("--clump-radius: a radius in m or h, not %r" % args.clump_radius)
    os.makedirs(args.work, exist_ok=True)
    tasks = [(v, r) for r in range(1, args.realisations + 1) for v in args.speeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(lambda t: run(args, *t), tasks))
    rows.sort(key=lambda x: (float(x["v0"]), int(x["realisation"])))
    write_csv(os.path.join(args.work, "runs.csv"), rows, header=RUN_COLUMNS)
    line = fit_row(args, rows)
    write_csv(os.path.join(args.work, "ensemble.csv"), [line])
    print(",".join(str(x) for x in line.values()))


if __name__ == "__main__":
    sys.exit(main())
