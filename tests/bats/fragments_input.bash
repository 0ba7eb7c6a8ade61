# Inputs for the fof and fourpop tests, made from a mkgrid file.

PY=/usr/bin/python3

# make_bodies OUT [--set key=value ...]: the small scene coarsened to 638
# particles (515 + 123), two separated bodies; h = 2.1 dx, just above the
# 2 dx that gives a particle 30 neighbours or more.
make_bodies() {
  mkgrid --config "$SCENES/small.toml" --set lattice.spacing=0.01 --set sph.smoothing_length=0.021 -o "$@" --quiet
}

# make_clustered IN OUT: IN's particles rearranged into lattice blocks of
# 300, 100, 40, 20, 20, 10, 5, 3, 2, 2 particles (spacing 0.01 m < h) one
# metre apart, and the other 136 particles as singles one metre apart, with
# seeded random velocities.
make_clustered() {
  cp "$1" "$2"
  $PY - "$2" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r+")
n = f["particles/id"].shape[0]
sizes = [300, 100, 40, 20, 20, 10, 5, 3, 2, 2]
pos = np.zeros((n, 3))
i = 0
for g, k in enumerate(sizes):
    j = np.arange(k)
    pos[i:i + k] = np.c_[j % 5, (j // 5) % 5, j // 25] * 0.01 + [g * 1.0, 0, 0]
    i += k
for s in range(n - i):
    pos[i + s] = [len(sizes) + s, 5.0, 0]
f["particles/position"][...] = pos
f["particles/velocity"][...] = np.random.default_rng(1).normal(0, 2, (n, 3))
PY
}
