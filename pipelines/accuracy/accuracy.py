#!/usr/bin/python3
"""Error against run time: resolution and time-step ladders of the validation
scenes (docs/accuracy.md, `make accuracy`, pipelines/accuracy.mk).

Subcommands:

  spin-init GRID -o IN --omega W    a rigid rotation about z through the centre of mass
  measure SCENE OUT [...] -o JSON   one run's numbers: dx, h, time-step factor,
                                    particles, steps, wall time, the scene's quantities
  report --runs DIR -o MD           fits, tables and figures from the JSON rows
  fit X Y                           slope of log Y against log X (prints it)

SCENE is wave, compaction, rings, spin, spin0, collision, collisionheun (the
collision run with integrator.scheme = heun), collisionsqrt (with
material.yield_limiter = sqrt), collisionbalsara (with sph.av_switch =
balsara: the switch's own pass instead of the default's lag) or
collisionsingle (with sph.pair_precision = single). In a scene's rows, the
resolution ladder is the set of runs that share the time-step factor used at
the most resolutions, the time-step ladder the set that shares the dx run
with the most factors. An error is measured against the exact answer where
there is one, otherwise against the ladder's finest run (smallest dx, or
smallest factor). The temporal order is also measured on the final particle
positions against the finest-factor run of the same dx (same particles, same
ids): rms |x - x_ref|.

Run with /usr/bin/python3 (numpy, h5py, matplotlib; the files are read with python/dustsph).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "validation"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
import dustsph  # noqa: E402
from dustsph.edit import edit  # noqa: E402


def V():
    import validate  # the validation scenes' loaders and material (pipelines/validation)
    return validate


# ----------------------------------------------------------------------------- fits
def fit_order(x, y):
    """Least-squares slope of log y against log x over the positive, finite pairs;
    None when fewer than two remain."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2:
        return None
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def cmd_fit(args):
    s = fit_order([float(v) for v in args.x.split(",")], [float(v) for v in args.y.split(",")])
    print("nan" if s is None else f"{s:.6g}")
    return 0


# ----------------------------------------------------------------------------- spin-init
def cmd_spin_init(args):
    with edit(args.output + ".part", copy_from=args.grid) as f:
        x, m = f.get("particles/position"), f.get("particles/mass")
        c = np.sum(m[:, None] * x, axis=0) / m.sum()
        v = np.zeros_like(x)
        v[:, 0] = -args.omega * (x[:, 1] - c[1])
        v[:, 1] = args.omega * (x[:, 0] - c[0])
        f.put("particles/velocity", v)
        f.set_attr("spin_omega", args.omega)
    os.replace(args.output + ".part", args.output)
    r = np.sqrt((x[:, 0] - c[0]) ** 2 + (x[:, 1] - c[1]) ** 2).max()
    print(f"spin-init: omega = {args.omega:.6g} rad/s, period {2 * math.pi / args.omega:.6g} s, "
          f"edge speed {args.omega * r:.4g} m/s")
    return 0


# ----------------------------------------------------------------------------- measure
def run_info(path):
    p = dustsph.read_particles(path, ("id",))
    scene = dustsph.scene(p.parameters)
    a = dustsph.read_run(path)
    return {"wall_seconds": float(a["wall_seconds"]), "interactions": float(a["interactions"]),
            "steps": int(p.attrs["step"]), "time": float(p.attrs["time"]),
            "dx": float(p.attrs["lattice_spacing"]), "h": float(p.attrs["smoothing_length"]),
            "courant": float(scene["integrator"]["courant"]) if "integrator" in scene else 0.3,
            "force_factor": float(scene["integrator"]["force_factor"]) if "integrator" in scene else 0.3,
            "n": int(p["id"].shape[0])}


def q_wave(args, out):
    v = V()
    snaps = [v.load(s) for s in args.snapshots]
    c_L = v.elastic_speeds(snaps[0]["scene"])[0]
    size = snaps[0]["scene"]["box"]["size"]
    core = 0.125 * min(size[1], size[2])
    t, xc = [], []
    for s in snaps:
        x, u = s["position"], s["velocity"][:, 0]
        sel = (np.abs(x[:, 1]) < core) & (np.abs(x[:, 2]) < core)
        w = np.maximum(u[sel], 0.0)
        t.append(s["time"])
        xc.append(float(np.sum(w * x[sel, 0]) / np.sum(w)))
    speed = float(np.polyfit(t, xc, 1)[0])
    return {"speed": speed, "c_L": c_L, "rel_error": speed / c_L - 1}, {"speed": c_L}


def dust_phi_i(scene):
    return scene["material"]["phi_i"]


def q_compaction(args, out):
    v = V()
    s = v.load(out)
    dust = v.Dust(s["scene"])
    size = s["scene"]["box"]["size"]
    w = min(size[1], size[2])
    x, b = s["position"], s["body"]
    left, right = x[b == 3, 0].max(), x[b == 2, 0].min()
    mid, L = 0.5 * (left + right), right - left
    c = 1.0 / 6.0
    sel = (b == 0) & (np.abs(x[:, 0] - mid) < L * c) & (np.abs(x[:, 1]) < w * c) & (np.abs(x[:, 2]) < w * c)
    phi = s["density"][sel] / dust.rho_s
    p = dust.pressure(phi, s["reference_filling_factor"][sel])
    sxx = s["deviatoric_stress"][sel, v.XX]
    phim = float(phi.mean())
    extra = {}
    if args.input:
        # the compaction the gap alone gives (uniaxial strain of the whole column): phi_i L0 / L
        a = v.load(args.input)
        L0 = a["position"][a["body"] == 2, 0].min() - a["position"][a["body"] == 3, 0].max()
        extra = {"piston_gap_initial": float(L0),
                 "phi_over_nominal": phim / (float(dust_phi_i(s["scene"])) * L0 / L)}
    return {**extra, "phi_centre": phim, "p_centre": float(p.mean()), "axial_stress": float(np.mean(p - sxx)),
            "p_over_Sigma_minus_1": float(p.mean() / dust.Sigma(phim) - 1), "n_central": int(sel.sum()),
            "piston_gap": float(L)}, {}


def q_rings(args, out):
    v = V()
    a, b = v.load(args.input), v.load(out)
    t, vrel, gap = v.ring_history([a, b])
    return {"v_rel_initial": float(vrel[0]), "v_rel_final": float(vrel[-1]),
            "restitution": float(-vrel[-1] / vrel[0]), "gap_final": float(gap[-1])}, {}


def q_spin(args, out):
    v = V()
    a, b = v.load(args.input), v.load(out)
    L0, s0 = v.angular_momentum(a)
    L1, _ = v.angular_momentum(b)
    return {"L0_z": float(L0[2]), "L_z": float(L1[2]), "L_drift": float(L1[2] / L0[2] - 1),
            "L_perp": float(np.hypot(L1[0], L1[1]) / abs(L0[2])),
            "E_kin_ratio": v.kinetic(b) / v.kinetic(a)}, {"L_drift": 0.0}


def q_collision(args, out):
    v = V()
    a, b = v.load(args.input), v.load(out)
    at = dustsph.read_attrs(args.fourpop)
    m_tot = float(b["mass"].sum())
    com = [np.sum(b["mass"][b["body"] == k, None] * b["position"][b["body"] == k], axis=0) /
           b["mass"][b["body"] == k].sum() for k in (0, 1)]
    return {"m1_over_mtot": float(at["m1"]) / m_tot, "N_pw": int(at["N_pw"]), "N_sr": int(at["N_sr"]),
            "m2_over_mtot": float(at["m2"]) / m_tot,
            "com_distance": float(np.linalg.norm(com[1] - com[0])),
            "E_kin_ratio": v.kinetic(b) / v.kinetic(a)}, {}


MEASURE = {"wave": q_wave, "compaction": q_compaction, "rings": q_rings, "spin": q_spin, "spin0": q_spin,
           "collision": q_collision}


def cmd_measure(args):
    row = run_info(args.output)
    q, exact = MEASURE[args.scene](args, args.output)
    row.update({"scene": args.scene, "q": q, "exact": exact, "out": os.path.abspath(args.output),
                "factor": row["courant"]})
    if abs(row["courant"] - row["force_factor"]) > 1e-12:
        row["factor_note"] = "courant and force_factor differ"
    with open(args.json + ".part", "w") as f:
        json.dump(row, f, indent=1, sort_keys=True)
    os.replace(args.json + ".part", args.json)
    print(f"{args.scene}: dx = {row['dx']:.4g} factor = {row['factor']:.3g} n = {row['n']} steps = {row['steps']} "
          f"wall = {row['wall_seconds']:.1f} s  " +
          "  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in q.items()))
    return 0


# ----------------------------------------------------------------------------- report
# Per scene: the quantity whose error is plotted and fitted, its label, and
# whether the error is relative to |reference|.
PRIMARY = {"wave": ("speed", "P-wave speed", True), "compaction": ("phi_over_nominal",
                                                         "mean phi of the central region at t_end over the nominal "
                                                         "phi_i L0/L of the piston gap", False),
           "rings": ("restitution", "coefficient of restitution", False),
           "spin": ("L_drift", "L_z(t_end)/L_z(0) - 1", False),
           "spin0": ("L_drift", "L_z(t_end)/L_z(0) - 1, shear modulus 0", False),
           "collision": ("com_distance", "distance of the bodies' centres of mass at t_end", True)}
SECONDARY = {"wave": [], "compaction": [("phi_centre", False), ("axial_stress", True), ("p_over_Sigma_minus_1", False)],
             "rings": [("v_rel_final", True)], "spin": [("E_kin_ratio", False)], "spin0": [("E_kin_ratio", False)],
             "collision": [("m1_over_mtot", False), ("N_pw", False), ("E_kin_ratio", False)]}
TITLES = {"wave": "Elastic P-wave speed", "compaction": "Compaction between pistons", "rings": "Rubber rings' rebound",
          "spin": "Angular momentum of a rotating sphere",
          "spin0": "The rotating sphere without shear stress (central forces)", "collision": "The paper's collision (12.5 m/s, phi_sigma 0.03)"}
# The collision's variants (accuracy.mk: one option each, time-step ladder
# only): measured, plotted and fitted as the collision.
COLLISION_VARIANTS = {"collisionheun": "Heun's scheme (integrator.scheme = heun, the former default)",
                      "collisionsqrt": "the square-root limiter (material.yield_limiter = sqrt)",
                      "collisionbalsara": "Balsara's switch from a pass of its own (sph.av_switch = balsara), not lagged",
                      "collisionsingle": "the pair loop in single precision (sph.pair_precision = single)"}
for _name, _what in COLLISION_VARIANTS.items():
    MEASURE[_name], PRIMARY[_name], SECONDARY[_name] = q_collision, PRIMARY["collision"], SECONDARY["collision"]
    TITLES[_name] = "The paper's collision with " + _what


def ladders(rows):
    """(space rows sorted by dx descending, space factor, time rows sorted by factor descending, time dx)."""
    from collections import Counter
    fc = Counter(round(r["factor"], 9) for r in rows)
    dc = Counter(round(r["dx"], 12) for r in rows)
    f_s = max(fc, key=lambda k: (fc[k], -k)) if fc else None
    d_t = max(dc, key=lambda k: (dc[k], k)) if dc else None
    space = sorted([r for r in rows if round(r["factor"], 9) == f_s], key=lambda r: -r["dx"])
    time = sorted([r for r in rows if round(r["dx"], 12) == d_t], key=lambda r: -r["factor"])
    return space, f_s, time, d_t


def err(row, ref, key, rel, exact=None):
    val = row["q"][key]
    target = exact if exact is not None else ref["q"][key]
    e = abs(val - target)
    if rel and target != 0:
        e /= abs(target)
    return e


def position_rms(row, ref):
    """rms distance between the final positions of the same particles in two runs (m); None if unreadable."""
    try:
        out = []
        for r in (row, ref):
            p = dustsph.read_particles(r["out"], ("id", "position"))
            out.append(p["position"][np.argsort(p["id"])])
        if out[0].shape != out[1].shape:
            return None
        return float(np.sqrt(np.mean(np.sum((out[0] - out[1]) ** 2, axis=1))))
    except (OSError, KeyError):
        return None


def fmt(x, spec=".3g"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(x, spec)


def analyse(scene, rows):
    key, label, rel = PRIMARY[scene]
    space, f_s, time, d_t = ladders(rows)
    exact = rows[0]["exact"].get(key)
    res = {"scene": scene, "key": key, "label": label, "rel": rel, "exact": exact, "space_factor": f_s,
           "time_dx": d_t, "space": [], "time": []}
    sref = space[-1] if space else None
    tref = time[-1] if time else None
    for r in space:
        e_ex = err(r, None, key, rel, exact) if exact is not None else None
        e_ref = err(r, sref, key, rel) if r is not sref else None
        sec = {k: (err(r, sref, k, kr) if r is not sref else None) for k, kr in SECONDARY[scene]}
        res["space"].append({"err_total": e_ex if exact is not None else e_ref, "dx": r["dx"], "h": r["h"], "n": r["n"], "steps": r["steps"], "wall": r["wall_seconds"],
                             "interactions": r["interactions"], "value": r["q"][key], "err_exact": e_ex,
                             "err_ref": e_ref, "secondary": sec, "q": r["q"]})
    for r in time:
        e_ex = err(r, None, key, rel, exact) if exact is not None else None
        e_ref = err(r, tref, key, rel) if r is not tref else None
        pos = position_rms(r, tref) if r is not tref else None
        sec = {k: (err(r, tref, k, kr) if r is not tref else None) for k, kr in SECONDARY[scene]}
        e_tot = e_ex if exact is not None else (err(r, sref, key, rel) if sref is not None and r is not sref else None)
        res["time"].append({"err_total": e_tot, "factor": r["factor"], "dt_mean": r["time"] / r["steps"], "n": r["n"], "steps": r["steps"],
                            "wall": r["wall_seconds"],
                            "interactions": r["interactions"], "value": r["q"][key], "err_exact": e_ex,
                            "err_ref": e_ref, "pos_rms": pos, "secondary": sec, "q": r["q"]})
    sp = res["space"]
    tm = res["time"]
    res["order_dx_exact"] = fit_order([x["dx"] for x in sp], [x["err_exact"] for x in sp]) if exact is not None else None
    res["order_dx_ref"] = fit_order([x["dx"] for x in sp[:-1]], [x["err_ref"] for x in sp[:-1]])
    # other resolution ladders (another factor at two or more dx): their order against the exact answer
    res["other_space"] = []
    if exact is not None:
        for f in sorted({round(r["factor"], 9) for r in rows} - {f_s}):
            o = sorted([r for r in rows if round(r["factor"], 9) == f], key=lambda r: -r["dx"])
            if len(o) >= 2:
                res["other_space"].append({"factor": f, "dx": [r["dx"] for r in o],
                                           "err": [err(r, None, key, rel, exact) for r in o],
                                           "order": fit_order([r["dx"] for r in o],
                                                              [err(r, None, key, rel, exact) for r in o])})
    res["order_dt_exact"] = fit_order([x["factor"] for x in tm], [x["err_exact"] for x in tm]) if exact is not None else None
    res["order_dt_ref"] = fit_order([x["factor"] for x in tm[:-1]], [x["err_ref"] for x in tm[:-1]])
    res["order_dt_pos"] = fit_order([x["factor"] for x in tm[:-1]], [x["pos_rms"] for x in tm[:-1]])
    # the same against the mean step t_end / steps (snapshot times and the force limit cap the step, so
    # the step is not always proportional to the factor)
    res["order_dtmean_ref"] = fit_order([x["dt_mean"] for x in tm[:-1]], [x["err_ref"] for x in tm[:-1]])
    res["order_dtmean_pos"] = fit_order([x["dt_mean"] for x in tm[:-1]], [x["pos_rms"] for x in tm[:-1]])
    # the error used for the cost comparison: against the exact answer where known, else the finest run
    # (without an exact answer: against the finest dx, for the runs of both ladders; the reference itself
    # has no measured error and is left out)
    allruns = []
    for r in rows:
        e = err(r, None, key, rel, exact) if exact is not None else (err(r, sref, key, rel) if r is not sref else None)
        allruns.append((r["wall_seconds"], e, r["dx"], r["factor"]))
    allruns.sort()
    pareto, best = [], float("inf")
    for w, e, d, f in allruns:
        if e is not None and e < best:
            pareto.append({"wall": w, "err": e, "dx": d, "factor": f})
            best = e
    res["pareto"] = pareto
    # spatial against temporal: the spread of the error along each ladder
    def spread(lst):
        v = [x["value"] for x in lst]
        return (max(v) - min(v)) if len(v) > 1 else None
    res["spread_space"], res["spread_time"] = spread(sp), spread(tm)
    return res


def plot(res, path):
    plt = dustsph.plot.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4))
    ax = axes[0]
    exact = res["exact"] is not None
    ek = "err_total"
    sp = [x for x in res["space"] if x[ek]]
    tm = [x for x in res["time"] if x[ek]]
    if sp:
        ax.loglog([x["wall"] for x in sp], [x[ek] for x in sp], "o-", label=f"dx ladder (factor {res['space_factor']:g})")
        for x in sp:
            ax.annotate(f"{x['dx'] * 1e3:.3g} mm", (x["wall"], x[ek]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    if tm:
        ax.loglog([x["wall"] for x in tm], [x[ek] for x in tm], "s--", label=f"dt ladder (dx {res['time_dx'] * 1e3:.3g} mm)")
        for x in tm:
            ax.annotate(f"{x['factor']:g}", (x["wall"], x[ek]), fontsize=7, xytext=(3, -9), textcoords="offset points")
    ax.set_xlabel("wall time of the run [s] (1 thread)")
    ax.set_ylabel(("relative " if res["rel"] else "") + "error of " + res["key"] +
                  (" vs exact" if exact else " vs finest dx"))
    ax.set_title(TITLES[res["scene"]], fontsize=9)
    ax.legend(fontsize=7)
    ax = axes[1]
    tp = [x for x in res["time"] if x["pos_rms"]]
    te = [x for x in res["time"] if x["err_ref"]]
    if tp:
        ax.loglog([x["factor"] for x in tp], [x["pos_rms"] for x in tp], "s-", label="rms |x - x_ref| at t_end [m]")
    if te:
        ax.loglog([x["factor"] for x in te], [x["err_ref"] for x in te], "^-",
                  label=f"error of {res['key']} vs finest factor")
    if tp or te:
        f = np.array([x["factor"] for x in (tp or te)])
        y0 = (tp or te)[0]["pos_rms" if tp else "err_ref"]
        ax.loglog(f, y0 * (f / f[0]) ** 2, "k:", lw=0.8, label="slope 2")
        ax.loglog(f, y0 * (f / f[0]) ** 1, "k--", lw=0.6, label="slope 1")
    ax.set_xlabel("time-step factor (courant = force_factor)")
    ax.set_title(f"against the finest factor, dx {res['time_dx'] * 1e3:.3g} mm", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def scene_section(res, fig_rel):
    s = res["scene"]
    L = [f"## {TITLES[s]}", ""]
    exact = res["exact"] is not None
    ek = "exact answer" if exact else "finest run of the ladder"
    L.append(f"Quantity: {res['label']} (`{res['key']}`), error against the {ek}"
             f"{' (relative)' if res['rel'] else ''}.")
    L.append("")
    sec = [k for k, _ in SECONDARY[s]]
    if len(res["space"]) < 2:
        L.append(f"(One dx only, {res['time_dx'] * 1e3:.4g} mm: no resolution ladder.)")
        L.append("")
    else:
        L.append(f"Resolution ladder (h = {res['space'][0]['h'] / res['space'][0]['dx']:.3g} dx, time-step factor "
                 f"{res['space_factor']:g}):")
        L.append("")
        hdr = "| dx [mm] | particles | steps | wall [s] | " + res["key"] + " | error" + (" vs exact" if exact else "") + \
              " | error vs finest |" + "".join(f" {k} (run) | {k} err vs finest |" for k in sec)
        L.append(hdr)
        L.append("|" + "---|" * (7 + 2 * len(sec)))
        for x in res["space"]:
            L.append(f"| {x['dx'] * 1e3:.4g} | {x['n']} | {x['steps']} | {x['wall']:.1f} | {x['value']:.6g} | "
                     f"{fmt(x['err_exact'])} | {fmt(x['err_ref'])} | " +
                     "".join(f"{fmt(x['q'][k], '.5g')} | {fmt(x['secondary'][k])} | " for k in sec))
        L.append("")
    L.append(f"Time-step ladder (dx = {res['time_dx'] * 1e3:.4g} mm; courant = force_factor = factor):")
    L.append("")
    L.append("| factor | steps | mean step [s] | wall [s] | " + res["key"] + " | error" + (" vs exact" if exact else "") +
             " | error vs finest factor | rms position difference vs finest factor [m] |" +
             "".join(f" {k} err vs finest |" for k in sec))
    L.append("|" + "---|" * (8 + len(sec)))
    for x in res["time"]:
        L.append(f"| {x['factor']:g} | {x['steps']} | {x['dt_mean']:.3g} | {x['wall']:.1f} | {x['value']:.6g} | {fmt(x['err_exact'])} | "
                 f"{fmt(x['err_ref'])} | {fmt(x['pos_rms'])} | " +
                 "".join(f"{fmt(x['secondary'][k])} | " for k in sec))
    L.append("")
    o = lambda v: "-" if v is None else f"{v:.2f}"
    L.append("Observed orders (least-squares slope of log error):")
    L.append("")
    if exact:
        L.append(f"- against dx, error vs the exact answer: {o(res['order_dx_exact'])}")
    L.append(f"- against dx, error vs the finest dx: {o(res['order_dx_ref'])}")
    for x in res.get("other_space", []):
        L.append(f"- against dx at factor {x['factor']:g}, error vs the exact answer: {o(x['order'])} (errors " +
                 ", ".join(f"{e:.3g} at {d * 1e3:.3g} mm" for d, e in zip(x["dx"], x["err"])) + ")")
    if exact:
        L.append(f"- against the time-step factor, error vs the exact answer: {o(res['order_dt_exact'])}")
    L.append(f"- against the time-step factor, {res['key']} vs the finest factor: {o(res['order_dt_ref'])}")
    L.append(f"- against the time-step factor, final positions vs the finest factor: {o(res['order_dt_pos'])}")
    L.append(f"- the same two against the mean step t_end/steps: {o(res['order_dtmean_ref'])} ({res['key']}), "
             f"{o(res['order_dtmean_pos'])} (positions)")
    if res["spread_space"] is not None and res["spread_time"] is not None:
        dom = "spatial" if res["spread_space"] > res["spread_time"] else "temporal"
        L.append(f"- spread of {res['key']} along the dx ladder {res['spread_space']:.3g}, along the dt ladder "
                 f"{res['spread_time']:.3g}: the {dom} error dominates")
    L.append("")
    if res["pareto"]:
        L.append("Cheapest setting for a given error (the runs no other run beats in both wall time and error; "
                 "error " + ("against the exact answer" if exact else "against the finest dx run") +
                 ", every run of the scene):")
        L.append("")
        L.append("| error up to | cheapest run: dx [mm] | factor | wall [s] |")
        L.append("|---|---|---|---|")
        for p in res["pareto"]:
            L.append(f"| {p['err']:.3g} | {p['dx'] * 1e3:.4g} | {p['factor']:g} | {p['wall']:.1f} |")
        L.append("")
    L.append(f"![{s}: error against wall time]({fig_rel})")
    L.append("")
    return L


def cmd_report(args):
    rows = {}
    files = args.rows or [os.path.join(args.runs, n) for n in sorted(os.listdir(args.runs)) if n.endswith(".json")]
    for name in files:
        if name.endswith(".json"):
            with open(name) as f:
                r = json.load(f)
            if "scene" in r and "q" in r:
                rows.setdefault(r["scene"], []).append(r)
    if not rows:
        print(f"accuracy report: error: no run rows in {args.runs}", file=sys.stderr)
        return 1
    os.makedirs(args.figures, exist_ok=True)
    out = []
    if args.head:
        with open(args.head) as f:
            out.append(f.read().rstrip() + "\n")
    summary = ["| scene | order in dx | order in dt factor (quantity vs finest factor) | order in dt factor (positions) "
               "| order in mean step (positions) | total wall [s] |",
               "|---|---|---|---|---|---|"]
    sections, results = [], {}
    total = 0.0
    for s in [k for k in PRIMARY if k in rows]:
        res = analyse(s, rows[s])
        results[s] = res
        fig = os.path.join(args.figures, f"accuracy_{s}.png")
        plot(res, fig)
        rel = os.path.relpath(fig, os.path.dirname(os.path.abspath(args.output)))
        sections += scene_section(res, rel)
        wall = sum(r["wall_seconds"] for r in rows[s])
        total += wall
        o = lambda v: "-" if v is None else f"{v:.2f}"
        if res["order_dx_exact"] is not None:
            odx = f"{res['order_dx_exact']:.2f} (vs exact, {len(res['space'])} dx)"
        elif res["order_dx_ref"] is not None:
            odx = f"{res['order_dx_ref']:.2f} (vs finest, {len(res['space']) - 1} points)"
        else:
            odx = "-"
        summary.append(f"| {s} | {odx} | {o(res['order_dt_ref'])} "
                       f"| {o(res['order_dt_pos'])} | {o(res['order_dtmean_pos'])} | {wall:.0f} |")
    out.append("## Summary\n")
    out.append("\n".join(summary))
    out.append(f"\nSum of the collide wall times: {total:.0f} s over {sum(len(v) for v in rows.values())} runs.\n")
    out.append("\n".join(sections))
    if args.notes:
        with open(args.notes) as f:
            out.append(f.read())
    with open(args.output + ".part", "w") as f:
        f.write("\n".join(out))
    os.replace(args.output + ".part", args.output)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, sort_keys=True, default=float)
    print(f"accuracy report: {args.output} from {sum(len(v) for v in rows.values())} runs")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("spin-init")
    p.add_argument("grid"), p.add_argument("-o", "--output", required=True)
    p.add_argument("--omega", type=float, required=True, help="angular velocity about z [rad/s]")
    p = sub.add_parser("measure")
    p.add_argument("scene", choices=sorted(MEASURE))
    p.add_argument("output", help="collide's output")
    p.add_argument("--input", help="collide's input (rings, spin, collision)")
    p.add_argument("--snapshots", nargs="*", default=[], help="snapshots (wave)")
    p.add_argument("--fourpop", help="fourpop's output (collision)")
    p.add_argument("--json", required=True)
    p = sub.add_parser("report")
    p.add_argument("rows", nargs="*", help="the runs' JSON files (default: every *.json in --runs)")
    p.add_argument("--runs", help="a folder of run JSON files")
    p.add_argument("--figures", required=True)
    p.add_argument("--head", help="text put before the generated sections")
    p.add_argument("--notes", help="text put after them")
    p.add_argument("--json", help="the fitted numbers")
    p.add_argument("-o", "--output", required=True)
    p = sub.add_parser("fit")
    p.add_argument("x"), p.add_argument("y")
    args = ap.parse_args()
    return {"spin-init": cmd_spin_init, "measure": cmd_measure, "report": cmd_report, "fit": cmd_fit}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
