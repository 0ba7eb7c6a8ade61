#!/usr/bin/python3
"""Report of `make -C pipelines outcome`: m1/m_tot and N_pw against the end
time for each resolution, speed and variant, beside the paper's values for
homogeneous bodies (Table 2: m1 = 3.56 of 3.56 kg at 10 m/s, 1.92 kg at
12.5 m/s, i.e. m1/m_tot = 1.00 and 0.54)."""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.paper import HOMOGENEOUS as PAPER  # noqa: E402  (m1/m_tot, N_pw: Table 2, phi_sigma = 0)
from dustsph.plot import pyplot  # noqa: E402
from dustsph.tables import read_csv as load  # noqa: E402

plt = pyplot()
VARIANTS = [
    ("default", "the default of its collide version (docs/collide.md): support h, alpha = 1, beta = 2, the paper's limiter, "
                "plastic update once a step; since 338f0cf with Balsara's switch of the viscosity, before it without"),
    ("noswitch", "the viscosity everywhere (sph.av_switch = none), the default before 338f0cf"),
    ("avclassical", "alpha = beta = 0.5 (the classical alpha = 1, beta = 2 for a kernel of support 2h)"),
    ("sqrtlimiter", "the square-root von Mises limiter f = Y/sqrt(3 J2) (radial return onto the yield surface)"),
    ("stageplastic", "phi0 and the limiter committed after the predictor as well as after the step"),
    ("support2h", "a cubic spline of support 2h with the paper's h: h doubled to 7.5 dx (~1,800 neighbours), "
                  "fof linking length with it"),
]


def cell(row, key, fmt):
    """A CSV value formatted, or a dash where an older CSV lacks the column."""
    return fmt % float(row[key]) if row.get(key) not in (None, "") else "-"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", required=True)
    ap.add_argument("--notes", help="Markdown appended after the summary table")
    ap.add_argument("--threshold", help="the default model's threshold (docs/outcome/threshold.csv), shown first")
    ap.add_argument("--preface", help="Markdown after the threshold table: the chosen default and its reasons")
    ap.add_argument("csvs", nargs="+")
    args = ap.parse_args()
    runs = {os.path.basename(os.path.dirname(c)): load(c) for c in args.csvs}

    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for label, rows in sorted(runs.items()):
        t = [float(r["time"]) for r in rows]
        axs[0].plot(t, [float(r["m1_over_mtot"]) for r in rows], marker="o", ms=3, label=label)
        axs[1].plot(t, [int(r["N_pw"]) for r in rows], marker="o", ms=3, label=label)
    axs[0].set_xlabel("end time t [s]"), axs[0].set_ylabel("m1 / m_tot")
    axs[1].set_xlabel("end time t [s]"), axs[1].set_ylabel("N_pw")
    for v, (m1, npw) in PAPER.items():
        axs[0].axhline(m1, ls=":", c="grey")
        axs[0].text(0, m1, "paper %s m/s" % v, fontsize=7, va="bottom")
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.figure), exist_ok=True)
    fig.savefig(args.figure, dpi=110)

    out = ["# The paper's outcome for homogeneous bodies, against resolution and end time", "",
           "Validation (f) of collide: target 0.10 m and projectile 0.06 m at phi_i = 0.35, head-on, "
           "phi_sigma = 0, at the resolutions listed (full: dx 2.6 mm, h 9.75 mm; half: 5.2 mm, 19.5 mm; "
           "quarter: 10.4 mm, 39 mm). Each snapshot of collide is analysed with fof (linking length h) and "
           "fourpop. The paper (Table 2) finds m1/m_tot = 1.00 at 10 m/s (sticking) and 0.54 at 12.5 m/s "
           "(fragmentation) at full resolution.", "",
           "Made by `make -C pipelines outcome` (variables OUT_RES, OUT_V, OUT_T_END, OUT_DT, OUT_VARIANTS). "
           "A run is named resolution_speed_variant; the variants of the choices of docs/model.md Sect. 8:", ""]
    out += ["- `%s`: %s" % v for v in VARIANTS]
    if args.threshold and os.path.exists(args.threshold):
        out += ["", "## The default model's threshold", "",
                "The highest speed that sticks (m1/m_tot >= 0.95) and the lowest that fragments (m1/m_tot <= 0.8), "
                "homogeneous and at phi_sigma 0.02 and 0.05 (clump seed 1), from "
                "[outcome/threshold.csv](outcome/threshold.csv) (`make threshold`):", "",
                "| resolution | phi_sigma | v_stick [m/s] | v_frag [m/s] |", "|---|---|---|---|"]
        out += ["| %s | %s | %s | %s |" % (r["resolution"], r["phi_sigma"], r["v_stick"], r["v_frag"])
                for r in load(args.threshold)]
        out += ["", "The paper: 11.5 to 12.5 m/s homogeneous (its companion paper's Fig. 4; Table 2: sticking at "
                "10 m/s, fragmentation at 12.5 m/s), 10 m/s or less from phi_sigma = 0.02 on."]
    if args.preface:
        with open(args.preface) as f:
            out += ["", f.read().rstrip()]
    out += ["", "**The model's threshold** (the highest speed that sticks and the lowest that fragments, bisected per "
            "resolution and per candidate formulation, with runs long enough for the pieces to separate) is in "
            "[outcome/threshold.md](outcome/threshold.md) and [outcome/threshold.csv](outcome/threshold.csv); it "
            "supersedes the fixed-speed comparison of the variants below, whose runs ended too early to see a slow "
            "break-up."]
    out += ["", "![m1/m_tot and N_pw against end time](figures/%s)" % os.path.basename(args.figure), "",
            "## Final state of each run", "",
            "f(phi >= 0.42) is the mass fraction at filling factor 0.42 or more (the paper's Fig. 6: more than 85 % "
            "of the mass of its fragments), phi_max the densest particle.", "",
            "| run | t_end [s] | m1/m_tot | paper | N_pw | paper | N_sr | f(phi >= 0.42) | phi_max | outcome |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for label, rows in sorted(runs.items()):
        v = label.split("_")[1][1:]
        r = rows[-1]
        pm, pn = PAPER.get(v, ("", ""))
        out.append("| %s | %.3f | %.3f | %s | %s | %s | %s | %s | %s | %s |" % (
            label, float(r["time"]), float(r["m1_over_mtot"]), pm, r["N_pw"], pn, r["N_sr"],
            cell(r, "f_phi_ge_042", "%.3f"), cell(r, "phi_max", "%.3f"), r["outcome"]))
    if args.notes:
        with open(args.notes) as f:
            out += ["", f.read().rstrip()]
    out += ["", "## Against end time", ""]
    for label, rows in sorted(runs.items()):
        out += ["### " + label, "",
                "| t [s] | m1/m_tot | m2/m_tot | N_pw | N_sr | E_tot [J] | f(phi >= 0.42) | phi_max | outcome |",
                "|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            out.append("| %.3f | %.4f | %.4f | %s | %s | %.3f | %s | %s | %s |" % (
                float(r["time"]), float(r["m1_over_mtot"]), float(r["m2_over_mtot"]), r["N_pw"], r["N_sr"],
                float(r["E_tot"]), cell(r, "f_phi_ge_042", "%.3f"), cell(r, "phi_max", "%.3f"), r["outcome"]))
        out.append("")
    tmp = args.out + ".part"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
