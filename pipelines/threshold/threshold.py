#!/usr/bin/python3
"""The fragmentation threshold of a model: bisect the impact speed.

For one resolution, one phi_sigma (one clump pattern) and one set of scene
overrides, find by bisection on a speed grid of step --tol between --lo and
--hi:
  v_stick  the highest speed that sticks     (m1/m_tot >= 0.95)
  v_frag   the lowest speed that fragments   (m1/m_tot <= 0.80)
Each speed is one run (mkgrid [+ seedclumps], collide to --t-end, fof,
fourpop) in WORK/v<speed>/, kept and reused, so an interrupted bisection
resumes where it stopped. The bisection assumes that the outcome is monotonic
in the speed; every run is listed in WORK/runs.csv so that a user can see
where it is not. The result is one CSV row in WORK/threshold.csv:
  resolution,phi_sigma,v_stick,v_frag,label
with ">hi" or "<lo" where the bracket does not hold.
With --bodies-only it runs no collision: it builds the row's start file at
--lo (mkgrid [+ seedclumps], the same settings) and writes WORK/bodies.csv,
  m_projectile,m_target,v_ref,E_com_ref,E_0_ref
the bodies' masses [kg] and, at v_ref = --lo, the kinetic energy of the
centre-of-mass motion and of the whole [J], from which the threshold report
takes both at every speed of the row (they scale with v^2).

usage: threshold.py --bin BIN --scene paper.toml --res half --sigma 0.02
                    --work runs/threshold/half_s0.02_default --label default
                    [--set key=value ...]
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import RESOLUTIONS as RES  # noqa: E402  (lattice spacing dx, smoothing length h [m])
from dustsph.tables import read_csv, write_csv  # noqa: E402

STICK, FRAG = 0.95, 0.80  # m1/m_tot criteria of a sticking and a fragmenting run


def collide_version(path):
    """The collide version in the provenance of a file."""
    return dustsph.collide_version(dustsph.read_provenance(path))


def start_file(args, v, d):
    """The row's start file at speed v in directory d (mkgrid [+ seedclumps]), made unless it exists."""
    os.makedirs(d, exist_ok=True)
    b = lambda tool: os.path.join(args.bin, tool)
    dx, h = RES[args.res]
    if args.h_over_dx:
        h = args.h_over_dx * dx
    sets = ["--set", "lattice.spacing=%g" % dx, "--set", "sph.smoothing_length=%g" % h,
            "--set", "projectile.velocity=%g" % v]
    for s in args.set:
        sets += ["--set", s]
    grid = os.path.join(d, "grid.h5")
    if not os.path.exists(grid):
        subprocess.run([b("mkgrid"), "--quiet", "--force", "--config", args.scene] + sets + ["-o", grid], check=True)
    start = grid
    if args.sigma > 0:
        start = os.path.join(d, "clumps.h5")
        if not os.path.exists(start):
            subprocess.run([b("seedclumps"), "--quiet", "--force", grid, "-o", start, "--set",
                            "clumps.sigma=%g" % args.sigma, "--set", "clumps.seed=%d" % args.seed],
                           check=True, stdout=subprocess.DEVNULL)
    return start


def bodies(args):
    """WORK/bodies.csv: the bodies' masses [kg] and, at speed --lo, the kinetic energy of the
    centre-of-mass motion and the whole [J] of the row's start file (both scale with v^2)."""
    d = os.path.join(args.work, "bodies")
    p = dustsph.read_particles(start_file(args, args.lo, d), ("mass", "velocity", "body"))
    e_com, e_0 = dustsph.bulk_energy(p["mass"], p["velocity"])
    write_csv(os.path.join(args.work, "bodies.csv"),
              [{"m_projectile": "%.9g" % p["mass"][p["body"] == 1].sum(),
                "m_target": "%.9g" % p["mass"][p["body"] == 0].sum(),
                "v_ref": "%g" % args.lo, "E_com_ref": "%.9g" % e_com, "E_0_ref": "%.9g" % e_0}])
    shutil.rmtree(d)


def run(args, v):
    """One collision at speed v; returns its row (cached in WORK/v<v>/row.csv)."""
    d = os.path.join(args.work, "v%g" % v)
    row_file = os.path.join(d, "row.csv")
    if os.path.exists(row_file):
        return read_csv(row_file)[0]
    start = start_file(args, v, d)
    b = lambda tool: os.path.join(args.bin, tool)
    final = os.path.join(d, "final.h5")
    t0 = time.time()
    with open(os.path.join(d, "collide.log"), "a") as log:
        subprocess.run([b("collide"), "--quiet", "--resume", "--force", start, "-o", final,
                        "--set", "run.t_end=%g" % args.t_end], check=True, stderr=log)
    wall = time.time() - t0
    frag, pop = os.path.join(d, "fof.h5"), os.path.join(d, "pop.h5")
    subprocess.run([b("fof"), "--quiet", "--force", final, "-o", frag], check=True)
    subprocess.run([b("fourpop"), "--quiet", "--force", frag, "-o", pop], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    a = dustsph.read_attrs(pop)
    version = collide_version(final)
    m_tot = a["m1"] + a["m2"] + a["m_pw"] + a["m_sr"]
    row = {"v0": "%g" % v, "m1_over_mtot": "%.4f" % (a["m1"] / m_tot), "m2_over_mtot": "%.4f" % (a["m2"] / m_tot),
           "N_pw": int(a["N_pw"]), "N_sr": int(a["N_sr"]), "E_tot": "%.3f" % a["E_tot"], "wall_s": "%.0f" % wall,
           "threads": os.environ.get("OMP_NUM_THREADS", ""), "collide_version": version}
    for big in (final, frag):  # keep the small files only
        os.remove(big)
    write_csv(row_file, [row])
    print("%s %s sigma=%g v=%g: m1/m_tot %s, N_pw %s, N_sr %s (%s s)" % (args.label, args.res, args.sigma, v,
          row["m1_over_mtot"], row["N_pw"], row["N_sr"], row["wall_s"]), file=sys.stderr)
    return row


def boundary(args, test):
    """Bisect for the first grid speed where test(m1/m_tot) holds (test false at lo,
    true at hi); returns the last speed where it fails and the first where it
    holds, or '<lo' / '<=lo' and '>=hi' / '>hi' where the bracket fails."""
    m1 = lambda v: float(run(args, v)["m1_over_mtot"])
    lo, hi = args.lo, args.hi
    if test(m1(lo)):
        return "<%g" % lo, "<=%g" % lo
    if not test(m1(hi)):
        return ">=%g" % hi, ">%g" % hi
    while hi - lo > args.tol * 1.0001:
        mid = lo + round((hi - lo) / 2 / args.tol) * args.tol
        if test(m1(mid)):
            hi = mid
        else:
            lo = mid
    return lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--res", choices=sorted(RES), required=True)
    ap.add_argument("--sigma", type=float, default=0.0, help="phi_sigma (0: homogeneous)")
    ap.add_argument("--seed", type=int, default=1, help="clump pattern")
    ap.add_argument("--t-end", type=float, default=0.1, help="simulated end time [s]")
    ap.add_argument("--lo", type=float, default=10.0)
    ap.add_argument("--hi", type=float, default=40.0)
    ap.add_argument("--tol", type=float, default=1.0)
    ap.add_argument("--h-over-dx", type=float, default=0.0,
                    help="smoothing length (kernel support) in lattice spacings (default 3.75)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--label", required=True)
    ap.add_argument("--set", action="append", default=[], help="scene override key=value (repeatable)")
    ap.add_argument("--bodies-only", action="store_true",
                    help="no collision: write WORK/bodies.csv, the bodies' masses of the row's start file")
    args = ap.parse_args()
    if args.bodies_only:
        return bodies(args)
    # v_stick: the last speed before m1/m_tot < STICK; v_frag: the first with m1/m_tot <= FRAG.
    v_stick, _ = boundary(args, lambda m: m < STICK)
    _, v_frag = boundary(args, lambda m: m <= FRAG)
    rows = []
    for name in sorted(os.listdir(args.work)):
        rf = os.path.join(args.work, name, "row.csv")
        if os.path.exists(rf):
            rows.append(read_csv(rf)[0])
    rows.sort(key=lambda r: float(r["v0"]))
    write_csv(os.path.join(args.work, "runs.csv"), rows)
    fmt = lambda v: v if isinstance(v, str) else "%g" % v
    with open(os.path.join(args.work, "threshold.csv"), "w") as f:
        f.write("resolution,phi_sigma,v_stick,v_frag,label\n")
        f.write("%s,%g,%s,%s,%s\n" % (args.res, args.sigma, fmt(v_stick), fmt(v_frag), args.label))
    print("%s,%g,%s,%s,%s" % (args.res, args.sigma, fmt(v_stick), fmt(v_frag), args.label))


if __name__ == "__main__":
    sys.exit(main())
