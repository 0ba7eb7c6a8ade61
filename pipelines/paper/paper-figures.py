#!/usr/bin/python3
"""The figures of a paper sweep (Geretshauser, Speith & Kley 2011, Figs. 1-9).

Reads the run digests of pipelines/paper.mk (pipelines/paper/run-digest.py: fourpop's
results with the fof catalogue, the initial and final filling factors and the
final view of each run, committed under OUT/runs/) and writes
OUT/fig1.png ... OUT/fig9.png and OUT/figures.md (a note per figure: what the
paper's figure shows and what ours shows; pipelines/paper/paper-tables.py puts it into
OUT/README.md).

  paper-figures.py --paper pipelines/paper/paper_values.csv --out docs/paper --res full --runs docs/paper/runs/*.h5
"""
import argparse
import math
import os
import sys
import warnings

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.paper import M_PROJECTILE as PAPER_MP, M_TARGET as PAPER_MT, paper_values  # noqa: E402
from dustsph.plot import pyplot  # noqa: E402

plt = pyplot()

POPS = [("m1", "E1", "largest (1)"), ("m2", "E2", "second (2)"), ("m_pw", "E_pw", "power law (pw)"),
        ("m_sr", "E_sr", "sub-resolution (sr)")]
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"]


def read_digest(path):
    """A run digest: fourpop's attributes, the power-law curve, and the name's sigma, v0, seed."""
    d = dustsph.read_digest(path)
    r = dict(d.attrs)
    pl = d["power_law"]
    for k in ("x", "y", "y_fit"):
        r["pl_" + k] = pl[k] if k in pl else np.array([])
    sigma, v, seed = dustsph.run_name_values(r["run"])
    r.update(sigma=sigma, v=v, seed=seed, dir=path, digest=d)
    return r


def read_group(r, group):
    """Every dataset and attribute of one group of a run's digest."""
    return r["digest"].group(group).flat()


def panel_grid(n):
    cols = min(3, n)
    rows = int(math.ceil(n / cols))
    return rows, cols


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--paper", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--res", default="quarter")
    a = ap.parse_args()
    warnings.filterwarnings("ignore", message="All-NaN")
    os.makedirs(a.out, exist_ok=True)
    paper = paper_values(a.paper)

    runs = [read_digest(p) for p in a.runs]
    if not runs:
        print("paper-figures: no complete run, no figures")
        with open(os.path.join(a.out, "figures.md"), "w") as fh:
            fh.write("## The figures\n\nNo run of the sweep is complete yet.\n")
        return 0
    sigmas = sorted({r["sigma"] for r in runs})
    vels = sorted({r["v"] for r in runs})
    first = {}
    for r in sorted(runs, key=lambda r: r["seed"]):
        first.setdefault((r["sigma"], r["v"]), r)
    m_tot = runs[0]["m_target"] + runs[0]["m_projectile"]
    m_p = runs[0]["m_projectile"]
    notes = {}
    res = a.res

    def stat(q, s, v):
        x = np.array([float(r[q]) for r in runs if r["sigma"] == s and r["v"] == v])
        x = x[np.isfinite(x)]
        if not len(x):
            return math.nan, math.nan
        return float(x.mean()), float(x.std(ddof=1)) if len(x) > 1 else 0.0

    # --- Fig. 1: the initial filling-factor distributions (binned and cumulative)
    v_ref = vels[0]
    ref_sigmas = [s for s in sigmas if (s, v_ref) in first]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    widths = []
    for i, s in enumerate(ref_sigmas):
        ini = read_group(first[(s, v_ref)], "initial")
        fine, counts = ini["phi_edges"], ini["phi_counts"].astype(float)
        centres = 0.5 * (fine[1:] + fine[:-1])
        n_all = counts.sum()
        mean = (counts * centres).sum() / n_all
        widths.append((s, float(np.sqrt((counts * (centres - mean) ** 2).sum() / n_all))))
        bins = np.linspace(0.15, 0.55, 81)
        h, e = np.histogram(centres, bins=bins, weights=counts)
        ax1.step(0.5 * (e[1:] + e[:-1]), h / n_all, where="mid", label="phi_sigma = %g" % s)
        ax2.step(fine[1:], np.cumsum(counts) / n_all, where="post", label="phi_sigma = %g" % s)
    ax1.set_ylabel("fraction of particles per bin")
    ax1.set_yscale("log")
    ax1.legend(fontsize=8)
    ax2.set_xlim(0.15, 0.55)
    ax2.set_xlabel("filling factor phi")
    ax2.set_ylabel("cumulative fraction")
    fig.suptitle("Fig. 1: initial filling factors, target and projectile (%s resolution)" % res, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig1.png"), dpi=110)
    plt.close(fig)
    notes[1] = ("**Fig. 1** (initial filling-factor distribution). The paper: binned and cumulative n(phi) of "
                "the clumpy bodies, Gaussians around phi_i = 0.35 that widen with phi_sigma. Ours: the same "
                "for the collide inputs of the v0 = %g runs (seed 1); the standard deviation of phi over the "
                "particles is %s." % (v_ref, ", ".join("%.4f (phi_sigma %g)" % (w, s) for s, w in widths)))

    # --- Fig. 2: the target interior, a slice through the centre containing the impact axis
    rows, cols = panel_grid(len(ref_sigmas))
    fig, axs = plt.subplots(rows, cols, figsize=(max(6.5, 3.3 * cols), 3.2 * rows + 0.5), squeeze=False)
    for ax, s in zip(axs.flat, ref_sigmas):
        sl = read_group(first[(s, v_ref)], "initial/slice")
        dx = sl["dx"]
        sc = ax.scatter(sl["along"], sl["across"], c=sl["phi"], marker="s",
                        s=(0.9 * 3.0 * 72 * dx / max(1e-9, np.ptp(sl["along"]) + dx)) ** 2,
                        cmap="viridis", vmin=0.2, vmax=0.5, linewidths=0)
        ax.set_aspect("equal")
        ax.set_title("phi_sigma = %g" % s, fontsize=9)
        ax.set_xticks([]), ax.set_yticks([])
    for ax in list(axs.flat)[len(ref_sigmas):]:
        ax.axis("off")
    fig.colorbar(sc, ax=axs, shrink=0.8, label="filling factor phi")
    fig.suptitle("Fig. 2: target, central slice (impact axis horizontal), %s resolution" % res, fontsize=10)
    fig.savefig(os.path.join(a.out, "fig2.png"), dpi=110)
    plt.close(fig)
    notes[2] = ("**Fig. 2** (the targets coloured by phi). The paper: interior and exterior views of the six "
                "targets; the same clump pattern gains contrast with phi_sigma. Ours: the central lattice plane "
                "of each target (seed 1), coloured on one scale from phi = 0.2 to 0.5: the pattern is the same in "
                "every panel and its contrast grows.")

    # --- Fig. 3: final state of the lower-speed runs, coloured by fragment, along the impact direction
    fig, axs = plt.subplots(rows, cols, figsize=(max(6.5, 3.3 * cols), 3.3 * rows + 0.5), squeeze=False)
    nfrag = []
    for ax, s in zip(axs.flat, ref_sigmas):
        r = first[(s, v_ref)]
        view = read_group(r, "final/view")
        img, lim, sizes = view["fragment"], float(view["extent"]), view["fragment_n_particles"]
        cmap = plt.get_cmap("tab20")
        rgba = np.ones(img.shape + (4,))
        hit = img >= 0
        rgba[hit] = cmap(img[hit] % 20)
        single = np.zeros(img.shape, bool)
        single[hit] = sizes[img[hit]] == 1
        rgba[single] = (0.6, 0.6, 0.6, 1.0)
        ax.imshow(rgba, origin="lower", extent=(-lim, lim, -lim, lim), interpolation="nearest")
        counts = sizes
        ax.set_title("phi_sigma = %g: %d fragments\n(%.2f m across)" % (s, len(counts), 2 * lim), fontsize=8)
        ax.set_xticks([]), ax.set_yticks([])
        nfrag.append((s, len(counts), int((counts >= 2).sum()), r["outcome"], float(r["time"])))
    for ax in list(axs.flat)[len(ref_sigmas):]:
        ax.axis("off")
    fig.suptitle("Fig. 3: final state at v0 = %g m/s, seen along the impact direction (grey: single particles)"
                 % v_ref, fontsize=9)
    fig.subplots_adjust(top=0.84 if rows == 1 else 0.9)
    fig.savefig(os.path.join(a.out, "fig3.png"), dpi=110)
    plt.close(fig)
    notes[3] = ("**Fig. 3** (final state of the 10 m/s runs). The paper: seen along the impact direction, the bodies "
                "merge for phi_sigma <= 0.01 and the target breaks into ever smaller fragments from 0.02 on. Ours "
                "(seed 1, coloured by fof fragment): %s." %
                "; ".join("phi_sigma %g: %d fragments (%d of two or more particles), %s at t = %.3g s" % x for x in nfrag))

    # --- Figs. 4 and 5: stacked population masses / m_tot and energies / E_init
    def stacked(fig_no, kind, norm_text):
        fig, axs = plt.subplots(len(vels), 1, figsize=(6.5, 3.2 * len(vels)), squeeze=False)
        summary = []
        for ax, v in zip(axs[:, 0], vels):
            e_init = 0.5 * m_p * v * v
            norm = m_tot if kind == "m" else e_init
            # The paper's bars over the paper's own totals (238,238 + 51,477 particles of 1.2303e-5 kg).
            norm_p = PAPER_MT + PAPER_MP if kind == "m" else 0.5 * PAPER_MP * v * v
            xs = np.arange(len(sigmas))
            bottom_o = np.zeros(len(sigmas))
            bottom_p = np.zeros(len(sigmas))
            have = np.zeros(len(sigmas), dtype=bool)  # the runs that are complete
            for (mq, eq, name), colr in zip(POPS, COLOURS):
                q = mq if kind == "m" else eq
                ours = np.array([stat(q, s, v)[0] for s in sigmas]) / norm
                have |= ~np.isnan(ours)
                err = np.array([stat(q, s, v)[1] for s in sigmas]) / norm
                pap = np.array([paper.get((round(s, 6), round(v, 6)), {}).get(q, np.nan) for s in sigmas]) / norm_p
                ax.bar(xs - 0.2, ours, 0.38, bottom=bottom_o, color=colr, label=name,
                       yerr=err if np.any(err > 0) else None, capsize=2)
                ax.bar(xs + 0.2, np.nan_to_num(pap), 0.38, bottom=bottom_p, color=colr, alpha=0.35, hatch="//",
                       edgecolor=colr)
                bottom_o += np.nan_to_num(ours)
                bottom_p += np.nan_to_num(pap)
            # the sum at the smallest and the largest phi_sigma with a complete run
            done = [k for k in range(len(sigmas)) if have[k]]
            summary.append((v, [(sigmas[k], bottom_o[k]) for k in done[:1] + done[1:][-1:]]))
            ax.set_xticks(xs)
            ax.set_xticklabels(["%g" % s for s in sigmas])
            ax.set_ylabel(norm_text)
            ax.set_title("v0 = %g m/s (left bars: ours, hatched: the paper)" % v, fontsize=9)
        axs[-1, 0].set_xlabel("phi_sigma")
        axs[0, 0].legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig%d.png" % fig_no), dpi=110)
        plt.close(fig)
        return summary

    stacked(4, "m", "m / m_tot")
    m1_frac = {v: [stat("m1", s, v)[0] / m_tot for s in sigmas] for v in vels}
    notes[4] = ("**Fig. 4** (population masses). The paper: m1, m2, m_pw, m_sr stacked, over m_tot, against phi_sigma; "
                "m1 and m2 shrink and m_pw and m_sr grow with phi_sigma, at 10 m/s from phi_sigma = 0.02 on. "
                "Ours beside the paper's (hatched): m1 / m_tot = %s." %
                "; ".join("v0 %g: %s" % (v, ", ".join("–" if np.isnan(x) else "%.3f" % x for x in m1_frac[v]))
                          for v in vels))
    esum = stacked(5, "E", "E / E_init")
    notes[5] = ("**Fig. 5** (population energies). The paper: E1, E2, E_pw, E_sr over E_init = m_p v0^2 / 2, stacked; "
                "the sum grows with phi_sigma, the sub-resolution share most. Ours beside the paper's (hatched): "
                "E_tot / E_init %s." % "; ".join(
                    "at v0 %g: %s" % (v, " to ".join("%.3f (phi_sigma %g)" % (e, s) for s, e in ends) if ends else "no run")
                    for v, ends in esum))

    # --- Fig. 6: cumulative mass against the fragments' mean filling factor, with the
    # paper's mark: "in most cases more than 85 % of the fragment mass" at phi >~ 0.42
    # (Sect. 4.3), i.e. the curve at phi = 0.42 at or below 0.15.
    fig, axs = plt.subplots(len(vels), 1, figsize=(6, 3.2 * len(vels)), squeeze=False)
    med = []
    for ax, v in zip(axs[:, 0], vels):
        for s in sigmas:
            if (s, v) not in first:
                continue
            r = first[(s, v)]
            fr = read_group(r, "fragments")
            m, ph = fr["mass"], fr["mean_filling_factor"]
            o = np.argsort(ph)
            cum = np.cumsum(m[o]) / m.sum()
            ax.step(np.r_[ph[o][0], ph[o]], np.r_[0.0, cum], where="post", label="phi_sigma = %g" % s)
            fin = read_group(r, "final")
            centres = 0.5 * (fin["phi_edges"][1:] + fin["phi_edges"][:-1])
            above_p = fin["phi_mass"][centres >= 0.42].sum() / fin["phi_mass"].sum()
            med.append((s, v, float(ph[o][np.searchsorted(cum, 0.5)]), float(m[ph >= 0.42].sum() / m.sum()),
                        float(above_p)))
        ax.axvline(0.35, color="k", lw=0.6, ls=":")
        ax.axvline(0.42, color="r", lw=0.8, ls="--")
        ax.axhline(0.15, color="r", lw=0.8, ls="--")
        ax.set_xlim(0.2, 0.65)
        ax.set_ylim(0, 1.02)
        ax.set_ylabel("m_cum / m_tot")
        ax.set_title("v0 = %g m/s (dotted: phi_i = 0.35; red: the paper's > 85 %% of the mass at phi >= 0.42)" % v,
                     fontsize=8)
    axs[-1, 0].set_xlabel("mean filling factor of the fragment")
    axs[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig6.png"), dpi=110)
    plt.close(fig)
    notes[6] = ("**Fig. 6** (cumulative mass over the fragments' mean filling factor). The paper: the curves lie well "
                "above phi_i = 0.35, and in most cases more than 85 %% of the fragment mass is in fragments of "
                "phi >~ 0.42 (red lines: a curve passing below their crossing meets it). Ours (seed 1): mass-median "
                "fragment filling factor; the mass fraction in fragments of mean phi >= 0.42; the mass fraction of "
                "particles at phi >= 0.42 (the fragment mean hides the spread inside a body): %s." %
                "; ".join("phi_sigma %g, v0 %g: %.3f, %.2f, %.2f" % x for x in med))

    # --- Fig. 7: the power-law population, m_cum / m_pw against m_f / m_pw, with the fits
    fig, axs = plt.subplots(len(vels), 1, figsize=(6, 3.4 * len(vels)), squeeze=False)
    fits = []
    for ax, v in zip(axs[:, 0], vels):
        any_curve = False
        for i, s in enumerate(sigmas):
            if (s, v) not in first:
                continue
            r = first[(s, v)]
            x, y, yf = r["pl_x"], r["pl_y"], r["pl_y_fit"]
            colr = "C%d" % i
            if len(x):
                ax.loglog(x, y, "o", ms=3, color=colr, label="phi_sigma = %g (%d points)" % (s, len(x)))
                any_curve = True
            if len(x) and np.all(np.isfinite(yf)):
                ax.loglog(x, yf, "-", color=colr, lw=1)
            fits.append((s, v, len(x), r["kappa"]))
        if not any_curve:
            ax.text(0.5, 0.5, "no power-law population", ha="center", transform=ax.transAxes)
        else:
            ax.legend(fontsize=7)
        ax.set_ylabel("m_cum / m_pw")
        ax.set_title("v0 = %g m/s (points: fourpop's distribution; lines: the fit (x / mu)^kappa)" % v, fontsize=9)
    axs[-1, 0].set_xlabel("m_f / m_pw")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig7.png"), dpi=110)
    plt.close(fig)
    notes[7] = ("**Fig. 7** (cumulative mass of the power-law population). The paper: log-log curves with a kink; "
                "the largest member and the slope fall with phi_sigma, slopes are shallower at 12.5 m/s. Ours "
                "(seed 1; fourpop's /power_law/x, y and y_fit): distinct pw masses per run %s." %
                ", ".join("%d (phi_sigma %g, v0 %g)" % (n, s, v) for s, v, n, _ in fits))

    # --- Figs. 8 and 9: kappa and mu against phi_sigma, with the fit errors
    for fig_no, q, label in ((8, "kappa", "kappa"), (9, "mu", "mu = m_f,max / m_pw")):
        fig, ax = plt.subplots(figsize=(6, 3.8))
        txt = []
        for i, v in enumerate(vels):
            ys, es = [], []
            for s in sigmas:
                mean, sd = stat(q, s, v)
                fe = stat(q + "_err", s, v)[0]
                ys.append(mean)
                es.append(math.hypot(fe, sd) if math.isfinite(fe) else math.nan)
            ax.errorbar(np.array(sigmas) - 0.001 + 0.002 * i, ys, yerr=np.nan_to_num(np.array(es, float)), fmt="o-", color="C%d" % i, capsize=3,
                        label="ours, v0 = %g m/s" % v)
            pk = [paper.get((round(s, 6), round(v, 6)), {}) for s in sigmas]
            py = np.array([p.get(q, np.nan) for p in pk])
            pe = np.array([p.get(q + "_err", np.nan) for p in pk])
            pe = np.nan_to_num(pe)
            if not np.any(np.isfinite(py)):
                pass
            elif q == "mu":
                shown = py <= 1.0
                ax.errorbar(np.array(sigmas)[shown], py[shown], yerr=pe[shown], fmt="s--", color="C%d" % i,
                            mfc="none", capsize=3, label="paper, v0 = %g m/s" % v)
            else:
                ax.errorbar(sigmas, py, yerr=pe, fmt="s--", color="C%d" % i, mfc="none", capsize=3,
                            label="paper, v0 = %g m/s" % v)
            txt.append("v0 %g: %s" % (v, ", ".join("–" if not math.isfinite(y) else "%.3g" % y for y in ys)))
        if all(t.endswith(", ".join(["–"] * len(sigmas))) for t in txt):
            ax.text(0.5, 0.06, "ours: no power-law fit in any run (fewer than 3 distinct pw masses)",
                    ha="center", transform=ax.transAxes, fontsize=8)
        ax.set_xlabel("phi_sigma")
        ax.set_ylabel(label)
        if q == "kappa":
            ax.set_yscale("log")
        ax.legend(fontsize=7)
        ax.set_title("Fig. %d: %s of the power-law fit (%s resolution)" % (fig_no, q, res), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig%d.png" % fig_no), dpi=110)
        plt.close(fig)
        if q == "kappa":
            notes[8] = ("**Fig. 8** (kappa). The paper: kappa falls slightly with phi_sigma at both speeds, lower at "
                        "12.5 m/s for phi_sigma >= 0.02 (3.88 for the homogeneous 12.5 m/s run, few fragments). "
                        "Ours (error bars: the fit's standard error, combined with the spread over the patterns "
                        "when there are several; – no fit): %s." % "; ".join(txt))
        else:
            notes[9] = ("**Fig. 9** (mu). The paper: mu first rises (maximum near phi_sigma 0.02 at 10 m/s, 0.01 at "
                        "12.5 m/s), then falls; its printed 40.10 at phi_sigma 0.05, 10 m/s is left out of the plot "
                        "(mu <= 1 by definition). Ours: %s." % "; ".join(txt))

    with open(os.path.join(a.out, "figures.md"), "w") as fh:
        fh.write("## The figures\n\n")
        for k in sorted(notes):
            fh.write("![Fig. %d](fig%d.png)\n\n%s\n\n" % (k, k, notes[k]))
    print("paper-figures: fig1.png ... fig9.png, figures.md -> %s" % a.out)


if __name__ == "__main__":
    sys.exit(main())
