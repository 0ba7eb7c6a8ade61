#!/usr/bin/python3
"""Collect the fourpop results of a paper sweep into the paper's Tables 2 and 3.

Reads the digest of each complete run (pipelines/paper/run-digest.py: fourpop's
attributes and collide's /run group, committed under OUT/runs/), and writes
  OUT/table2.csv  phi_sigma, v0, E_tot, m1, E1, m2, E2, m_pw, E_pw, N_pw,
                  m_sr, E_sr, N_sr, resolution, seed   (one row per run)
  OUT/table3.csv  phi_sigma, v0, kappa, kappa_err, mu, mu_err, resolution, seed
  OUT/README.md   each value beside the paper's (--paper CSV), the spread over
                  the clump patterns when there are several seeds, the five
                  findings of the paper tested on our numbers and on the
                  paper's, the resolution, t_end, wall times and commands.

  paper-tables.py --paper pipelines/paper/paper_values.csv --out docs/paper \
      --res quarter --t-end 0.3 --settle 0.1 --command "make paper" \
      --runs OUT/runs/*.h5 --missing NAME...   (runs of the sweep not yet complete)
"""
import argparse
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import M_PROJECTILE, M_TARGET, N_PARTICLES_TEXT, RESOLUTION_TEXT, paper_values  # noqa: E402
from dustsph.physics import spearman  # noqa: E402
from dustsph.tables import fmt, short, signed, write_csv as write_table  # noqa: E402

T2 = ["phi_sigma", "v0", "E_tot", "m1", "E1", "m2", "E2", "m_pw", "E_pw", "N_pw", "m_sr", "E_sr", "N_sr"]
T3 = ["phi_sigma", "v0", "kappa", "kappa_err", "mu", "mu_err"]
QUANT2 = T2[2:]
QUANT3 = ["kappa", "mu"]


def read_run(path):
    """One run digest (pipelines/paper/run-digest.py) -> dict of its numbers."""
    r = {"dir": path}
    d = dustsph.read_digest(path)
    for k in T2 + ["kappa", "kappa_err", "mu", "mu_err", "m_target", "m_projectile",
                   "n_particles", "n_fragments", "time", "outcome", "fit_status"]:
        r[k] = d.attrs[k]
    r["name"] = d.name
    toml = d.parameters
    r["commands"] = []
    for rec in d.provenance:
        r["commands"].append(str(rec.get("command_line", "")))
        if rec["record"].endswith("_collide"):
            r["collide_version"] = str(rec.get("version", ""))
    run = d["run"].attrs
    r["wall"] = float(run["wall_seconds"])
    r["stop_reason"] = run["stop_reason"]
    r["t_final"] = float(run["time"])
    r["steps"] = int(run["step"])
    r["settled_since"] = float(run.get("settled_since", -1))
    r["n_census"] = len(d["census"]["time"]) if "time" in d["census"] else 0
    if "energy" in d:  # digests since format_version 2
        r["energy"] = (d["energy"]["time"], d["energy"]["kinetic_com"])
        if "work_viscosity" in d["energy"]:  # the energy ledger, since format_version 3
            r["ledger"] = {k: d["energy"][k] for k in LEDGER}
    m = re.search(r"_seed(\d+)$", r["name"])
    r["seed"] = int(m.group(1)) if m else int(re.search(r"^seed\s*=\s*(\d+)", toml, re.M).group(1))
    for key, name in (("spacing", "dx"), ("smoothing_length", "h"), ("t_end", "t_end")):
        mm = re.search(r"^%s\s*=\s*([-+0-9.eE]+)" % key, toml, re.M)
        r[name] = float(mm.group(1)) if mm else math.nan
    mm = re.search(r"\[clumps\][^\[]*?^radius\s*=\s*([-+0-9.eE]+)", toml, re.M | re.S)
    r["R_c"] = float(mm.group(1)) if mm else math.nan
    return r


def write_csv(path, cols, rows, res):
    write_table(path, ([fmt(r[c]) for c in cols] + [res, r["seed"]] for r in rows),
                header=cols + ["resolution", "seed"])


# ---------------------------------------------------------------------------
# The findings (docs/model.md Sect. 7), each a test on a table {(sigma, v0): {q: value}}
# applied alike to our means and to the paper's numbers.
# ---------------------------------------------------------------------------

def series(tab, v, q):
    s = sorted(k[0] for k in tab if k[1] == v)
    return s, [tab[(x, v)][q] for x in s]


# The smallest change that counts as a trend: 0.1 % of the total mass, 0.1 % of
# E_init = m_p v0^2 / 2, five fragments (set per table by findings()).
FLOOR = {"M": 0.0, "m_p": 0.0}


def floor_of(q, v):
    if q.startswith("m"):
        return 1e-3 * FLOOR["M"]
    if q.startswith("E"):
        return 1e-3 * 0.5 * FLOOR["m_p"] * v * v
    if q.startswith("N"):
        return 5.0
    return 0.0


def grows(tab, v, q, sign=+1):
    """(verdict, text): q rises (sign +1) or falls (-1) with sigma: Spearman's
    rank correlation has that sign (|rho| >= 0.5) and the last value is
    beyond the first."""
    s, y = series(tab, v, q)
    pts = [(a, b) for a, b in zip(s, y) if math.isfinite(b)]
    if len(pts) < 2:
        return None, "v0 %g: %s has fewer than 2 values" % (v, q)
    rho = spearman([p[0] for p in pts], [p[1] for p in pts])
    first, last = pts[0][1], pts[-1][1]
    # A change below 5 % of the larger end value is noise (one particle more or less), not a trend.
    big = abs(last - first) >= max(0.05 * max(abs(first), abs(last)), floor_of(q, v)) and last != first
    ok = bool(sign * rho >= 0.5 and sign * (last - first) > 0 and big)
    rel = "%+.1f %%" % (100 * (last - first) / abs(first)) if first else "from 0"
    return ok, "v0 %g: %s %s -> %s (%s, rho = %+.2f)" % (v, q, short(first), short(last), rel, rho)


def outcome_of(row):
    """The fourpop class from the population masses (docs/fof-fourpop.md)."""
    M = row["m_target"] + row["m_projectile"]
    if row["m1"] >= 0.9 * M:
        return "sticking"
    if row["m1"] < 0.9 * row["m_target"]:
        return "fragmentation"
    return "other"


def findings(tab, velocities, mass_t, mass_p, have_outcome):
    """List of (number, claim, [(verdict, text)])."""
    out = []
    FLOOR["M"], FLOOR["m_p"] = mass_t + mass_p, mass_p
    v_lo, v_hi = min(velocities), max(velocities)
    sig = sorted({k[0] for k in tab})
    s0 = sig[0]

    def cls(key):
        row = dict(tab[key])
        row.setdefault("m_target", mass_t)
        row.setdefault("m_projectile", mass_p)
        return row.get("outcome") if have_outcome and row.get("outcome") else outcome_of(row)

    checks = []
    for v, want in ((v_lo, "sticking"), (v_hi, "fragmentation")):
        if (s0, v) in tab:
            c = cls((s0, v))
            checks.append((c == want, "sigma %g, v0 %g: %s, m1 = %s kg" % (s0, v, c, short(tab[(s0, v)]["m1"]))))
    out.append((1, "homogeneous bodies stick at the lower speed and fragment at the higher", checks))

    checks = [grows(tab, v, "m1", -1) for v in velocities]
    broke = [x for x in sig if (x, v_lo) in tab and cls((x, v_lo)) == "fragmentation"]
    first = broke[0] if broke else None
    checks.append((first is not None and abs(first - 0.02) < 1e-9,
                   "v0 %g: the target first breaks at sigma = %s" % (v_lo, "%g" % first if first is not None else "never")))
    out.append((2, "m1 falls with phi_sigma at both speeds; at the lower speed the target breaks from phi_sigma = 0.02", checks))

    checks = [grows(tab, v, q) for q in ("m_pw", "m_sr", "N_pw", "N_sr") for v in velocities]
    out.append((3, "m_pw, m_sr, N_pw and N_sr grow with phi_sigma", checks))

    checks = []
    for v in velocities:
        checks.append(grows(tab, v, "E_tot"))
        s, et = series(tab, v, "E_tot")
        _, es = series(tab, v, "E_sr")
        if len(et) < 2:
            checks.append((None, "v0 %g: fewer than 2 values" % v))
            continue
        d_tot, d_sr = et[-1] - et[0], es[-1] - es[0]
        share = d_sr / d_tot if d_tot > 0 else math.nan
        checks.append((bool(d_tot > floor_of("E", v) and share >= 0.5),
                       "v0 %g: E_sr carries %s of the rise of E_tot (%s of %s J)" %
                       (v, "%.0f %%" % (100 * share) if math.isfinite(share) else "none", signed(d_sr), signed(d_tot))))
    out.append((4, "E_tot grows with phi_sigma, mostly through E_sr (criterion: E_sr carries at least half of the rise)", checks))

    checks = [grows(tab, v, "kappa", -1) for v in velocities]
    out.append((5, "kappa mostly falls as phi_sigma grows (criterion: Spearman rho <= -0.5 and last < first)", checks))
    return out


def verdict(checks):
    vs = [c[0] for c in checks]
    if any(v is None for v in vs):
        return "undecided"
    return "yes" if all(vs) else ("partly" if any(vs) else "no")


ENERGY_TIMES = (0.02, 0.05, 0.1, 0.2, 0.3)  # s
ENERGY_FRACTION_TIME = 0.1  # s, one of ENERGY_TIMES


def energy_table(w, runs):
    """The kinetic energy left in the centre-of-mass frame at a few times
    (the digests' /energy), for the runs whose digest has it."""
    rs = [r for r in runs if "energy" in r]
    if not rs:
        return
    w("The motion left: the kinetic energy in the centre-of-mass frame, E_kin - |P|^2 / (2 M) in J (collide's "
      "step log, the digest's /energy). At t = 0 it is the approach of the bodies, m_t m_p v0^2 / (2 (m_t + m_p)); "
      "once they have merged it is the motion inside the merged body and of the fragments against each other, "
      "which can still compact, heat or break them. Fraction: of its value at t = 0.\n")
    w("| phi_sigma | v0 (m/s) | seed | t = 0 | %s | fraction at %g s |" %
      (" | ".join("%g s" % t for t in ENERGY_TIMES), ENERGY_FRACTION_TIME))
    w("|---|---|---|---|%s---|" % ("---|" * len(ENERGY_TIMES)))
    for r in rs:
        t, e = r["energy"]
        at = [float(np.interp(x, t, e)) if x <= t[-1] else math.nan for x in ENERGY_TIMES]
        w("| %g | %g | %d | %.4g | %s | %.2g |" % (
            r["phi_sigma"], r["v0"], r["seed"], e[0], " | ".join("–" if math.isnan(x) else "%.3g" % x for x in at),
            at[ENERGY_TIMES.index(ENERGY_FRACTION_TIME)] / e[0]))
    w("")


LEDGER = ("kinetic_energy", "elastic_energy", "work_viscosity", "work_plastic_compaction", "work_plastic_tension",
          "work_plastic_shear", "work_shear_modulus", "energy_error")
LEDGER_TIMES = (0.01, 0.02, 0.05, 0.1)  # s, and the end


def ledger_table(w, runs):
    """collide's energy ledger (docs/collide.md) at the census times, in % of
    E_kin(0), for the runs whose digest has it (format_version 3)."""
    rs = [r for r in runs if "ledger" in r]
    if not rs:
        return
    w("The energy ledger (docs/collide.md, \"The energy ledger\"): where the impact energy went, in % of E_kin(0) "
      "(lab frame): kinetic, elastic, the works of the viscosity, of compaction, tension and the von Mises limiter, "
      "W_g of the state-dependent shear modulus, and the balance's residual.\n")
    w("| phi_sigma | v0 (m/s) | seed | t (s) | E_kin | E_el | W_visc | W_comp | W_tens | W_shear | W_g | residual |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rs:
        t, L = r["energy"][0], r["ledger"]
        e0 = L["kinetic_energy"][0]
        for x in [x for x in LEDGER_TIMES if x < t[-1]] + [t[-1]]:
            vals = [100 * float(np.interp(x, t, L[k])) / e0 for k in LEDGER[:-1]]
            vals.append(100 * float(np.interp(x, t, L["energy_error"])))
            w("| %g | %g | %d | %.3g | %s |" % (r["phi_sigma"], r["v0"], r["seed"], x, " | ".join("%.1f" % v for v in vals)))
    w("")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", nargs="*", default=[], help="run digests (pipelines/paper/run-digest.py)")
    ap.add_argument("--missing", nargs="*", default=[], help="names of the sweep's runs not yet complete")
    ap.add_argument("--settle-after", default="")
    ap.add_argument("--paper", required=True, help="the paper's Tables 2 and 3 (CSV)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--res", default="quarter")
    ap.add_argument("--t-end", default="")
    ap.add_argument("--settle", default="")
    ap.add_argument("--command", default="make paper")
    ap.add_argument("--notes", default="", help="a Markdown file of remarks on this resolution's runs (included when it exists)")
    a = ap.parse_args()

    runs = sorted((read_run(d) for d in a.runs), key=lambda r: (r["v0"], r["phi_sigma"], r["seed"]))
    paper = paper_values(a.paper)
    os.makedirs(a.out, exist_ok=True)
    missing = sorted(a.missing)
    if not runs:
        with open(os.path.join(a.out, "README.md"), "w") as fh:
            fh.write("# The paper's Tables 2 and 3, reproduced (%s resolution)\n\nNo run of the sweep is complete yet; "
                     "missing: %s. Command: `%s`.\n" % (a.res, ", ".join(missing), a.command))
        print("paper-tables: no complete run; %d missing" % len(missing))
        return 0
    write_csv(os.path.join(a.out, "table2.csv"), T2, runs, a.res)
    write_csv(os.path.join(a.out, "table3.csv"), T3, runs, a.res)

    # Group the runs per (sigma, v0): mean, std, min, max over the seeds.
    groups = {}
    for r in runs:
        groups.setdefault((round(r["phi_sigma"], 6), round(r["v0"], 6)), []).append(r)
    stats = {}
    for key, rs in groups.items():
        st = {}
        for q in QUANT2 + ["kappa", "kappa_err", "mu", "mu_err"]:
            x = np.array([float(r[q]) for r in rs])
            fin = x[np.isfinite(x)]
            st[q] = (float(fin.mean()) if len(fin) else math.nan,
                     float(fin.std(ddof=1)) if len(fin) > 1 else math.nan,
                     float(fin.min()) if len(fin) else math.nan,
                     float(fin.max()) if len(fin) else math.nan, len(fin))
        st["n"] = len(rs)
        st["outcomes"] = sorted({r["outcome"] for r in rs})
        stats[key] = st
    means = {k: {q: v[q][0] for q in QUANT2 + ["kappa", "mu"]} for k, v in stats.items()}
    for k in means:
        oc = stats[k]["outcomes"]
        means[k]["outcome"] = oc[0] if len(oc) == 1 else None
    m_t, m_p = runs[0]["m_target"], runs[0]["m_projectile"]
    for k in means:
        means[k]["m_target"], means[k]["m_projectile"] = m_t, m_p
    velocities = sorted({k[1] for k in stats})
    nseeds = max(st["n"] for st in stats.values())

    L = []
    w = L.append
    r0 = runs[0]
    w("# The paper's Tables 2 and 3, reproduced\n")
    w("Geretshauser, Speith & Kley 2011, \"Collisions of inhomogeneous pre-planetesimals\" "
      "(A&A 536, A104): head-on collisions of a 0.10 m target and a 0.06 m projectile "
      "of SiO2 dust (phi_i = 0.35) whose filling factor varies in clumps of radius R_c "
      "with a Gaussian spread phi_sigma. This page is written by `pipelines/paper/paper-tables.py` "
      "from the runs of `pipelines/paper.mk`; the figures by `pipelines/paper/paper-figures.py`.\n")
    w("## The runs\n")
    w("| | |\n|---|---|")
    w("| resolution | %s |" % RESOLUTION_TEXT.get(a.res, a.res))
    w("| lattice spacing dx, smoothing length h, clump radius R_c | %.4g mm, %.4g mm, %.4g mm |" %
      (1e3 * r0["dx"], 1e3 * r0["h"], 1e3 * r0["R_c"]))
    w("| particles | %d (the paper: %s) |" % (r0["n_particles"], N_PARTICLES_TEXT))
    w("| m_target, m_projectile | %.4g kg, %.4g kg |" % (m_t, m_p))
    w("| runs | %d: phi_sigma in {%s} x v0 in {%s} m/s, clump seeds 1..%d (phi_sigma = 0: seed 1 only, no clumps) |" %
      (len(runs), ", ".join("%g" % s for s in sorted({k[0] for k in stats})),
       ", ".join("%g" % v for v in velocities), nseeds))
    w("| run.t_end | %s s%s |" % (a.t_end or "%g" % r0["t_end"],
                                   "; collide stops earlier once the fragment census (count, largest, second largest) "
                                   "has not changed for %s s (run.stop_when_settled, run.settle_time)%s" %
                                   (a.settle, ", but not before %s s (run.settle_after)" % a.settle_after
                                    if a.settle_after else "") if a.settle else ""))
    walls = np.array([r["wall"] for r in runs])
    w("| collide wall time per run | %.0f s mean, %.0f to %.0f s; %.0f s in all (/run/wall_seconds) |" %
      (walls.mean(), walls.min(), walls.max(), walls.sum()))
    w("| runs not yet complete | %s |" % (", ".join(missing) if missing else "none"))
    w("| collide version (git describe, from /provenance) | %s |" %
      ", ".join(sorted({r.get("collide_version", "?") for r in runs})))
    w("| command | `%s` |" % a.command)
    w("")
    ex = next((r for r in runs if r["phi_sigma"] > 0), runs[0])
    w("The stage commands of one run (phi_sigma = %g, v0 = %g, seed %d; from the /provenance of its fourpop.h5, "
      "run in pipelines/):\n" % (ex["phi_sigma"], ex["v0"], ex["seed"]))
    w("```sh")
    for c in ex["commands"]:
        w(re.sub(r"\S*/runs/", "../runs/", c))
    w("```\n")
    w("Per run (the collide output's /run group and fourpop's outcome; census unchanged since: the time from "
      "which collide's fragment census stayed the same, – where the run took no census):\n")
    w("| phi_sigma | v0 (m/s) | seed | t reached (s) | census unchanged since (s) | steps | stop | wall (s) | fragments | outcome |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        since = "%.3g" % r["settled_since"] if r["n_census"] and r["settled_since"] >= 0 else "–"
        w("| %g | %g | %d | %.4g | %s | %d | %s | %.0f | %d | %s |" % (
            r["phi_sigma"], r["v0"], r["seed"], r["t_final"], since, r["steps"], r["stop_reason"], r["wall"],
            r["n_fragments"], r["outcome"]))
    w("")
    energy_table(w, runs)
    ledger_table(w, runs)
    if a.res != "full":
        w("**What the resolution means.** These runs are not at the paper's resolution. "
          "With h = 3.75 dx kept, the smoothing length grows with dx, and so does the "
          "fof linking length (= h): fragments count as separate only once they are "
          "h apart, and the smallest fragment is one particle of %.3g kg (the paper: "
          "1.23e-5 kg). R_c = %.4g mm is %s the lattice spacing, so a clump is %s, "
          "against ~290 particles in the paper, and the filling factor varies on the scale of the "
          "lattice rather than the kernel. The body is %.0f smoothing lengths across "
          "(the paper: 20). Fewer and larger fragments are to be expected from a coarser body; "
          "counts (N_pw, N_sr) scale with the particle number and are not comparable with the "
          "paper's at all, masses and energies only in trend.\n" %
          ((m_t + m_p) / r0["n_particles"], 1e3 * r0["R_c"],
           "below" if r0["R_c"] < r0["dx"] else "about" if r0["R_c"] < 2 * r0["dx"] else "several times",
           "a single particle" if r0["R_c"] < r0["dx"] else "a handful of particles",
           0.2 / r0["h"]))

    if a.notes and os.path.exists(a.notes):
        w(open(a.notes).read())

    # --- Table 2 beside the paper
    def cell(key, q):
        st = stats[key][q]
        mean, sd, lo, hi, n = st
        txt = short(mean)
        if stats[key]["n"] > 1 and n > 1:
            txt += " ± %s [%s, %s]" % (short(sd), short(lo), short(hi))
        p = paper.get(key)
        if p is not None and q in p:
            txt += " (%s; %s)" % (short(p[q]), signed(mean - p[q]))
        return txt

    w("## Table 2: the four populations\n")
    w("Each cell: ours (the paper's; ours minus the paper's). m in kg, E in J. "
      + ("With %d clump patterns a cell gives the mean ± the standard deviation [min, max] over the patterns. " % nseeds
         if nseeds > 1 else "One clump pattern (seed 1) per run: no spread over patterns; run with SEEDS=n for it. ")
      + "Our numbers per run are in [table2.csv](table2.csv).\n")
    for group in (["E_tot", "m1", "E1", "m2", "E2"], ["m_pw", "E_pw", "N_pw", "m_sr", "E_sr", "N_sr"]):
        w("| phi_sigma | v0 | " + " | ".join(group) + " |")
        w("|---|---|" + "---|" * len(group))
        for key in sorted(stats, key=lambda k: (k[1], k[0])):
            w("| %g | %g | " % key + " | ".join(cell(key, q) for q in group) + " |")
        w("")

    w("## Table 3: the power-law fit\n")
    w("kappa and mu of Eq. 11 (fourpop's fit; `nan`/– where the power-law population has fewer than "
      "three distinct masses). Each cell: ours ± the fit's standard error (the paper's ± its error; ours minus the paper's)"
      + (", and with several patterns the spread over them" if nseeds > 1 else "") + ". "
      "The paper's mu = 40.10 at phi_sigma = 0.05, v0 = 10 is kept as printed; mu = m_f,max / m_pw cannot exceed 1, "
      "so it is most likely 0.10 with a stray digit, and its difference is not meaningful. Per run: [table3.csv](table3.csv).\n")
    w("| phi_sigma | v0 | kappa | mu | fit |")
    w("|---|---|---|---|---|")
    for key in sorted(stats, key=lambda k: (k[1], k[0])):
        cells = []
        for q in QUANT3:
            mean, sd, lo, hi, n = stats[key][q]
            err = stats[key][q + "_err"][0]
            txt = "–" if math.isnan(mean) else "%s ± %s" % (short(mean), short(err))
            if stats[key]["n"] > 1 and n > 1:
                txt += " (spread %s [%s, %s])" % (short(sd), short(lo), short(hi))
            p = paper.get(key)
            if p is not None:
                flag = " ⚑" if p.get("note") and q == "mu" else ""
                txt += " (%s ± %s%s; %s)" % (short(p[q]), short(p[q + "_err"]), flag, signed(mean - p[q]))
            cells.append(txt)
        fits = sorted({r["fit_status"] for r in groups[key]})
        w("| %g | %g | " % key + " | ".join(cells) + " | %s |" % "; ".join(fits))
    w("")

    # --- the findings
    w("## The paper's five findings (docs/model.md Sect. 7), tested\n")
    w("Each finding is turned into checks on the numbers (per speed: Spearman's rank correlation rho "
      "of the quantity against phi_sigma must be at least 0.5 in size and of the claimed sign, and the last value must "
      "differ from the first in that direction by at least 5 %% of the larger and at least 0.1 %% of the total mass "
      "(masses), 0.1 %% of E_init (energies) or 5 (counts), so that one particle is not a trend; %s), and the same checks are run "
      "on the paper's own Table 2 and 3 as a control. A finding is reproduced when all its checks pass.\n"
      % ("the means over the patterns" if nseeds > 1 else "one pattern per point"))
    ours = findings(means, velocities, m_t, m_p, True)
    pap_tab = {k: v for k, v in paper.items() if k[1] in velocities and k[0] in {s[0] for s in stats}}
    pap_v = sorted({k[1] for k in pap_tab})
    theirs = findings(pap_tab, pap_v, M_TARGET, M_PROJECTILE, False) if pap_tab else None
    w("| # | finding | reproduced here | our numbers | the paper's numbers pass |")
    w("|---|---|---|---|---|")
    for i, (num, claim, checks) in enumerate(ours):
        det = "; ".join(("✔ " if c[0] else "✘ " if c[0] is not None else "? ") + c[1] for c in checks)
        pv = verdict(theirs[i][2]) if theirs else "–"
        w("| %d | %s | **%s** | %s | %s |" % (num, claim, verdict(checks), det, pv))
    w("")
    n_yes = sum(verdict(c) == "yes" for _, _, c in ours)
    w("In short: %d of the five findings %s reproduced at this resolution (%s).\n" %
      (n_yes, "is" if n_yes == 1 else "are", ", ".join("%d: %s" % (n, verdict(c)) for n, _, c in ours)))

    # The figure notes, written by paper-figures.py beside the figures.
    notes = os.path.join(a.out, "figures.md")
    if os.path.exists(notes):
        w(open(notes).read())
    with open(os.path.join(a.out, "README.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    print("paper-tables: %d runs -> %s/table2.csv, table3.csv, README.md" % (len(runs), a.out))


if __name__ == "__main__":
    sys.exit(main())
