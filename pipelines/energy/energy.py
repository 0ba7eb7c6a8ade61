#!/usr/bin/python3
"""The energy ledger of homogeneous and clumpy collisions: run, digest, report.

  energy.py run --bin BIN --scene paper.toml --res half --sigma 0.05 --v 13
                --work runs/energy/half_s0.05_default_v13 --label default [--set k=v ...]
      one collision (mkgrid [+ seedclumps], collide to --t-end with the step
      log every 5 steps, fof, fourpop) in WORK, resumable (collide --resume);
      writes WORK/ledger.csv: collide's energy ledger (docs/collide.md) at
      every log row, and WORK/outcome.csv: the four-population outcome.
  energy.py adopt --bin BIN --final runs/outcome/fine_v11_default/final.h5 --res fine --v 11
                  --work runs/energy/fine_s0_default_v11 --label default
      the same digest of a run made elsewhere (an outcome run of
      outcome.mk, too long to make twice): fof and fourpop of its final
      state, its step log as it was written (log interval and end time its
      own).
  energy.py report --digests DIR --out docs/outcome/energy.md --figures DIR
      the page: each run's ledger at the census times (0.01, 0.02, 0.05,
      0.1 s and the end), where the impact energy went, and a figure per run
      of the ledger as stacked areas against time.

The ledger's terms (J): E_kin, E_el, W_visc, W_comp, W_tens, W_shear (the
von Mises limiter), W_g (the state-dependent shear modulus at fixed S) and
the residual; energy_error = residual / E_kin(0). Where collide books it
(since the ledger has energy_discretisation), the residual's split: E_disc,
the energy the semi-discrete equations create (the discretisation's share),
and error_int = (residual - E_disc) / E_kin(0), the time integration's.
"""
import argparse
import glob
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import RESOLUTIONS as RES  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import read_csv, write_csv  # noqa: E402

T_END = {"quarter": 0.3, "half": 0.2, "full": 0.3, "fine": 0.3}
LEDGER = [("time", "time"), ("E_kin", "kinetic_energy"), ("E_el", "elastic_energy"),
          ("W_visc", "work_viscosity"), ("W_comp", "work_plastic_compaction"),
          ("W_tens", "work_plastic_tension"), ("W_shear", "work_plastic_shear"),
          ("W_g", "work_shear_modulus"), ("residual", "energy_residual"), ("error", "energy_error")]
# The residual's split, in the logs of collide since it books energy_discretisation.
SPLIT = [("E_disc", "energy_discretisation"), ("error_int", "energy_error_integration")]
CENSUS = [0.01, 0.02, 0.05, 0.1]


def digest(a, final, t_end):
    """WORK/ledger.csv and WORK/outcome.csv of the run whose output is `final`."""
    b = lambda tool: os.path.join(a.bin, tool)
    frag, pop = os.path.join(a.work, "fof.h5"), os.path.join(a.work, "pop.h5")
    subprocess.run([b("fof"), "--quiet", "--force", final, "-o", frag], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([b("fourpop"), "--quiet", "--force", frag, "-o", pop], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    L = dustsph.read_log(final)
    columns = LEDGER + [c for c in SPLIT if c[1] in L]
    rows = [{k: "%.6e" % L[d][i] for k, d in columns} for i in range(len(L["time"]))]
    version = dustsph.collide_version(dustsph.read_provenance(final))
    wall_run = float(dustsph.read_run(final)["wall_seconds"])
    p = dustsph.read_attrs(pop)
    m_tot = p["m1"] + p["m2"] + p["m_pw"] + p["m_sr"]
    write_csv(os.path.join(a.work, "ledger.csv"), rows)
    write_csv(os.path.join(a.work, "outcome.csv"), [{
        "label": a.label, "resolution": a.res, "phi_sigma": "%g" % a.sigma, "v0": "%g" % a.v,
        "t_end": "%g" % t_end, "m1_over_mtot": "%.4f" % (p["m1"] / m_tot), "N_pw": int(p["N_pw"]),
        "N_sr": int(p["N_sr"]), "E_sr": "%.4g" % p["E_sr"], "m_sr": "%.4g" % p["m_sr"],
        "wall_s": "%.0f" % wall_run, "collide_version": version}])
    for big in (frag,):
        os.remove(big)


def cmd_run(a):
    os.makedirs(a.work, exist_ok=True)
    b = lambda tool: os.path.join(a.bin, tool)
    dx, h = RES[a.res]
    sets = ["--set", "lattice.spacing=%g" % dx, "--set", "sph.smoothing_length=%g" % h,
            "--set", "projectile.velocity=%g" % a.v]
    for s in a.set:
        sets += ["--set", s]
    grid = os.path.join(a.work, "grid.h5")
    if not os.path.exists(grid):
        subprocess.run([b("mkgrid"), "--quiet", "--force", "--config", a.scene] + sets + ["-o", grid], check=True)
    start = grid
    if a.sigma > 0:
        start = os.path.join(a.work, "clumps.h5")
        if not os.path.exists(start):
            subprocess.run([b("seedclumps"), "--quiet", "--force", grid, "-o", start, "--set",
                            "clumps.sigma=%g" % a.sigma, "--set", "clumps.seed=%d" % a.seed],
                           check=True, stdout=subprocess.DEVNULL)
    final = os.path.join(a.work, "final.h5")
    t_end = a.t_end or T_END[a.res]
    t0 = time.time()
    if not os.path.exists(final):
        with open(os.path.join(a.work, "collide.log"), "a") as log:
            subprocess.run([b("collide"), "--quiet", "--resume", "--force", start, "-o", final,
                            "--set", "run.t_end=%g" % t_end, "--set", "run.log_interval=5"], check=True, stderr=log)
    wall = time.time() - t0
    digest(a, final, t_end)
    print("energy: %s %s sigma=%g v=%g done (%.0f s)" % (a.label, a.res, a.sigma, a.v, wall), file=sys.stderr)


def cmd_adopt(a):
    if not os.path.isfile(a.final):
        sys.exit("energy.py adopt: error: no run output %s" % a.final)
    os.makedirs(a.work, exist_ok=True)
    digest(a, a.final, float(dustsph.read_run(a.final)["time"]))
    print("energy: %s %s sigma=%g v=%g adopted from %s" % (a.label, a.res, a.sigma, a.v, a.final), file=sys.stderr)


def at_time(rows, t):
    """The last ledger row at or before t."""
    best = rows[0]
    for r in rows:
        if float(r["time"]) <= t * (1 + 1e-9):
            best = r
    return best


def figure(name, rows, path):
    plt = pyplot()
    t = np.array([float(r["time"]) for r in rows])
    parts = [("E_kin", "kinetic"), ("E_el", "elastic"), ("W_visc", "viscosity"), ("W_comp", "compaction"),
             ("W_tens", "tension"), ("W_shear", "von Mises"), ("W_g", "shear modulus (W_g)")]
    ys = [np.array([float(r[k]) for r in rows]) for k, _ in parts]
    e0 = float(rows[0]["E_kin"]) + float(rows[0]["E_el"])
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    pos = [np.clip(y, 0, None) for y in ys]
    ax.stackplot(t, *pos, labels=[l for _, l in parts])
    neg = sum(np.clip(y, None, 0) for y in ys)
    if (neg < 0).any():
        ax.fill_between(t, neg, 0, color="0.6", label="negative terms")
    ax.axhline(e0, color="k", lw=0.8, ls="--", label="E_kin(0)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title(name, fontsize=9)
    ax.legend(fontsize=7, loc="lower right", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def cmd_report(a):
    runs = sorted(glob.glob(os.path.join(a.digests, "*", "ledger.csv")))
    os.makedirs(a.figures, exist_ok=True)
    out = [open(a.head).read().rstrip() + "\n"] if a.head else []
    out.append("\n## The runs\n\n| run | label | res | phi_sigma | v0 [m/s] | m1/m_tot | N_pw | N_sr | E_sr [J] "
               "| collide | wall [s] |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    ledgers = {}
    for path in runs:
        d = os.path.dirname(path)
        name = os.path.basename(d)
        o = read_csv(os.path.join(d, "outcome.csv"))[0]
        ledgers[name] = (o, read_csv(path))
        out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n" % (
            name, o["label"], o["resolution"], o["phi_sigma"], o["v0"], o["m1_over_mtot"], o["N_pw"], o["N_sr"],
            o["E_sr"], o["collide_version"], o["wall_s"]))
    out.append("\n## Where the impact energy went\n\nEach run's ledger at the census times, in % of "
               "E_kin(0) (docs/collide.md, \"The energy ledger\"); W_g is the energy that the shear "
               "modulus mu = K(phi)/2 takes at fixed S, the residual what the numerics leave unaccounted, "
               "split (where the run's collide books it) into the energy the semi-discrete equations "
               "create (discretisation) and the rest (time integration); - where a run's collide "
               "predates the split.\n\n"
               "| run | t [s] | E_kin | E_el | W_visc | W_comp | W_tens | W_shear | W_g | residual "
               "| discretisation | time integration |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for name, (o, rows) in ledgers.items():
        e0 = float(rows[0]["E_kin"])
        t_last = float(rows[-1]["time"])
        for t in [c for c in CENSUS if c < t_last] + [t_last]:
            r = at_time(rows, t)
            vals = ["%.1f" % (100 * float(r[k]) / e0) for k in
                    ("E_kin", "E_el", "W_visc", "W_comp", "W_tens", "W_shear", "W_g", "error")]
            vals[-1] = "%.2f" % (100 * float(r["error"]))
            if "E_disc" in r:
                vals += ["%.2f" % (100 * float(r["E_disc"]) / e0), "%.3f" % (100 * float(r["error_int"]))]
            else:
                vals += ["-", "-"]
            out.append("| %s | %.3g | %s |\n" % (name, float(r["time"]), " | ".join(vals)))
        fig = os.path.join(a.figures, "energy_%s.png" % name)
        figure("%s: %s, phi_sigma %s, %s m/s" % (name, o["label"], o["phi_sigma"], o["v0"]), rows, fig)
    out.append("\n## Figures\n\n")
    rel = os.path.relpath(a.figures, os.path.dirname(a.out))
    for name in ledgers:
        out.append("![%s](%s/energy_%s.png)\n\n" % (name, rel, name))
    if a.notes:
        out.append(open(a.notes).read())
    tmp = a.out + ".part"
    with open(tmp, "w") as f:
        f.write("".join(out))
    os.replace(tmp, a.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--bin", required=True)
    r.add_argument("--scene", required=True)
    r.add_argument("--res", choices=sorted(RES), required=True)
    r.add_argument("--sigma", type=float, default=0.0)
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--v", type=float, required=True)
    r.add_argument("--t-end", type=float, default=0.0, help="default: the resolution's threshold end time")
    r.add_argument("--work", required=True)
    r.add_argument("--label", required=True)
    r.add_argument("--set", action="append", default=[])
    d = sub.add_parser("adopt")
    d.add_argument("--bin", required=True)
    d.add_argument("--final", required=True)
    d.add_argument("--res", choices=sorted(RES), required=True)
    d.add_argument("--sigma", type=float, default=0.0)
    d.add_argument("--v", type=float, required=True)
    d.add_argument("--work", required=True)
    d.add_argument("--label", required=True)
    p = sub.add_parser("report")
    p.add_argument("--digests", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--figures", required=True)
    p.add_argument("--head", default="")
    p.add_argument("--notes", default="")
    a = ap.parse_args()
    {"run": cmd_run, "adopt": cmd_adopt, "report": cmd_report}[a.cmd](a)


if __name__ == "__main__":
    main()
