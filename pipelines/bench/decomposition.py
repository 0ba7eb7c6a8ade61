#!/usr/bin/python3
"""Sizes a distributed collide (docs/performance.md, "A single run beyond one
machine"): particles, halo and memory per rank, bytes exchanged a step and
the expected step time for a domain decomposition of the paper's collision
at a given lattice spacing, on 8 to 256 ranks.

The bodies are mkgrid's: target and projectile spheres (0.10 m, 0.06 m) on
simple cubic lattices of spacing dx, the projectile's centre at
x = -(R_t + R_p + 1.1 h) (projectile.gap = 1.1), h = 3.75 dx. The particle
counts come out as mkgrid's (289,812 at dx = 2.6 mm, 2,318,350 at 1.3 mm).
The halo of a rank is the particles of other ranks within h of its domain
(a box); on the lattice, a point at (a, b, c) lattice steps outside the box
along the axes is within h if a^2 + b^2 + c^2 <= (h/dx)^2, counted exactly
with a summed-area table of the occupied lattice sites. Three layouts:
  cube   n = N/P particles of a uniform lattice in a cube (the ideal bound)
  slab   P slabs across the collision axis, equal counts
  orb    recursive bisection of the longest side at the median (equal counts)

usage: decomposition.py --dx 1.3e-3 [--dx 6.5e-4] [--ranks 8 16 ... 256]
The cost figures are options with the measured defaults stated in
docs/performance.md.
"""
import argparse
import math

import numpy as np


def lattice_offsets(r):
    """Offsets (a, b, c) >= 0, not all 0, with a^2+b^2+c^2 <= r^2, by kind."""
    g = int(math.floor(r))
    out = []
    for a in range(g + 1):
        for b in range(g + 1):
            for c in range(g + 1):
                if (a or b or c) and a * a + b * b + c * c <= r * r + 1e-9:
                    out.append((a, b, c))
    return out


def occupancy(dx, h, rt=0.10, rp=0.06, gap=1.1):
    """The occupied lattice sites of both bodies on one grid of cell dx."""
    xp = -(rt + rp + gap * h)
    cells = []
    for centre, r in ((0.0, rt), (xp, rp)):
        n = int(r / dx) + 1
        i = np.arange(-n, n + 1)
        X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
        inside = (X * X + Y * Y + Z * Z) * dx * dx <= r * r * (1 + 1e-12)
        # the projectile's lattice is offset by a fraction of dx: its sites
        # stay distinct after flooring to the common grid
        cx = np.floor((X[inside] * dx + centre) / dx + 1e-9).astype(np.int64)
        cells.append((cx, Y[inside].astype(np.int64), Z[inside].astype(np.int64)))
    x = np.concatenate([c[0] for c in cells])
    y = np.concatenate([c[1] for c in cells])
    z = np.concatenate([c[2] for c in cells])
    lo = np.array([x.min(), y.min(), z.min()])
    shape = np.array([x.max(), y.max(), z.max()]) - lo + 1
    occ = np.zeros(shape, dtype=np.uint8)
    occ[x - lo[0], y - lo[1], z - lo[2]] = 1
    assert occ.sum() == len(x), "two sites on one cell"
    return occ


class Counts:
    """Counts of occupied sites in boxes [lo, hi) through a summed-area table."""

    def __init__(self, occ):
        s = np.zeros(tuple(d + 1 for d in occ.shape), dtype=np.int32)
        np.cumsum(occ, axis=0, dtype=np.int32, out=s[1:, 1:, 1:])
        np.cumsum(s[1:, 1:, 1:], axis=1, out=s[1:, 1:, 1:])
        np.cumsum(s[1:, 1:, 1:], axis=2, out=s[1:, 1:, 1:])
        self.s = s
        self.shape = np.array(occ.shape)

    def box(self, lo, hi):
        lo = np.clip(lo, 0, self.shape)
        hi = np.clip(hi, 0, self.shape)
        if np.any(hi <= lo):
            return 0
        s = self.s
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        return int(s[x1, y1, z1] - s[x0, y1, z1] - s[x1, y0, z1] - s[x1, y1, z0]
                   + s[x0, y0, z1] + s[x0, y1, z0] + s[x1, y0, z0] - s[x0, y0, z0])

    def prefix(self, lo, hi, axis):
        """Counts of [lo, hi) cut at every plane lo[axis] < p <= hi[axis] along axis."""
        planes = np.arange(lo[axis] + 1, hi[axis] + 1)
        out = np.empty(len(planes), dtype=np.int64)
        for k, p in enumerate(planes):
            h2 = hi.copy()
            h2[axis] = p
            out[k] = self.box(lo, h2)
        return planes, out

    def halo(self, lo, hi, offsets):
        """Sites outside [lo, hi) within the lattice distance of the box."""
        n = 0
        for a, b, c in offsets:
            # the sites at exactly (a, b, c) steps out along the axes, on
            # every side where a step is non-zero; spans the box's extent
            # along the axes where the step is zero
            for sx in ((-1, 1) if a else (0,)):
                for sy in ((-1, 1) if b else (0,)):
                    for sz in ((-1, 1) if c else (0,)):
                        blo, bhi = [], []
                        for d, (st, sg) in enumerate(((a, sx), (b, sy), (c, sz))):
                            if st == 0:
                                blo.append(lo[d]); bhi.append(hi[d])
                            elif sg < 0:
                                blo.append(lo[d] - st); bhi.append(lo[d] - st + 1)
                            else:
                                blo.append(hi[d] + st - 1); bhi.append(hi[d] + st)
                        n += self.box(np.array(blo), np.array(bhi))
        return n


def orb(counts, lo, hi, parts):
    """Recursive bisection at the median along the longest side."""
    if parts == 1:
        return [(lo, hi)]
    axis = int(np.argmax(hi - lo))
    planes, pre = counts.prefix(lo, hi, axis)
    total = pre[-1]
    want = total * (parts // 2) / parts
    k = int(np.argmin(np.abs(pre - want)))
    cut = planes[k]
    h1, l2 = hi.copy(), lo.copy()
    h1[axis] = cut
    l2[axis] = cut
    return orb(counts, lo, h1, parts // 2) + orb(counts, l2, hi, parts - parts // 2)


def slabs(counts, parts):
    lo, hi = np.zeros(3, dtype=np.int64), counts.shape.astype(np.int64)
    planes, pre = counts.prefix(lo, hi, 0)
    cuts = [0] + [int(planes[np.argmin(np.abs(pre - pre[-1] * k / parts))]) for k in range(1, parts)] + [int(hi[0])]
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        l, u = lo.copy(), hi.copy()
        l[0], u[0] = a, b
        out.append((l, u))
    return out


def cube_halo(n, offsets):
    """Halo sites of a cube of n lattice sites (side L = n^(1/3), the ideal)."""
    L = n ** (1.0 / 3.0)
    tot = 0.0
    for a, b, c in offsets:
        zeros = (a == 0) + (b == 0) + (c == 0)
        sides = 2 ** (3 - zeros)
        tot += sides * L ** zeros
    return tot


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, action="append", required=True)
    ap.add_argument("--h-over-dx", type=float, default=3.75)
    ap.add_argument("--ranks", type=int, nargs="+", default=[8, 16, 32, 64, 128, 256])
    # measured on the paper scene, one thread (docs/performance.md, the
    # scenes' table: 0.514 s a step for 289,812 particles, of which 0.018 s
    # search, 0.464 forces, 0.032 integration)
    ap.add_argument("--us-owned", type=float, default=0.514e6 / 289812, help="us a step an owned particle, one core")
    ap.add_argument("--us-ghost", type=float, default=0.018e6 / 289812, help="us a step a halo particle (binned, sorted)")
    ap.add_argument("--record", type=int, default=128, help="bytes sent a halo particle a step (lib/sph/neighbour_records.hpp)")
    ap.add_argument("--bytes-per-particle", type=float, default=909.0, help="peak memory a particle (collide, 2.3 M)")
    ap.add_argument("--bandwidth", type=float, default=1.0e9, help="bytes/s a rank")
    ap.add_argument("--latency", type=float, default=2e-6, help="s a message")
    ap.add_argument("--cores-per-rank", type=int, default=1)
    args = ap.parse_args()

    offsets = lattice_offsets(args.h_over_dx)
    print("| N | ranks | particles / rank | halo / rank: cube | slab (max) | orb (mean, max) "
          "| memory / rank (orb max) | sent / rank a step (orb max) | compute / step | halo + network / step | efficiency |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for dx in args.dx:
        occ = occupancy(dx, args.h_over_dx * dx)
        counts = Counts(occ)
        N = int(occ.sum())
        del occ
        full = (np.zeros(3, dtype=np.int64), counts.shape.astype(np.int64))
        for P in args.ranks:
            n = N / P
            fc = cube_halo(n, offsets) / n
            sl = slabs(counts, P)
            sc = [counts.box(l, u) for l, u in sl]
            # slabs thinner than a lattice plane cannot hold N/P each: no figure
            fs = (f"{max(counts.halo(l, u, offsets) / k for (l, u), k in zip(sl, sc)):.2f}"
                  if min(sc) > 0.5 * n else "-")
            dom = orb(counts, full[0], full[1], P)
            own = np.array([counts.box(l, u) for l, u in dom], dtype=float)
            halo = np.array([counts.halo(l, u, offsets) for l, u in dom], dtype=float)
            f = halo / own
            worst = int(np.argmax(halo))
            mem = (own[worst] + halo[worst]) * args.bytes_per_particle
            sent = halo.max() * args.record
            c = args.cores_per_rank
            t_comp = own.max() * args.us_owned * 1e-6 / c
            msgs = 26 + 2 * math.ceil(math.log2(P))  # face/edge/corner neighbours, the time step's allreduce
            t_halo = halo.max() * (args.us_ghost * 1e-6 / c + args.record / args.bandwidth) + msgs * args.latency
            eff = (N * args.us_owned * 1e-6 / (P * c)) / (t_comp + t_halo)
            print(f"| {N:,} | {P} | {n:,.0f} | {fc:.2f} | {fs} | {f.mean():.2f}, {f.max():.2f} "
                  f"| {mem / 2**20:,.0f} MiB | {sent / 2**20:.2f} MiB | {t_comp * 1e3:.1f} ms | {t_halo * 1e3:.2f} ms | {eff:.2f} |")


if __name__ == "__main__":
    main()
