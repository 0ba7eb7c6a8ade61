#!/usr/bin/python3
"""Is the threshold converged? docs/outcome/convergence.md and its figure.

From the committed tables alone: the ensembles' fits (docs/outcome/ensemble.csv,
ensemble-report.py) of the homogeneous rows, and, where no ensemble exists
at a resolution, the bisection's bracket (docs/outcome/threshold_candidates.csv,
one run a speed) of the same formulation. Two series for each formulation:
  h proportional to dx (h = 3.75 dx): v50 against h
  fixed h, dx refined: v50 against dx (the rows <res>-h5dx beside <res>)
The page lists every point with its interval, the number of runs and the
end time, and the figure draws both series.

usage: convergence-report.py --fits docs/outcome/ensemble.csv
                             --candidates docs/outcome/threshold_candidates.csv
                             --out docs/outcome/convergence.md --figure F.png
                             [--notes pipelines/convergence_notes.md]
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.paper import RESOLUTIONS  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import markdown_table, read_csv  # noqa: E402

# The formulations compared, and the bisection label that stands for each
# where a resolution has no ensemble (today's default is the lagged switch).
FORMULATIONS = {"default": ("default", "lagged"), "noswitch": ("noswitch",)}


def points(fits, candidates):
    """[(formulation, res, dx, h, v50, lo, hi, n, kind)], kind 'ensemble' or 'bracket'."""
    out = []
    for form, labels in FORMULATIONS.items():
        have = set()
        for f in fits:
            if f["label"] == form and float(f["phi_sigma"]) == 0 and f["resolution"] in RESOLUTIONS:
                dx, h = RESOLUTIONS[f["resolution"]]
                lo, hi = float(f["v50_lo"]), float(f["v50_hi"])
                v50 = float(f["v50"]) if f["v50"] else math.nan
                out.append((form, f["resolution"], dx, h, v50, lo, hi, int(f["n"]), "ensemble", f["t_end"]))
                have.add(f["resolution"])
        for c in candidates:
            if c["label"] in labels and float(c["phi_sigma"]) == 0 and c["resolution"] not in have \
                    and c["resolution"] in ("full", "fine"):
                dx, h = RESOLUTIONS[c["resolution"]]
                lo, hi = float(c["v_stick"]), float(c["v_frag"])
                out.append((form, c["resolution"], dx, h, 0.5 * (lo + hi), lo, hi, 0, "bracket (%s)" % c["label"], "0.3"))
                have.add(c["resolution"])
    return out


def figure(pts, path):
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    for i, form in enumerate(FORMULATIONS):
        c = "C%d" % i
        ser = sorted([p for p in pts if p[0] == form and not p[1].endswith("-h5dx")], key=lambda p: p[3])
        for p in ser:
            filled = p[8] == "ensemble"
            a1.errorbar(p[3] * 1e3, p[4], yerr=[[p[4] - p[5]], [p[6] - p[4]]], fmt="o" if filled else "s",
                        color=c, mfc=c if filled else "none", capsize=3)
        a1.plot([p[3] * 1e3 for p in ser], [p[4] for p in ser], "-", color=c, label=form)
        fixed = [p for p in pts if p[0] == form and abs(p[3] - RESOLUTIONS["quarter"][1]) < 1e-9]
        fixed.sort(key=lambda p: p[2])
        for p in fixed:
            a2.errorbar(p[2] * 1e3, p[4], yerr=[[p[4] - p[5]], [p[6] - p[4]]], fmt="o", color=c, capsize=3)
        a2.plot([p[2] * 1e3 for p in fixed], [p[4] for p in fixed], "-", color=c, label=form)
    for ax in (a1, a2):
        ax.axhspan(11.5, 12.5, color="tab:red", alpha=0.15, label="paper's threshold")
        ax.set_ylabel("v50 [m/s] (68 % interval)")
        ax.legend(fontsize=8)
    a1.set_xlabel("h [mm] (h = 3.75 dx; squares: a bisection's bracket, one run a speed)")
    a1.set_title("h proportional to dx")
    a1.invert_xaxis()
    a2.set_xlabel("dx [mm] at h = 39 mm")
    a2.set_title("fixed h, more neighbours")
    a2.invert_xaxis()
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fits", required=True)
    ap.add_argument("--candidates", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    ap.add_argument("--notes")
    a = ap.parse_args()
    pts = points(read_csv(a.fits), read_csv(a.candidates))
    if not pts:
        sys.exit("convergence-report: no homogeneous rows of %s in %s" % (", ".join(FORMULATIONS), a.fits))
    figure(pts, a.figure)
    show = lambda x: "%g" % x if math.isfinite(x) else ("inf" if x > 0 else "-inf")
    rows = [(p[0], p[1], "%g" % (p[2] * 1e3), "%g" % (p[3] * 1e3), "%g" % (p[3] / p[2]),
             "%.1f" % p[4] if p[8] == "ensemble" and math.isfinite(p[4]) else "–",
             "[%s, %s]" % (show(p[5]), show(p[6])), p[7] or "one a speed", p[8], p[9]) for p in
            sorted(pts, key=lambda p: (p[0], -p[3], -p[2]))]
    out = ["# Is the threshold converged?", "",
           "Made by `make -C pipelines convergence-report` (pipelines/ensemble/convergence-report.py) from the "
           "committed tables docs/outcome/ensemble.csv (the ensembles: three realisations a speed, v50 and its "
           "68 % interval by maximum likelihood, docs/outcome/threshold.md \"The threshold as a probability\") and "
           "docs/outcome/threshold_candidates.csv (where a resolution has no ensemble: the bisection's bracket, "
           "v_stick and v_frag, one run a speed). Homogeneous bodies of the paper's scene, head-on; the default "
           "is the leapfrog with Balsara's switch lagged by one step, noswitch the viscosity everywhere.", "",
           "![v50 against h and against dx at fixed h](%s)" % os.path.relpath(a.figure, os.path.dirname(a.out)), "",
           "## The thresholds", ""]
    out += markdown_table(("formulation", "resolution", "dx [mm]", "h [mm]", "h/dx", "v50 [m/s]",
                           "68 % interval or bracket [m/s]", "runs", "kind", "t_end [s]"), rows)
    if a.notes:
        with open(a.notes) as f:
            out += ["", f.read().rstrip()]
    tmp = a.out + ".part"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, a.out)


if __name__ == "__main__":
    sys.exit(main())
