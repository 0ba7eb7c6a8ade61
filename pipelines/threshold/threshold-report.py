#!/usr/bin/python3
"""The threshold report: docs/outcome/threshold.md and its figure.

Reads the committed tables of `make threshold`, so that the page can be
rebuilt without the run folders: the default model's rows (threshold.csv),
every candidate's row (threshold_candidates.csv), every run of every row
(threshold_runs.csv, its first column the row's folder name
<res>_s<phi_sigma>_<variant>) and each row's bodies (threshold_bodies.csv:
the kinetic energy of the centre-of-mass motion and of the whole at a
reference speed, from the row's start file; exact where a body's particles
share one velocity, within 1e-3 J with lattice.velocity_noise). Writes a
Markdown page with the ensembles' section (with --ensemble: the threshold
as a probability, pipelines/ensemble/ensemble-report.py), the bisected
thresholds, every run beside them (m1/m_tot, N_pw,
N_sr, E_tot and the kinetic energy left over the centre-of-mass motion), a
figure of m1/m_tot against the impact speed, and the notes file after them.
A row without runs, or a run without its row or its bodies, is an error.

usage: threshold-report.py --out docs/outcome/threshold.md --figure F.png
                           --notes pipelines/threshold_notes.md --default threshold.csv
                           --candidates threshold_candidates.csv --runs threshold_runs.csv
                           --bodies threshold_bodies.csv
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.paper import THRESHOLD_TEXT as PAPER  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import read_csv  # noqa: E402

plt = pyplot()
RES_ORDER = ("quarter", "half", "full", "fine")


def row_name(th):
    """The folder name of a threshold row: <res>_s<phi_sigma>_<variant>."""
    return "%s_s%g_%s" % (th["resolution"], float(th["phi_sigma"]), th["label"])


def load(args):
    """[(name, threshold row, its runs)] in the order of the runs table (the folder names sorted)."""
    # threshold.csv holds the default model's rows, without a label column.
    rows = {row_name(th): th for th in ({**t, "label": "default"} for t in read_csv(args.default))}
    rows.update({row_name(th): th for th in read_csv(args.candidates)})
    bodies = {b["row"]: b for b in read_csv(args.bodies)}
    runs = {}
    for r in read_csv(args.runs):
        for table, names in (("threshold row", rows), ("bodies", bodies)):
            if r["run"] not in names:
                sys.exit("threshold-report: the run %s at %s m/s has no %s" % (r["run"], r["v0"], table))
        b = bodies[r["run"]]
        scale = (float(r["v0"]) / float(b["v_ref"])) ** 2  # both energies are v^2 times the reference's
        ecom, e0 = float(b["E_com_ref"]) * scale, float(b["E_0_ref"]) * scale
        r["E_left"] = float(r["E_tot"]) - ecom
        r["E_left_frac"] = r["E_left"] / (e0 - ecom)
        runs.setdefault(r["run"], []).append(r)
    missing = sorted(set(rows) - set(runs))
    if missing:
        sys.exit("threshold-report: no runs for the rows " + ", ".join(missing))
    return [(name, rows[name], sorted(rr, key=lambda r: float(r["v0"]))) for name, rr in runs.items()]


def fmt_interval(lo, hi):
    """[lo, hi] of a 68 % interval, with > or < where it is open."""
    if lo == "-inf" and hi == "inf":
        return "none"
    if hi == "inf":
        return "> %s" % lo
    if lo == "-inf":
        return "< %s" % hi
    return "[%s, %s]" % (lo, hi)


def ensemble_section(fits_path, figure, notes, out_dir):
    """The ensembles' section: the figure, the v50 table, the notes, every run
    (from docs/outcome/ensemble/<row>_runs.csv beside the fits)."""
    fits = read_csv(fits_path)
    runs_dir = os.path.join(os.path.dirname(fits_path), "ensemble")
    out = ["## The threshold as a probability", "",
           "The project's threshold: for each row (resolution, phi_sigma, clump radius, formulation) "
           "`make ensemble` (pipelines/ensemble.mk, pipelines/ensemble/ensemble.py) runs several realisations at "
           "each speed: clumpy bodies with the clump patterns clumps.seed = 1, 2, 3, homogeneous ones with random "
           "particle velocities of 1e-6 v0 rms seeded the same way (a perturbation at the level of rounding). "
           "A run fragments when m1/m_tot <= 0.8 at its end; runs between 0.8 and 0.95 count as not fragmented "
           "and are shown as such. P(fragment | v) = 1/(1 + exp(-(v - v50)/s)) is fitted by maximum likelihood "
           "(python/dustsph/ensemble.py); v50 and the width w = v84 - v16 are given with their 68 % "
           "profile-likelihood intervals (> or < where the runs do not bracket it; a width interval from 0 "
           "where every run below a speed sticks and every run above fragments). R_c = h: clumps of the radius "
           "of the resolution's smoothing length (19.5 mm at half resolution, 3.75 dx), where the paper's "
           "9.75 mm would be 1.9 dx and no clump would be resolved. The bisection rows below place the speeds.", "",
           "![P(fragment) against the impact speed](%s)" % os.path.relpath(figure, out_dir), "",
           "| row | resolution | phi_sigma | R_c | formulation | runs (fragment, between) | speeds [m/s] | "
           "v50 [m/s] | 68 % interval | width [m/s] | its interval | t_end [s] | latest break-up [s] | "
           "largest change of m1/m_tot, last 0.05 s | largest mass fraction at phi >= phi_max | collide |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for f in fits:
        out.append("| %s | %s | %s | %s | %s | %s (%s, %s) | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            f["row"], f["resolution"], f["phi_sigma"], "h" if f["clump_radius"] == "h" else
            ("–" if f["phi_sigma"] == "0" else "scene's"), f["label"], f["n"], f["n_fragment"], f["n_between"],
            f["speeds"], f["v50"] or "–", fmt_interval(f["v50_lo"], f["v50_hi"]), f["width"] or "–",
            "[%s, %s]" % (f["width_lo"], f["width_hi"]), f["t_end"], f["t_breakup_max"] or "–", f["m1_change_max"],
            f["f_above_phi_max_max"], f["collide_version"]))
    if notes:
        with open(notes) as fh:
            out += ["", fh.read().rstrip()]
    out += ["", "### Every run of the ensembles", "",
            "t_breakup: the first census (every 0.01 s) at which the largest fragment holds at most 0.8 of the "
            "mass; change: |m1/m_tot| of the census over the run's last 0.05 s; phi >= phi_max: the mass "
            "fraction there at the end, where Sigma is infinite.", "",
            "| row | v0 [m/s] | realisation | m1/m_tot | m2/m_tot | N_pw | N_sr | outcome | t_end [s] | "
            "t_breakup [s] | change | phi >= phi_max | max phi | wall [s] | threads |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for f in fits:
        for r in read_csv(os.path.join(runs_dir, f["row"] + "_runs.csv")):
            out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                f["row"], r["v0"], r["realisation"], r["m1_over_mtot"], r["m2_over_mtot"], r["N_pw"], r["N_sr"],
                r["outcome"], r["t_end"], r["t_breakup"] or "–", r["m1_change_last"], r["f_above_phi_max"],
                r["phi_max_end"], r["wall_s"], r["threads"]))
    return out + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    ap.add_argument("--notes")
    for table in ("default", "candidates", "runs", "bodies"):
        ap.add_argument("--" + table, required=True)
    ap.add_argument("--ensemble", help="the ensembles' fits (docs/outcome/ensemble.csv), their runs beside them")
    ap.add_argument("--ensemble-figure", help="the ensembles' figure (ensemble-report.py)")
    ap.add_argument("--ensemble-notes", help="the notes on the ensembles, after their table")
    args = ap.parse_args()
    data = load(args)

    panels = [res for res in RES_ORDER if any(th["resolution"] == res for _, th, _ in data)]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.3 * len(panels), 4.5), sharey=True, squeeze=False)
    axes = axes[0]
    for ax, res in zip(axes, panels):
        for name, th, runs in data:
            if th["resolution"] != res:
                continue
            ax.plot([float(r["v0"]) for r in runs], [float(r["m1_over_mtot"]) for r in runs], "o-",
                    label="%s (phi_sigma %s)" % (th["label"], th["phi_sigma"]))
        ax.axhspan(0.8, 0.95, color="0.9")
        ax.axvspan(11.5, 12.5, color="tab:red", alpha=0.2, label="paper's threshold")
        ax.set_xlabel("impact speed v0 [m/s]")
        if res in ("full", "fine"):  # few runs: show the paper's speeds around them
            lo, hi = ax.get_xlim()
            ax.set_xlim(min(lo, 9.0), max(hi, 14.0))
        ax.set_title("%s resolution" % res)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("m1 / m_tot at the end of the run")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.figure)), exist_ok=True)
    fig.savefig(args.figure, dpi=90)

    out = ["# The fragmentation threshold of the model", "",
           "Made by `make threshold` (pipelines/threshold.mk, pipelines/threshold/threshold.py, this page by "
           "pipelines/threshold/threshold-report.py). Homogeneous bodies of the paper's scene, head-on; a run sticks "
           "when m1/m_tot >= 0.95 and fragments when m1/m_tot <= 0.80; v_stick is the highest speed "
           "found to stick, v_frag the lowest found to fragment, bisected on a 1 m/s grid "
           "(5 m/s for the half-resolution viscosity row, with a run at 12.5 m/s besides, and for the gradient correction). Runs end at 0.5 s (quarter), "
           "0.2 s (half) and 0.3 s (full, where the row is bracketed by runs at 10 and 12.5 m/s: "
           "pipelines/threshold/threshold-row.py, and fine, dx = 2.0 mm, h = 7.5 mm, finer than the paper's, "
           "bracketed the same way by runs at 10 and 11 m/s). " + PAPER + ".", "",
           "![m1/m_tot against the impact speed](%s)" % os.path.relpath(args.figure, os.path.dirname(args.out)), "",
           ] + (ensemble_section(args.ensemble, args.ensemble_figure, args.ensemble_notes, os.path.dirname(args.out))
                if args.ensemble else []) + [
           "## Thresholds of the bisection", "",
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
