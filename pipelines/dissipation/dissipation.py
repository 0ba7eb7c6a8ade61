#!/usr/bin/python3
"""Where the impact energy goes, homogeneous against clumpy bodies.

For each run (a collide output with snapshots) and each of its snapshots:
  E_int    the kinetic energy in the centre-of-mass frame [J]
           (sum m |v - v_cm|^2 / 2; the motion left to pull the body apart)
  div, curl  the particle means of |div v| and |curl v| [1/s], from the raw
           SPH velocity gradient of docs/model.md Sect. 4 (cubic spline of
           support h, V_b = m_b / rho_b), as collide's Balsara pass sums them
  f_div    Balsara's factor f = |div v| / (|div v| + |curl v|) averaged with
           the weight |div v|, i.e. where the viscosity could act (collide's
           floor 1e-4 c/h, well under 1/s here, is left out)
  dV/V0    the volume change sum m/rho against the start (compaction < 0)
  yielded  the fraction of particles on the yield surface at that step
           (collide's /log/n_yielded, the logged step nearest in time)
and, at the end of the run, E_int from every logged step and m1/m_tot (fof
and fourpop on the final state). Writes a CSV and a Markdown table.

usage: dissipation.py --bin BIN --csv OUT.csv --md OUT.md [--notes TEXT.md] LABEL=RUNDIR ...
RUNDIR holds start.h5 (the collide input), final.h5 and final.snapNNN.h5.
"""
import argparse
import glob
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.physics import kinetic_energy_com as e_int  # noqa: E402
from dustsph.stages import populations  # noqa: E402
from dustsph.tables import write_csv  # noqa: E402


def velocity_gradient_measures(p):
    """Particle arrays of |div v| and |curl v| of one snapshot (dustsph.read_particles)."""
    h = float(p.attrs["smoothing_length"])
    x, v, m, rho = p["position"], p["velocity"], p["mass"], p["density"]
    vol = m / rho
    i, j = cKDTree(x).query_pairs(h, output_type="ndarray").T
    d = x[i] - x[j]
    r = np.linalg.norm(d, axis=1)
    q = r / h
    # the cubic spline of support h (docs/model.md Sect. 4, lib/core/kernel.hpp; Monaghan & Lattanzio 1985):
    # W = 8/(pi h^3) (1 - 6q^2 + 6q^3) for q <= 1/2, 8/(pi h^3) 2 (1 - q)^3 below 1; grad_a W_ab = F x_ab
    dwdq = np.where(q < 0.5, 18 * q**2 - 12 * q, -6 * (1 - q) ** 2) * 8 / (np.pi * h**3)
    F = dwdq / (h * r)
    u = v[i] - v[j]                       # v_ab
    udx = (u * d).sum(1)
    cr = np.cross(u, d)
    n = len(m)
    div = np.zeros(n)                     # div v_a = -sum_b V_b F_ab v_ab . x_ab (symmetric in a, b)
    np.add.at(div, i, -vol[j] * F * udx)
    np.add.at(div, j, -vol[i] * F * udx)
    curl = np.zeros((n, 3))               # curl v_a = sum_b V_b F_ab v_ab x x_ab (symmetric too)
    for k in range(3):
        np.add.at(curl[:, k], i, vol[j] * F * cr[:, k])
        np.add.at(curl[:, k], j, vol[i] * F * cr[:, k])
    return np.abs(div), np.linalg.norm(curl, axis=1)


LEDGER = [("E_el", "elastic_energy"), ("W_visc", "work_viscosity"), ("W_comp", "work_plastic_compaction"),
          ("W_tens", "work_plastic_tension"), ("W_shear", "work_plastic_shear"), ("W_g", "work_shear_modulus")]
LEDGER_KEYS = tuple(k for _, k in LEDGER) + ("energy_error", "energy_discretisation", "energy_error_integration")


def snapshot_row(label, path, vol0, log):
    p = dustsph.read_particles(path, ("position", "velocity", "mass", "density"))
    t = float(p.attrs["time"])
    m, v, rho = p["mass"], p["velocity"], p["density"]
    adiv, acurl = velocity_gradient_measures(p)
    fb = adiv / np.maximum(adiv + acurl, 1e-300)
    k = int(np.argmin(np.abs(log["time"] - t)))
    row = {"run": label, "time": "%.4g" % t, "E_int": "%.4g" % e_int(m, v),
           "mean_div": "%.4g" % adiv.mean(), "mean_curl": "%.4g" % acurl.mean(),
           "f_div": "%.3f" % ((fb * adiv).sum() / adiv.sum()),
           "dV_over_V0": "%.4f" % ((m / rho).sum() / vol0 - 1),
           "yielded": "%.3f" % (log["n_yielded"][k] / len(m))}
    # collide's energy ledger (docs/collide.md) at the snapshot's time [J],
    # interpolated between the log's rows; the residual in % of E_kin(0).
    for col, key in LEDGER:
        if key in log:
            row[col] = "%.4g" % np.interp(t, log["time"], log[key])
    if "energy_error" in log:
        row["residual_pct"] = "%.2f" % (100 * np.interp(t, log["time"], log["energy_error"]))
    # its split, where collide books it: the discretisation's share and the
    # time integration's, in % of E_kin(0) ("-" for an earlier collide)
    row["discretisation_pct"], row["integration_pct"] = "-", "-"
    if "energy_discretisation" in log:
        e0 = log["kinetic_energy"][0] + log["elastic_energy"][0]
        row["discretisation_pct"] = "%.2f" % (100 * np.interp(t, log["time"], log["energy_discretisation"]) / e0)
        row["integration_pct"] = "%.3f" % (100 * np.interp(t, log["time"], log["energy_error_integration"]))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--md", required=True)
    ap.add_argument("--notes", help="Markdown put before the tables (the page's text)")
    ap.add_argument("runs", nargs="+", help="LABEL=RUNDIR")
    a = ap.parse_args()
    rows, ends = [], []
    for spec in a.runs:
        label, run = spec.split("=", 1)
        start = dustsph.read_particles(os.path.join(run, "start.h5"), ("mass", "density"))
        vol0 = (start["mass"] / start["density"]).sum()
        final = os.path.join(run, "final.h5")
        g = dustsph.read_log(final)
        log = {k: g[k] for k in ("time", "kinetic_energy", "momentum", "n_yielded") + LEDGER_KEYS if k in g}
        mtot = dustsph.read_particles(final, ("mass",))["mass"].sum()
        version = dustsph.collide_version(dustsph.read_provenance(final))
        for s in sorted(glob.glob(os.path.join(run, "final.snap[0-9][0-9][0-9].h5"))) + [os.path.join(run, "final.h5")]:
            rows.append(snapshot_row(label, s, vol0, log))
        pcm = np.linalg.norm(log["momentum"], axis=1) if np.ndim(log["momentum"]) == 2 else np.abs(log["momentum"])
        eint_log = log["kinetic_energy"] - pcm**2 / (2 * mtot)
        pop = populations(a.bin, os.path.join(run, "final.h5"), run)
        ends.append((label, log["time"], eint_log, pop["m1"] / pop["m_tot"], int(pop["N_pw"]), int(pop["N_sr"]),
                     version))
    write_csv(a.csv, rows)

    keys = ["run", "time", "E_int", "mean_div", "mean_curl", "f_div", "dV_over_V0", "yielded"]
    out = ["| run | t (s) | E_int (J) | mean abs(div v) (1/s) | mean abs(curl v) (1/s) | Balsara f, div-weighted | dV/V0 | yielded |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| %s |" % " | ".join(r[k] for k in keys))
    if "W_visc" in rows[0]:
        out += ["", "The energy ledger at the same times (collide's step log, docs/collide.md, \"The energy ledger\"), in J: "
                "the elastic energy, the works of the artificial viscosity, of compaction, tension and the von Mises "
                "limiter, W_g of the state-dependent shear modulus, and the balance's residual in % of E_kin(0), "
                "split into the energy the semi-discrete equations create (the discretisation's share) and the "
                "time integration's:", "",
                "| run | t (s) | E_el | W_visc | W_comp | W_tens | W_shear | W_g | residual (%) | discretisation (%) "
                "| time integration (%) |",
                "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rows:
            out.append("| %s |" % " | ".join(r[k] for k in ["run", "time"] + [c for c, _ in LEDGER] +
                                             ["residual_pct", "discretisation_pct", "integration_pct"]))
    out += ["", "At the end of each run (E_int from collide's log; m1/m_tot from fof and fourpop on the final state):", "",
            "| run | E_int at 0.01 / 0.02 / 0.05 / 0.1 s (J) | E_int at the end (J) | m1/m_tot | N_pw | N_sr | collide |",
            "|---|---|---|---|---|---|---|"]
    for label, t, e, frac, npw, nsr, version in ends:
        at = [e[min(np.searchsorted(t, x), len(t) - 1)] for x in (0.01, 0.02, 0.05, 0.1)]
        out.append("| %s | %s | %.3g | %.3f | %d | %d | %s |" % (label, " / ".join("%.3g" % x for x in at), e[-1],
                                                              frac, npw, nsr, version))
    head = open(a.notes).read().rstrip() + "\n\n" if a.notes else ""
    tmp = a.md + ".part"
    with open(tmp, "w") as f:
        f.write(head + "\n".join(out) + "\n")
    os.replace(tmp, a.md)


if __name__ == "__main__":
    main()
