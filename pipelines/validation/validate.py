#!/usr/bin/python3
"""Preparation and analysis of collide's validation scenes (docs/validation.md).

Subcommands (each analysis prints one result line, writes its numbers as
JSON with --json, a figure with --plot, and exits 1 when the acceptance
fails):

  conservation  IN OUT [SNAP...]   (a) mass, linear and angular momentum
  rest          IN OUT FOF         (b) a sphere at rest stays one body, E_kin does not grow
  wave-init     GRID -o IN         (c) writes a one-way plane P pulse into a mkgrid box
  wave          SNAP...            (c) speed of the pulse centroid on the axis
  rings         IN OUT FOF SNAP... (d) rubber rings rebound and separate intact
  compaction    SNAP...            (e) dust between pistons follows Sigma(phi)
  report        JSON... -o MD      docs/validation.md from the JSON results

Run with /usr/bin/python3 (numpy, h5py, matplotlib, scipy; the files are read with python/dustsph).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.edit import edit  # noqa: E402
from dustsph.plot import pyplot as plt  # noqa: E402

XX, XY, XZ, YY, YZ, ZZ = range(6)


# ----------------------------------------------------------------------------- I/O
def load(path):
    p = dustsph.read_particles(path)
    d = {k: p[k] for k in ("id", "body", "position", "velocity", "mass", "density",
                           "reference_filling_factor", "deviatoric_stress")}
    d["time"] = float(p.attrs["time"])
    d["h"] = float(p.attrs["smoothing_length"])
    d["dx"] = float(p.attrs["lattice_spacing"])
    d["scene"] = dustsph.scene(p.parameters)
    if dustsph.has(path, "log"):
        d["log"] = dict(dustsph.read_log(path))
    if dustsph.has(path, "fragments"):
        d["fragments"] = dict(dustsph.read_fragments(path))
        d["fragment"] = p["fragment"]
    order = np.argsort(d["id"])
    for k in ("id", "body", "position", "velocity", "mass", "density", "reference_filling_factor",
              "deviatoric_stress"):
        d[k] = d[k][order]
    if "fragment" in d:
        d["fragment"] = d["fragment"][order]
    return d


def finish(args, name, result, ok):
    result["name"] = name
    result["pass"] = bool(ok)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)
    line = "  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}"
                     for k, v in result.items() if not isinstance(v, (list, dict)))
    print(line)
    return 0 if ok else 1


def kinetic(d):
    return 0.5 * float(np.sum(d["mass"] * np.sum(d["velocity"] ** 2, axis=1)))


# ----------------------------------------------------------------------------- material (docs/model.md Sect. 1-2)
class Dust:
    def __init__(self, scene):
        m = scene["material"]
        self.rho_s, self.K0, self.phi_rbd, self.gamma = m["rho_s"], m["K0"], m["phi_rbd"], m["gamma"]
        self.p_m, self.delta, self.phi_min, self.phi_max = m["p_m"], m["delta"], m["phi_min"], m["phi_max"]
        self.eps, self.ta, self.tb, self.shear_ratio = m["epsilon"], m["tensile_a"], m["tensile_b"], m["shear_ratio"]

    def K(self, phi):
        return self.K0 * (np.asarray(phi) / self.phi_rbd) ** self.gamma

    def Sigma(self, phi):
        phi = np.maximum(np.asarray(phi, dtype=float), self.phi_min + self.eps)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = self.p_m * ((self.phi_max - self.phi_min) / (self.phi_max - phi) - 1.0) ** (self.delta * math.log(10))
        return np.where(phi >= self.phi_max, np.inf, s)

    def T(self, phi):
        return -(10.0 ** (self.ta + self.tb * np.asarray(phi)))

    def Y(self, phi):
        return np.sqrt(self.Sigma(phi) * np.abs(self.T(phi)))

    def pressure(self, phi, phi0):
        """The stage rule: p = clamp(K(phi0)(phi/phi0 - 1), T(phi), Sigma(phi))."""
        p = self.K(phi0) * (phi / phi0 - 1.0)
        return np.clip(p, self.T(phi), self.Sigma(phi))


# ----------------------------------------------------------------------------- (a) conservation
def angular_momentum(d):
    x, v, m = d["position"], d["velocity"], d["mass"]
    L = np.sum(m[:, None] * np.cross(x, v), axis=0)
    scale = float(np.sum(m * np.linalg.norm(x, axis=1) * np.linalg.norm(v, axis=1)))
    return L, scale


def cmd_conservation(args):
    a, b = load(args.input), load(args.output)
    snaps = [load(s) for s in args.snapshots]
    mass_diff = float(b["mass"].sum() - a["mass"].sum())
    mass_exact = bool(np.array_equal(a["mass"], b["mass"]))
    P = b["log"]["momentum"]
    P0 = np.sum(a["mass"][:, None] * a["velocity"], axis=0)
    p_rel = float(np.abs(P - P0).max() / np.abs(P0).max())
    states = [a] + snaps + [b]
    L0, scale = angular_momentum(a)
    times, drift, drift_L0 = [], [], []
    L0n = float(np.linalg.norm(L0))
    for s in states:
        L, _ = angular_momentum(s)
        times.append(s["time"])
        drift.append(float(np.linalg.norm(L - L0) / scale))
        drift_L0.append(float(np.linalg.norm(L - L0) / L0n) if L0n > 1e-12 * scale else float("nan"))
    result = {"mass_difference_kg": mass_diff, "mass_exact": mass_exact, "momentum_rel_max": p_rel,
              "momentum_tol": args.tol, "angular_momentum_rel_drift_max": max(drift),
              "angular_momentum_scale": scale, "times": times, "angular_drift": drift,
              "L0": L0.tolist(), "L0_norm": L0n, "angular_drift_over_L0": drift_L0,
              "angular_momentum_drift_over_L0_max": max(drift_L0) if L0n > 1e-12 * scale else float("nan"),
              "t_end": b["time"], "n": int(len(a["mass"]))}
    ok = mass_exact and mass_diff == 0.0 and p_rel < args.tol
    if args.plot:
        p = plt()
        t = b["log"]["time"]
        rel = np.abs(P - P0).max(axis=1) / np.abs(P0).max()
        fig, ax = p.subplots(figsize=(6, 3.6))
        ax.semilogy(t * 1e3, np.maximum(rel, 1e-18), label="|P(t) - P(0)|max / |P(0)|max")
        ax.semilogy(np.array(times) * 1e3, np.maximum(drift, 1e-18), "o-", label="|L(t) - L(0)| / sum m|x||v|")
        ax.axhline(args.tol, color="k", ls=":", lw=0.8, label="acceptance 1e-12 (linear)")
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("relative drift")
        ax.set_title("(a) conservation, small collision at 12.5 m/s")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return finish(args, "conservation", result, ok)


# ----------------------------------------------------------------------------- (b) rest
def cmd_rest(args):
    a, b, f = load(args.input), load(args.output), load(args.fof)
    R = a["scene"]["target"]["radius"]
    c_L = args.c_L
    t_cross = 2 * R / c_L
    E0 = kinetic(a)
    t = b["log"]["time"]
    E = b["log"]["kinetic_energy"]
    late = t >= 0.5 * t[-1]
    E_end, E_max, E_late_max = float(E[-1]), float(E.max()), float(E[late].max())
    n_frag = int(len(f["fragments"]["mass"]))
    n_largest = int(f["fragments"]["n_particles"].max())
    n = int(len(a["mass"]))
    crossings = float(t[-1] / t_cross)
    result = {"n": n, "E0_J": E0, "E_end_J": E_end, "E_max_J": E_max, "E_end_over_E0": E_end / E0,
              "E_max_over_E0": E_max / E0, "E_late_max_over_E0": E_late_max / E0, "crossings": crossings,
              "t_cross_s": t_cross, "fragments": n_frag, "n_largest": n_largest,
              "min_crossings": args.min_crossings}
    ok = n_frag == 1 and n_largest == n and E_late_max <= E0 and E_end <= E0 and crossings >= args.min_crossings
    if args.plot:
        p = plt()
        fig, ax = p.subplots(figsize=(6, 3.6))
        ax.semilogy(np.concatenate([[0], t / t_cross]), np.concatenate([[E0], E]) / E0)
        ax.axhline(1.0, color="k", ls=":", lw=0.8)
        ax.set_xlabel("t / (2R / c_L)")
        ax.set_ylabel("E_kin(t) / E_kin(0)")
        ax.set_title(f"(b) dust sphere at rest, phi_sigma = 0.05, N = {n}")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return finish(args, "rest", result, ok)


# ----------------------------------------------------------------------------- (c) elastic wave
def elastic_speeds(scene):
    m = scene["material"]
    K, mu = m["bulk_modulus"], m["shear_modulus"]
    rho = m["phi_i"] * m["rho_s"]
    E = 9 * K * mu / (3 * K + mu)
    return math.sqrt((K + 4 * mu / 3) / rho), math.sqrt(E / rho), K, mu, rho


def cmd_wave_init(args):
    scene = dustsph.scene(dustsph.read_parameters(args.grid))
    with edit(args.output + ".part", copy_from=args.grid) as f:
        c_L, _, K, mu, rho0 = elastic_speeds(scene)
        size = scene["box"]["size"]
        x = f.get("particles/position")[:, 0]
        x0 = -0.5 * size[0] + args.start * args.width
        v = args.amplitude * np.exp(-0.5 * ((x - x0) / args.width) ** 2)
        delta = v / c_L  # uniaxial strain: d rho / rho = v / c_L, moving towards +x
        vel = f.get("particles/velocity")
        vel[:, 0] = v
        f.put("particles/velocity", vel)
        f.put("particles/density", rho0 * (1 + delta))
        S = np.zeros((len(x), 6))
        S[:, XX] = -4.0 / 3.0 * mu * delta  # S = 2 mu (eps - tr eps / 3), eps_xx = -delta
        S[:, YY] = S[:, ZZ] = 2.0 / 3.0 * mu * delta
        f.put("particles/deviatoric_stress", S)
        f.set_attr("wave_x0", x0)
    os.replace(args.output + ".part", args.output)
    print(f"wave-init: pulse at x0 = {x0:.4g} m, width {args.width:.3g} m, amplitude {args.amplitude:.3g} m/s, "
          f"c_L = {c_L:.5g} m/s")
    return 0


def cmd_wave(args):
    snaps = [load(s) for s in args.snapshots]
    c_L, c_bar, K, mu, rho = elastic_speeds(snaps[0]["scene"])
    size = snaps[0]["scene"]["box"]["size"]
    core = args.core * min(size[1], size[2])
    t, xc = [], []
    for s in snaps:
        x, v = s["position"], s["velocity"][:, 0]
        sel = (np.abs(x[:, 1]) < core) & (np.abs(x[:, 2]) < core)
        w = np.maximum(v[sel], 0.0)
        t.append(s["time"])
        xc.append(float(np.sum(w * x[sel, 0]) / np.sum(w)))
    t, xc = np.array(t), np.array(xc)
    slope, icpt = np.polyfit(t, xc, 1)
    err = slope / c_L - 1
    result = {"speed_measured": float(slope), "c_L": c_L, "c_bar": c_bar, "rel_error": float(err),
              "rel_error_vs_bar": float(slope / c_bar - 1), "tol": args.tol, "dx": snaps[0]["dx"],
              "h": snaps[0]["h"], "n": int(len(snaps[0]["mass"])), "core_half_width": core,
              "times": t.tolist(), "centroids": xc.tolist(),
              "travel": float(xc[-1] - xc[0])}
    ok = abs(err) < args.tol
    if args.plot:
        p = plt()
        fig, (ax1, ax2) = p.subplots(1, 2, figsize=(10, 3.8))
        for s in snaps:
            x, v = s["position"], s["velocity"][:, 0]
            sel = (np.abs(x[:, 1]) < 0.6 * s["dx"] + 1e-12) & (np.abs(x[:, 2]) < 0.6 * s["dx"] + 1e-12)
            o = np.argsort(x[sel, 0])
            ax1.plot(x[sel, 0][o] * 1e3, v[sel][o], ".-", ms=3, label=f"t = {s['time'] * 1e6:.0f} us")
        ax1.set_xlabel("x [mm] (on the axis)")
        ax1.set_ylabel("v_x [m/s]")
        ax1.legend(fontsize=7)
        ax2.plot(t * 1e6, xc * 1e3, "o", label="centroid of v_x, core")
        tt = np.linspace(t[0], t[-1], 2)
        ax2.plot(tt * 1e6, (icpt + slope * tt) * 1e3, "-", label=f"fit: {slope:.4g} m/s")
        ax2.plot(tt * 1e6, (xc[0] + c_L * (tt - t[0])) * 1e3, ":", label=f"c_L = {c_L:.4g} m/s")
        ax2.plot(tt * 1e6, (xc[0] + c_bar * (tt - t[0])) * 1e3, "--", lw=0.8, label=f"bar {c_bar:.4g} m/s")
        ax2.set_xlabel("t [us]")
        ax2.set_ylabel("pulse centroid x [mm]")
        ax2.legend(fontsize=7)
        fig.suptitle(f"(c) P pulse in an elastic block, dx = {snaps[0]['dx'] * 1e3:.3g} mm, h = {snaps[0]['h'] * 1e3:.3g} mm")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return finish(args, "wave", result, ok)


# ----------------------------------------------------------------------------- (d) rings
def ring_history(states):
    t, vrel, gap = [], [], []
    for s in states:
        b, m, x, v = s["body"], s["mass"], s["position"], s["velocity"]
        com_v = [np.sum(m[b == k, None] * v[b == k], axis=0) / m[b == k].sum() for k in (0, 1)]
        t.append(s["time"])
        vrel.append(float(com_v[1][0] - com_v[0][0]))
        # the smallest distance between the rings along x (the contact line)
        gap.append(float(x[b == 1, 0].min() - x[b == 0, 0].max()))
    return np.array(t), np.array(vrel), np.array(gap)


def cmd_rings(args):
    a, b, f = load(args.input), load(args.output), load(args.fof)
    snaps = [load(s) for s in args.snapshots]
    t, vrel, gap = ring_history([a] + snaps + [b])
    fr = f["fragment"]
    nf = int(len(f["fragments"]["mass"]))
    singles = int(np.sum(f["fragments"]["n_particles"] == 1))
    # each ring one fragment: the fragment labels coincide with the bodies
    intact = nf == 2 and all(len(np.unique(fr[f["body"] == k])) == 1 for k in (0, 1)) and \
        np.unique(fr[f["body"] == 0])[0] != np.unique(fr[f["body"] == 1])[0]
    min_v = float(vrel.min())
    # the tensile instability pairs particles up: nearest-neighbour distances
    from scipy.spatial import cKDTree
    nn = cKDTree(b["position"]).query(b["position"], k=2)[0][:, 1] / b["dx"]
    nn_mid = [float(cKDTree(s["position"]).query(s["position"], k=2)[0][:, 1].min() / s["dx"]) for s in snaps]
    result = {"n": int(len(a["mass"])), "v_rel_initial": float(vrel[0]), "v_rel_final": float(vrel[-1]),
              "restitution": float(-vrel[-1] / vrel[0]), "fragments": nf, "singles": singles,
              "rings_intact": bool(intact), "t_end": float(t[-1]), "final_x_gap": float(gap[-1]),
              "times": t.tolist(), "v_rel": vrel.tolist(), "min_v_rel": min_v,
              "nn_min_final_over_dx": float(nn.min()), "nn_below_half_dx_final": float(np.mean(nn < 0.5)),
              "nn_min_over_run_over_dx": float(min(nn_mid + [nn.min()])),
              "artificial_stress": a["scene"]["sph"]["artificial_stress"] if "sph" in a["scene"] else 0.0}
    ok = vrel[0] < 0 and vrel[-1] > 0 and intact and singles == 0
    if args.plot:
        p = plt()
        fig, axes = p.subplots(1, 3, figsize=(12, 3.6), gridspec_kw={"width_ratios": [1.3, 1, 1]})
        axes[0].plot(t * 1e3, vrel, "o-", ms=3)
        axes[0].axhline(0, color="k", lw=0.6)
        axes[0].set_xlabel("t [ms]")
        axes[0].set_ylabel("v_x(ring 1) - v_x(ring 0) [m/s]")
        mid = snaps[len(snaps) // 2] if snaps else a
        for ax, s, title in ((axes[1], mid, "mid-run"), (axes[2], b, "final")):
            sel = np.abs(s["position"][:, 2]) < 0.6 * s["dx"]
            ax.scatter(s["position"][sel, 0] * 1e3, s["position"][sel, 1] * 1e3, s=1,
                       c=s["body"][sel], cmap="coolwarm")
            ax.set_aspect("equal")
            ax.set_title(f"{title}, t = {s['time'] * 1e3:.2f} ms (z ~ 0)", fontsize=9)
            ax.set_xlabel("x [mm]")
        fig.suptitle(f"(d) rubber rings, artificial stress epsilon = {result['artificial_stress']}")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return finish(args, "rings", result, ok)


# ----------------------------------------------------------------------------- (e) compaction
def cmd_compaction(args):
    snaps = [load(s) for s in args.snapshots]
    dust = Dust(snaps[0]["scene"])
    size = snaps[0]["scene"]["box"]["size"]
    w = min(size[1], size[2])
    rows = []
    n0 = L0 = None
    for s in snaps:
        x, b = s["position"], s["body"]
        d = b == 0
        left, right = x[b == 3, 0].max(), x[b == 2, 0].min()
        mid, L = 0.5 * (left + right), right - left
        sel = d & (np.abs(x[:, 0] - mid) < L * args.central) & (np.abs(x[:, 1]) < w * args.central) & \
            (np.abs(x[:, 2]) < w * args.central)
        phi = s["density"][sel] / dust.rho_s
        phi0 = s["reference_filling_factor"][sel]
        p = dust.pressure(phi, phi0)
        sxx = s["deviatoric_stress"][sel, XX]
        outside = d & ((np.abs(x[:, 1]) > 0.5 * w + s["dx"]) | (np.abs(x[:, 2]) > 0.5 * w + s["dx"]))
        if n0 is None:
            n0, L0 = int(d.sum()), L
        phim = float(phi.mean())
        rows.append({"t": s["time"], "n_central": int(sel.sum()), "phi_mean": phim, "p_mean": float(p.mean()),
                     "sigma_axial_mean": float(np.mean(p - sxx)), "Sigma_of_phi_mean": float(dust.Sigma(phim)),
                     # uniaxial strain on the yield surface: -sigma_xx = Sigma + 2/3 Y
                     "axial_model": float(dust.Sigma(phim) + 2.0 / 3.0 * dust.Y(phim)),
                     "yielded_fraction": float(np.mean(p >= 0.999 * dust.Sigma(phi))),
                     "strain_nominal": float(1 - L / L0),
                     "squeezed_mass_fraction": float(s["mass"][outside].sum() / s["mass"][d].sum()),
                     "lateral_extent_over_w": float(2 * np.abs(x[d, 1:]).max() / w)})
    inrange = [r for r in rows if args.phi_lo <= r["phi_mean"] <= args.phi_hi]
    errs = [r["p_mean"] / r["Sigma_of_phi_mean"] - 1 for r in inrange]
    axial = [r["sigma_axial_mean"] / r["axial_model"] - 1 for r in inrange]
    phi_reached = max(r["phi_mean"] for r in rows)
    result = {"rows": rows, "n_in_range": len(inrange), "max_abs_rel_error": float(max(map(abs, errs))) if errs else float("nan"),
              "mean_rel_error": float(np.mean(errs)) if errs else float("nan"),
              "axial_rel_error_range": [float(min(axial)), float(max(axial))] if axial else [],
              "phi_reached": phi_reached, "tol": args.tol, "phi_need": args.phi_need, "phi_lo": args.phi_lo, "phi_hi": args.phi_hi,
              "squeezed_mass_fraction_final": rows[-1]["squeezed_mass_fraction"],
              "lateral_extent_final": rows[-1]["lateral_extent_over_w"], "n": int(len(snaps[0]["mass"]))}
    ok = len(inrange) >= args.min_points and errs and max(map(abs, errs)) < args.tol and phi_reached >= args.phi_need
    if args.plot:
        p = plt()
        fig, ax = p.subplots(figsize=(6, 4))
        ph = np.linspace(0.33, 0.53, 200)
        ax.semilogy(ph, dust.Sigma(ph), "k-", label="Sigma(phi) (docs/model.md Sect. 1)")
        ax.semilogy(ph, 1.1 * dust.Sigma(ph), "k:", lw=0.7)
        ax.semilogy(ph, 0.9 * dust.Sigma(ph), "k:", lw=0.7, label="+-10 %")
        phs = [r["phi_mean"] for r in rows]
        ax.set_ylim(100, None)
        ax.semilogy(phs, [max(r["p_mean"], 1e-1) for r in rows], "o", label="mean p, central region")
        ax.semilogy(phs, [max(r["sigma_axial_mean"], 1e-1) for r in rows], "s", mfc="none",
                    label="mean axial stress -sigma_xx, central region")
        ax.semilogy(ph, dust.Sigma(ph) + 2.0 / 3.0 * dust.Y(ph), "b--", lw=0.8,
                    label="Sigma + 2/3 Y (uniaxial strain at the von Mises limit)")
        ax.set_xlabel("mean filling factor phi (central region)")
        ax.set_ylabel("stress [Pa]")
        ax.set_title(f"(e) uniaxial compaction, piston {snaps[0]['scene']['box']['piston_speed']} m/s")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    return finish(args, "compaction", result, ok)


# ----------------------------------------------------------------------------- report
class Verdicts(dict):
    """JSON results by file stem; r[name][key] in the template, plus `verdict`."""

    def __missing__(self, key):
        raise KeyError(f"no result {key}.json in the runs folder")


def cmd_report(args):
    r = Verdicts()
    for name in sorted(os.listdir(args.runs)):
        if name.endswith(".json"):
            with open(os.path.join(args.runs, name)) as f:
                d = json.load(f)
            d["verdict"] = "**PASS**" if d["pass"] else "**FAIL**"
            r[name[:-5]] = d
    with open(args.template) as f:
        text = f.read()
    rows = r["compaction"]["rows"]
    table = ["| t [ms] | phi (centre) | p [Pa] | Sigma(phi) [Pa] | p/Sigma - 1 | -sigma_xx [Pa] | Sigma + 2/3 Y [Pa] "
             "| nominal strain | 1 - 0.35/phi | lateral extent |", "|" + "---|" * 10]
    for x in rows:
        table.append(f"| {x['t'] * 1e3:.0f} | {x['phi_mean']:.4f} | {x['p_mean']:.1f} | {x['Sigma_of_phi_mean']:.1f} | "
                     f"{x['p_mean'] / x['Sigma_of_phi_mean'] - 1:+.2%} | {x['sigma_axial_mean']:.1f} | "
                     f"{x['axial_model']:.1f} | {x['strain_nominal']:.3f} | {1 - 0.35 / x['phi_mean']:.3f} | "
                     f"{x['lateral_extent_over_w']:.3f} |")
    out = text.format(r=r, version=args.version, compaction_table="\n".join(table))
    with open(args.output + ".part", "w") as f:
        f.write(out)
    os.replace(args.output + ".part", args.output)
    print(f"report: {args.output} from {len(r)} results")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p):
        p.add_argument("--json")
        p.add_argument("--plot")

    p = sub.add_parser("conservation")
    p.add_argument("input"), p.add_argument("output"), p.add_argument("snapshots", nargs="*")
    p.add_argument("--tol", type=float, default=1e-12)
    common(p)
    p = sub.add_parser("rest")
    p.add_argument("input"), p.add_argument("output"), p.add_argument("fof")
    p.add_argument("--c-L", dest="c_L", type=float, default=17.8)
    p.add_argument("--min-crossings", type=float, default=20.0)
    common(p)
    p = sub.add_parser("wave-init")
    p.add_argument("grid"), p.add_argument("-o", "--output", required=True)
    p.add_argument("--amplitude", type=float, default=0.1, help="peak v_x [m/s]")
    p.add_argument("--width", type=float, default=7.5e-3, help="Gaussian sigma of the pulse [m]")
    p.add_argument("--start", type=float, default=4.0, help="pulse centre, in widths from the -x face")
    p = sub.add_parser("wave")
    p.add_argument("snapshots", nargs="+")
    p.add_argument("--core", type=float, default=0.125, help="core half-width, fraction of the cross-section")
    p.add_argument("--tol", type=float, default=0.03)
    common(p)
    p = sub.add_parser("rings")
    p.add_argument("input"), p.add_argument("output"), p.add_argument("fof"), p.add_argument("snapshots", nargs="*")
    common(p)
    p = sub.add_parser("compaction")
    p.add_argument("snapshots", nargs="+")
    p.add_argument("--central", type=float, default=1.0 / 6.0, help="half-size of the central region, fraction")
    p.add_argument("--tol", type=float, default=0.10)
    p.add_argument("--phi-lo", type=float, default=0.355)
    p.add_argument("--phi-hi", type=float, default=0.50)
    p.add_argument("--phi-need", type=float, default=0.48, help="the run must compact the centre this far")
    p.add_argument("--min-points", type=int, default=3)
    common(p)
    p = sub.add_parser("report")
    p.add_argument("--template", required=True)
    p.add_argument("--runs", required=True)
    p.add_argument("--version", default="unknown")
    p.add_argument("-o", "--output", required=True)
    args = ap.parse_args()
    return {"report": cmd_report, "conservation": cmd_conservation, "rest": cmd_rest, "wave-init": cmd_wave_init, "wave": cmd_wave,
            "rings": cmd_rings, "compaction": cmd_compaction}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
