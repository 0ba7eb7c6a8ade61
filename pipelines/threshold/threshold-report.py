#!/usr/bin/python3
"""The threshold report: docs/outcome/threshold.md and its figure.

Reads the bisections of `make threshold` (one directory a resolution,
phi_sigma and variant, each with threshold.csv and runs.csv), writes a
Markdown page with the thresholds, every run beside them (m1/m_tot, N_pw,
N_sr, E_tot and the kinetic energy left over the centre-of-mass motion), a
figure of m1/m_tot against the impact speed, and the notes file after them.

usage: threshold-report.py --out docs/outcome/threshold.md --figure F.png
                           --notes pipelines/threshold_notes.md DIR...
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import THRESHOLD_TEXT as PAPER  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import read_csv  # noqa: E402

plt = pyplot()


def e_com(grid):
    """Kinetic energy of the centre-of-mass motion and the whole [J]: what a merged body keeps."""
    p = dustsph.read_particles(grid, ("mass", "velocity"))
    return dustsph.bulk_energy(p["mass"], p["velocity"])


def load(d):
    th = read_csv(os.path.join(d, "threshold.csv"))[0]
    runs = []
    for name in os.listdir(d):
        rf = os.path.join(d, name, "row.csv")
        if not os.path.exists(rf):
            continue
        r = read_csv(rf)[0]
        ecom, e0 = e_com(os.path.join(d, name, "grid.h5"))
        r["E_left"] = float(r["E_tot"]) - ecom
        r["E_left_frac"] = r["E_left"] / (e0 - ecom)
        runs.append(r)
    runs.sort(key=lambda r: float(r["v0"]))
    return th, runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    ap.add_argument("--notes")
    ap.add_argument("dirs", nargs="+")
    args = ap.parse_args()
    data = [(os.path.basename(d.rstrip("/")), *load(d)) for d in args.dirs]

    fig, axes = plt.subplots(1, 3, figsize=(16, 4.5), sharey=True)
    for ax, res in zip(axes, ("quarter", "half", "full")):
        for name, th, runs in data:
            if th["resolution"] != res:
                continue
            ax.plot([float(r["v0"]) for r in runs], [float(r["m1_over_mtot"]) for r in runs], "o-",
                    label="%s (phi_sigma %s)" % (th["label"], th["phi_sigma"]))
        ax.axhspan(0.8, 0.95, color="0.9")
        ax.axvspan(11.5, 12.5, color="tab:red", alpha=0.2, label="paper's threshold")
        ax.set_xlabel("impact speed v0 [m/s]")
        if res == "full":  # few runs: show the paper's speeds around them
            lo, hi = ax.get_xlim()
            ax.set_xlim(min(lo, 9.0), max(hi, 14.0))
        ax.set_title("%s resolution" % res)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("m1 / m_tot at the end of the run")
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.figure), exist_ok=True)
    fig.savefig(args.figure, dpi=90)

    out = ["# The fragmentation threshold of the model", "",
           "Made by `make threshold` (pipelines/threshold.mk, pipelines/threshold/threshold.py, this page by "
           "pipelines/threshold/threshold-report.py). Homogeneous bodies of the paper's scene, head-on; a run sticks "
           "when m1/m_tot >= 0.95 and fragments when m1/m_tot <= 0.80; v_stick is the highest speed "
           "found to stick, v_frag the lowest found to fragment, bisected on a 1 m/s grid "
           "(5 m/s for the half-resolution viscosity row, with a run at 12.5 m/s besides, and for the gradient correction). Runs end at 0.5 s (quarter), "
           "0.2 s (half) and 0.3 s (full, where the row is bracketed by runs at 10 and 12.5 m/s: "
           "pipelines/threshold/threshold-row.py). " + PAPER + ".", "",
           "![m1/m_tot against the impact speed](%s)" % os.path.relpath(args.figure, os.path.dirname(args.out)), "",
           "## Thresholds", "",
           "| resolution | phi_sigma | variant | v_stick [m/s] | v_frag [m/s] | runs |", "|---|---|---|---|---|---|"]
    for name, th, runs in data:
        out.append("| %s | %s | %s | %s | %s | %d |" % (th["resolution"], th["phi_sigma"], th["label"], th["v_stick"],
                                                  th["v_frag"], len(runs)))
    out += ["", "## Every run", "",
            "E_left is E_tot less the kinetic energy of the centre-of-mass motion (what a merged body "
            "keeps), and its fraction of the energy available in the centre-of-mass frame. The paper's "
            "homogeneous runs leave 0.18 J (0.7 %) at 10 m/s and 0.99 J (2.4 %) at 12.5 m/s.", "",
            "| run | v0 [m/s] | m1/m_tot | m2/m_tot | N_pw | N_sr | E_tot [J] | E_left [J] | E_left fraction | wall [s] | threads | collide |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, th, runs in data:
        for r in runs:
            out.append("| %s | %s | %s | %s | %s | %s | %s | %.3f | %.4f | %s | %s | %s |" % (
                name, r["v0"], r["m1_over_mtot"], r["m2_over_mtot"], r["N_pw"], r["N_sr"], r["E_tot"], r["E_left"],
                r["E_left_frac"], r["wall_s"], r.get("threads", ""), r.get("collide_version", "")))
    if args.notes:
        with open(args.notes) as f:
            out += ["", f.read().rstrip()]
    tmp = args.out + ".part"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, args.out)


if __name__ == "__main__":
    sys.exit(main())
