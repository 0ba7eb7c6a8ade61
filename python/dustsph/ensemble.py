"""The outcome of a collision as a probability over realisations.

An ensemble is a set of runs (speed v [m/s], fragmented or not). The
probability of fragmentation is modelled as a logistic curve

    P(fragment | v) = 1 / (1 + exp(-(v - v50) / s))

whose midpoint v50 [m/s] is the threshold and whose scale s [m/s] sets the
width of the transition, reported as w = v84 - v16 = 2 s ln(0.84/0.16)
(the speeds where P is 16 and 84 %). Both are fitted by maximum likelihood
(Bernoulli likelihood of the runs' outcomes). Their 68 % intervals are
profile-likelihood intervals: the values where the negative log-likelihood,
minimised over the other parameter, rises by 1/2 above its minimum
(evaluated on a grid of both, fit()).

The scale is held within [S_MIN, S_MAX]: with outcomes that separate
completely in v (every run below some speed sticks, every one above
fragments) the likelihood grows without bound as s -> 0, and the data then
say only that v50 lies in the gap, which the profile interval gives. An
interval that reaches the end of the speeds searched is reported open
(lower bound -inf or upper bound +inf): the runs do not bracket v50.
"""
import math

import numpy as np

S_MIN = 0.02   # m/s: the smallest scale fitted (below the speeds' spacing)
S_MAX = 20.0   # m/s
WIDTH_PER_SCALE = 2.0 * math.log(0.84 / 0.16)  # w = v84 - v16 in units of s
CRITICAL_RISE = 0.5  # rise of -ln L that bounds a one-parameter 68 % interval
FRAG = 0.80  # m1/m_tot at or below which a run fragments (as the threshold's bisection)
STICK = 0.95  # m1/m_tot at or above which a run sticks; in between the run is shown as such


def outcome(m1_over_mtot):
    """'fragment', 'stick' or 'between' for a run's m1/m_tot."""
    if m1_over_mtot <= FRAG:
        return "fragment"
    return "stick" if m1_over_mtot >= STICK else "between"


def negative_log_likelihood(v50, s, v, k):
    """-ln L of outcomes k (1 fragmented, 0 not) at speeds v for the logistic (v50, s)."""
    z = (np.asarray(v, float) - v50) / s
    k = np.asarray(k, float)
    # -ln P = ln(1 + e^-z), -ln(1 - P) = ln(1 + e^z), in a form that does not overflow
    return float(np.sum(k * np.logaddexp(0.0, -z) + (1.0 - k) * np.logaddexp(0.0, z)))


def _nll_grid(v50, s, speeds, n_frag, n_not):
    """-ln L on the grid v50 (rows) x s (columns), from the counts of
    fragmented and other runs at each distinct speed."""
    z = (speeds[None, None, :] - v50[:, None, None]) / s[None, :, None]
    return np.sum(n_frag * np.logaddexp(0.0, -z) + n_not * np.logaddexp(0.0, z), axis=2)


def _interval(grid, values, minimum):
    """The range of grid where values <= minimum + CRITICAL_RISE, open (+-inf)
    where it reaches the grid's end."""
    inside = np.nonzero(values <= minimum + CRITICAL_RISE)[0]
    lo_i, hi_i = inside[0], inside[-1]
    lo = -math.inf if lo_i == 0 else float(grid[lo_i])
    hi = math.inf if hi_i == len(grid) - 1 else float(grid[hi_i])
    return lo, hi


def fit(v, k, step=0.005, n_scales=241):
    """Maximum-likelihood logistic fit of outcomes k (1: fragmented) at speeds v.

    Returns a dict: v50 and its 68 % interval (v50_lo, v50_hi), the width
    w = v84 - v16 and its interval (width_lo, width_hi; 0 and inf where
    open), n runs, n fragmented, and 'bracketed' (whether the runs hold
    outcomes on both sides). The likelihood is evaluated on a grid: v50 in
    steps of `step` m/s over the speeds' range and half of it (at least
    2 m/s) beyond, s on n_scales log-spaced values in [S_MIN, S_MAX]; the
    profiles are the grid's minima along the other parameter."""
    v = np.asarray(v, float)
    k = np.asarray(k, int)
    if len(v) == 0:
        raise ValueError("no runs to fit")
    speeds = np.unique(v)
    n_frag = np.array([k[v == u].sum() for u in speeds], float)
    n_not = np.array([(v == u).sum() for u in speeds], float) - n_frag
    pad = max(2.0, 0.5 * (v.max() - v.min()))
    grid = np.arange(v.min() - pad, v.max() + pad + step / 2, step)
    scales = np.exp(np.linspace(math.log(S_MIN), math.log(S_MAX), n_scales))
    nll = _nll_grid(grid, scales, speeds, n_frag, n_not)
    prof = nll.min(axis=1)       # of v50, minimised over s
    s_prof = nll.min(axis=0)     # of s, minimised over v50
    best = prof.min()
    # on a flat minimum (complete separation) take the middle of the flat part
    flat = np.nonzero(prof <= best + 1e-9)[0]
    i = int(flat[len(flat) // 2])
    v50 = float(grid[i])
    s = float(scales[int(np.argmin(nll[i]))])
    lo, hi = _interval(grid, prof, best)
    w_lo, w_hi = _interval(scales, s_prof, best)
    return {"n": int(len(v)), "n_fragment": int(k.sum()), "v50": v50, "v50_lo": lo, "v50_hi": hi,
            "width": WIDTH_PER_SCALE * s, "width_lo": WIDTH_PER_SCALE * w_lo if w_lo > -math.inf else 0.0,
            "width_hi": WIDTH_PER_SCALE * w_hi, "bracketed": bool(0 < k.sum() < len(k))}


def probability(v, v50, width):
    """The fitted P(fragment | v) for plotting (width = v84 - v16)."""
    s = max(width / WIDTH_PER_SCALE, 1e-9)
    return 1.0 / (1.0 + np.exp(-(np.asarray(v, float) - v50) / s))


def summarise(runs):
    """The fit line of an ensemble from its runs (rows of ensemble.py's
    runs.csv, strings): counts, v50 and the width with their intervals (v50
    empty where the interval is open), the latest break-up, the largest
    change of the largest fragment over the runs' last census window and
    the largest mass fraction at or above phi_max at the end."""
    from .tables import fmt  # noqa: E402 (tables imports numpy only)
    v = [float(r["v0"]) for r in runs]
    k = [1 if r["outcome"] == "fragment" else 0 for r in runs]
    f = fit(v, k)
    floats = lambda key: [float(r[key]) for r in runs if r.get(key, "") not in ("", "nan")]
    breaks, changes, above = floats("t_breakup"), floats("m1_change_last"), floats("f_above_phi_max")
    closed = f["v50_lo"] > -math.inf and f["v50_hi"] < math.inf
    return {"n": f["n"], "n_fragment": f["n_fragment"], "n_between": sum(r["outcome"] == "between" for r in runs),
            "speeds": " ".join("%g" % u for u in sorted(set(v))),
            "v50": "%.3f" % f["v50"] if closed else "",
            "v50_lo": fmt(round(f["v50_lo"], 3)), "v50_hi": fmt(round(f["v50_hi"], 3)),
            "width": "%.3f" % f["width"] if closed else "", "width_lo": fmt(round(f["width_lo"], 3)),
            "width_hi": fmt(round(f["width_hi"], 3)),
            "t_end": " ".join(sorted(set(r["t_end"] for r in runs))),
            "t_breakup_max": "%.3f" % max(breaks) if breaks else "",
            "m1_change_max": "%.4f" % max(changes) if changes else "",
            "f_above_phi_max_max": "%.4f" % max(above) if above else "",
            "collide_version": " ".join(sorted(set(r.get("collide_version", "?") for r in runs)))}
