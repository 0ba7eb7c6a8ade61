#!/usr/bin/python3
"""The ensembles' fits and figure, from their committed runs alone.

Reads docs/outcome/ensemble/<row>_runs.csv (pipelines/ensemble.mk: each
ensemble's runs.csv, <row> = <res>_s<phi_sigma>_<formulation>[_rch]) and
writes the fit of each (python/dustsph/ensemble.py, summarise) as one line
of --out,
  row,resolution,phi_sigma,clump_radius,label,n,n_fragment,n_between,speeds,
  v50,v50_lo,v50_hi,width,width_lo,width_hi,t_end,t_breakup_max,
  m1_change_max,f_above_phi_max_max,collide_version
(clump_radius "h" for the _rch rows: R_c = h of the resolution) and the
figure of P(fragment) against the impact speed: one curve a row (its fit),
the fraction of each speed's runs that fragmented as points, every run as a
tick at 0 or 1 (open where it ended between 0.8 and 0.95).

usage: ensemble-report.py --out docs/outcome/ensemble.csv --figure F.png RUNS.csv ...
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph import ensemble  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import read_csv, write_csv  # noqa: E402

RES_ORDER = ("quarter", "quarter-h5dx", "half", "full", "fine")


def row_words(name):
    """(res, phi_sigma, formulation, clump radius) of a row name."""
    parts = name.split("_")
    if len(parts) not in (3, 4) or not parts[1].startswith("s") or (len(parts) == 4 and parts[3] != "rch"):
        raise ValueError("%r is not an ensemble row <res>_s<phi_sigma>_<formulation>[_rch]" % name)
    return parts[0], float(parts[1][1:]), parts[2], "h" if len(parts) == 4 else ""


def load(paths):
    """[(row name, its words, its runs)] sorted by resolution, formulation, phi_sigma."""
    rows = []
    for path in paths:
        name = os.path.basename(path)
        if not name.endswith("_runs.csv"):
            sys.exit("ensemble-report: %s is not a <row>_runs.csv file" % path)
        name = name[: -len("_runs.csv")]
        try:
            words = row_words(name)
        except ValueError as e:
            sys.exit("ensemble-report: %s" % e)
        runs = read_csv(path)
        if not runs:
            sys.exit("ensemble-report: %s has no runs" % path)
        rows.append((name, words, runs))
    rows.sort(key=lambda r: (RES_ORDER.index(r[1][0]) if r[1][0] in RES_ORDER else 9, r[1][2], r[1][1], r[1][3]))
    return rows


def figure(rows, fits, path):
    plt = pyplot()
    panels = [res for res in RES_ORDER if any(w[0] == res for _, w, _ in rows)]
    fig, axes = plt.subplots(1, len(panels), figsize=(6.0 * len(panels), 4.6), sharey=True, squeeze=False)
    colours = {}
    for ax, res in zip(axes[0], panels):
        for (name, words, runs), fit in zip(rows, fits):
            if words[0] != res:
                continue
            c = colours.setdefault(words[2], "C%d" % len(colours))
            style = "-" if words[1] == 0 else "--"
            v = np.array([float(r["v0"]) for r in runs])
            k = np.array([r["outcome"] == "fragment" for r in runs], float)
            speeds = np.unique(v)
            frac = [k[v == u].mean() for u in speeds]
            label = "%s, phi_sigma %g%s" % (words[2], words[1], ", R_c = h" if words[3] else "")
            if fit["v50"]:
                label += ": v50 %s [%s, %s]" % (fit["v50"], fit["v50_lo"], fit["v50_hi"])
                grid = np.linspace(speeds.min() - 1, speeds.max() + 1, 400)
                ax.plot(grid, ensemble.probability(grid, float(fit["v50"]), float(fit["width"])), style, color=c)
            ax.plot(speeds, frac, "o", color=c, label=label)
            jitter = 0.04 * (np.array([int(r["realisation"]) for r in runs]) - 2)
            between = np.array([r["outcome"] == "between" for r in runs])
            ax.plot(v[~between] + jitter[~between], k[~between] * 1.06 - 0.03, "|", color=c, ms=9)
            ax.plot(v[between] + jitter[between], np.full(between.sum(), -0.03), "o", mfc="none", color=c, ms=5)
        ax.axvspan(11.5, 12.5, color="tab:red", alpha=0.15, label="paper's threshold")
        ax.set_xlabel("impact speed v0 [m/s]")
        ax.set_title("%s resolution" % res)
        ax.legend(fontsize=7, loc="center right")
    axes[0][0].set_ylabel("P(fragment): m1/m_tot <= 0.8")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    ap.add_argument("runs", nargs="+")
    args = ap.parse_args()
    rows = load(args.runs)
    fits = [ensemble.summarise(runs) for _, _, runs in rows]
    lines = [{"row": name, "resolution": w[0], "phi_sigma": "%g" % w[1], "clump_radius": w[3], "label": w[2], **f}
             for (name, w, _), f in zip(rows, fits)]
    write_csv(args.out, lines)
    figure(rows, fits, args.figure)


if __name__ == "__main__":
    sys.exit(main())
