#!/usr/bin/env bats
# pipelines/dissipation/dissipation.py: the velocity-gradient measures against flows whose
# div v and curl v are known, and the run table it writes.
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

# The small scene's bodies, with the velocities set to the field $1 of the
# positions x about the target's centre (a numpy expression, e.g. "-2.0 * x").
flow_file() {
  mkgrid --config "$SCENES/small.toml" -o grid.h5 --quiet
  cp grid.h5 flow.h5
  $PY - "$1" <<'PYEOF'
import sys, h5py, numpy as np
with h5py.File("flow.h5", "r+") as f:
    p = f["particles"]
    target = p["body"][:] == 0
    x = p["position"][:] - p["position"][:][target].mean(0)
    p["velocity"][...] = eval(sys.argv[1])
PYEOF
}

# The median |div v| and |curl v| of the target's interior particles (farther
# than 1.2 h from its surface) against $1 and $2, within 5 % of 6 /s.
measures() {
  $PY - "$ROOT/pipelines/dissipation" "$1" "$2" <<'PYEOF'
import sys, numpy as np
sys.path.insert(0, sys.argv[1])
import dissipation, dustsph
p = dustsph.read_particles("flow.h5")
h = float(p.attrs["smoothing_length"])
x = p["position"]
target = p["body"] == 0
r = np.linalg.norm(x - x[target].mean(0), axis=1)
inner = target & (r < r[target].max() - 1.2 * h)
div, curl = dissipation.velocity_gradient_measures(p)
print("div %.4f curl %.4f inner %d" % (np.median(div[inner]), np.median(curl[inner]), inner.sum()))
assert abs(np.median(div[inner]) - float(sys.argv[2])) <= 0.05 * 6.0
assert abs(np.median(curl[inner]) - float(sys.argv[3])) <= 0.05 * 6.0
PYEOF
}

@test "dissipation: a uniform compression v = -2 x has |div v| = 6 /s and no curl" {
  flow_file "-2.0 * x"
  run measures 6.0 0.0
  assert_success
}

@test "dissipation: a rigid rotation about z at 3 rad/s has no divergence and |curl v| = 6 /s" {
  flow_file "np.stack([-3.0 * x[:, 1], 3.0 * x[:, 0], 0 * x[:, 2]], axis=1)"
  run measures 0.0 6.0
  assert_success
}

@test "dissipation: the table holds every snapshot of each run, and E_int of the final state" {
  mkdir -p run
  mkgrid --config "$SCENES/small.toml" -o run/start.h5 --quiet
  collide run/start.h5 -o run/final.h5 --quiet --set run.t_end=0.004 --set 'run.snapshots=[0.002]'
  run $PY "$ROOT/pipelines/dissipation/dissipation.py" --bin "$ROOT/bin" --csv d.csv --md d.md small=run
  assert_success
  run $PY - <<'PYEOF'
import csv, h5py, numpy as np
rows = list(csv.DictReader(open("d.csv")))
assert [r["time"] for r in rows] == ["0.002", "0.004"], rows
with h5py.File("run/final.h5") as f:
    m, v = f["particles/mass"][:], f["particles/velocity"][:]
vcm = (m[:, None] * v).sum(0) / m.sum()
e = 0.5 * (m * ((v - vcm) ** 2).sum(1)).sum()
assert abs(float(rows[-1]["E_int"]) - e) <= 1e-3 * e, (rows[-1]["E_int"], e)
PYEOF
  assert_success
  assert_file_contains d.md "m1/m_tot"
}
