"""Quantities the reports derive from the particle arrays and step logs."""
import math

import numpy as np


def kinetic_energy_com(m, v):
    """The kinetic energy in the centre-of-mass frame, sum m |v - v_cm|^2 / 2 [J]:
    the motion left once the bulk motion is taken out."""
    vcm = (m[:, None] * v).sum(0) / m.sum()
    return 0.5 * (m * ((v - vcm) ** 2).sum(1)).sum()


def bulk_energy(m, v):
    """(E_com, E_kin) [J]: the kinetic energy of the centre-of-mass motion,
    |P|^2 / (2 M), what a merged body keeps; and the whole kinetic energy."""
    p = (m[:, None] * v).sum(0)
    e0 = 0.5 * (m * (v ** 2).sum(1)).sum()
    return float((p ** 2).sum() / (2 * m.sum())), float(e0)


def log_kinetic_com(log, total_mass):
    """From collide's step log: E_kin - |P|^2 / (2 M) at every logged step [J]."""
    return log["kinetic_energy"] - (log["momentum"] ** 2).sum(axis=1) / (2 * total_mass)


def ranks(a):
    """Ranks from 0 with ties at their mean rank."""
    a = np.asarray(a, float)
    order = np.argsort(a, kind="mergesort")
    r = np.empty(len(a))
    i = 0
    while i < len(a):
        j = i
        while j + 1 < len(a) and a[order[j + 1]] == a[order[i]]:
            j += 1
        r[order[i:j + 1]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(x, y):
    """Spearman's rank correlation of the finite pairs (nan for fewer than 2,
    0 where one of them is constant)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if len(x) < 2:
        return math.nan
    rx, ry = ranks(x), ranks(y)
    if rx.std() == 0 or ry.std() == 0:
        return 0.0
    return float(np.corrcoef(rx, ry)[0, 1])
