#!/usr/bin/env bats
# The paper sweep (pipelines/paper.mk) end to end at a tiny size: small.toml
# with 0.025 m and 0.015 m bodies, t_end 4 ms, 2 sigmas x 2 velocities, into
# the test's own RUNS and DOCS. Checks the run folders, the digests, the
# tables (every row and column, numbers that parse), the page, the figures,
# that a second make has nothing left to do, and that the report is rebuilt
# from the digests alone (a fresh checkout, without runs/).
load common
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3

sweep() {
  make --no-print-directory -C "$ROOT/pipelines" "$@" RUNS="$BATS_FILE_TMPDIR/runs" DOCS="$BATS_FILE_TMPDIR/docs" \
    SCENE=scenes/small.toml RES=scene SIGMAS="0 0.05" VELOCITIES="10 12.5" T_END=0.004 \
    EXTRA_SET="--set target.radius=0.025 --set projectile.radius=0.015"
}

setup_file() {
  cd "$ROOT"
  sweep -j2 paper > "$BATS_FILE_TMPDIR/sweep.log" 2>&1 || { cat "$BATS_FILE_TMPDIR/sweep.log" >&3; return 1; }
}

@test "paper sweep: one folder per run, with its stages and logs; no seedclumps at sigma 0" {
  R="$BATS_FILE_TMPDIR/runs/scene"
  for d in sigma0_v10_seed1 sigma0_v12.5_seed1 sigma0.05_v10_seed1 sigma0.05_v12.5_seed1; do
    for f in grid.h5 collide.h5 fof.h5 fourpop.h5 fourpop.txt mkgrid.log collide.log fof.log fourpop.log; do
      assert_file_exists "$R/$d/$f"
    done
    assert_file_not_exists "$R/$d/collide.checkpoint.h5"
  done
  assert_file_not_exists "$R/sigma0_v10_seed1/clumps.h5"
  assert_file_exists "$R/sigma0.05_v10_seed1/clumps.h5"
  run grep -c '^table2' "$R/sigma0.05_v12.5_seed1/fourpop.txt"
  assert_output 1
}

@test "paper sweep: table2.csv and table3.csv have every run and column, and the numbers parse" {
  cd "$BATS_FILE_TMPDIR/docs/scene/paper"
  run $PY - <<'PY'
import csv, math
want2 = "phi_sigma v0 E_tot m1 E1 m2 E2 m_pw E_pw N_pw m_sr E_sr N_sr resolution seed".split()
want3 = "phi_sigma v0 kappa kappa_err mu mu_err resolution seed".split()
for name, want in (("table2.csv", want2), ("table3.csv", want3)):
    rows = list(csv.DictReader(open(name)))
    assert list(rows[0].keys()) == want, (name, list(rows[0].keys()))
    keys = sorted((float(r["phi_sigma"]), float(r["v0"])) for r in rows)
    assert keys == [(0.0, 10.0), (0.0, 12.5), (0.05, 10.0), (0.05, 12.5)], keys
    for r in rows:
        assert r["resolution"] == "scene" and r["seed"] == "1", r
        for c in want[:-2]:
            x = float(r[c])                      # raises if it does not parse
            assert name == "table3.csv" or math.isfinite(x), (name, c, r[c])
rows = list(csv.DictReader(open("table2.csv")))
for r in rows:
    assert float(r["m1"]) > 0 and float(r["E_tot"]) > 0, r
    assert float(r["N_pw"]).is_integer() and float(r["N_sr"]).is_integer(), r
print("ok")
PY
  assert_success
  assert_output ok
}

@test "paper sweep: the page and the nine figures appear" {
  D="$BATS_FILE_TMPDIR/docs/scene/paper"
  for k in 1 2 3 4 5 6 7 8 9; do
    assert_file_exists "$D/fig$k.png"
    run $PY -c "import sys; sys.exit(open('$D/fig$k.png','rb').read(8) != b'\x89PNG\r\n\x1a\n')"
    assert_success
    run grep -c "(fig$k.png)" "$D/README.md"
    assert_output 1
  done
  run grep -c '^| [0-9.]* | [0-9.]* | ' "$D/README.md"
  assert_success
  # The five findings: each verdict follows from its checks (a ? makes it
  # undecided, all ticks yes, some partly, none no), and the checks from this
  # sweep's tables: at 4 ms every body is still one merged body (m1 = m_tot,
  # no fragment, no power-law fit), so the homogeneous bodies stick at
  # 10 m/s (tick) but do not fragment at 12.5 m/s (cross), nothing falls or
  # grows with phi_sigma, E_sr carries none of E_tot's change, and kappa has
  # no values.
  run $PY - "$D" <<'PY'
import csv, math, re, sys
d = sys.argv[1]
t2 = list(csv.DictReader(open(d + "/table2.csv")))
t3 = list(csv.DictReader(open(d + "/table3.csv")))
for r in t2:  # the premise of the verdicts below
    assert float(r["m2"]) == 0 and float(r["m_pw"]) == 0 and float(r["m_sr"]) == 0, r
    assert float(r["m1"]) == float(t2[0]["m1"]), r
assert all(math.isnan(float(r["kappa"])) for r in t3), t3
rows = {}
for line in open(d + "/README.md"):
    m = re.match(r"^\| ([1-5]) \| (.*) \| \*\*(yes|no|partly|undecided)\*\* \| (.*) \| (yes|no|partly|undecided) \|$", line)
    if m:
        rows[int(m.group(1))] = (m.group(3), [c.strip() for c in m.group(4).split("; ")])
assert sorted(rows) == [1, 2, 3, 4, 5], sorted(rows)
for n, (verdict, checks) in rows.items():
    marks = [c[0] for c in checks]
    assert set(marks) <= set("\u2714\u2718?"), (n, checks)
    want = ("undecided" if "?" in marks else "yes" if set(marks) == {"\u2714"} else
            "partly" if "\u2714" in marks else "no")
    assert verdict == want, (n, verdict, checks)
v1 = rows[1][1]
assert v1[0].startswith("\u2714 sigma 0, v0 10: sticking") and v1[1].startswith("\u2718 sigma 0, v0 12.5: sticking"), v1
assert rows[1][0] == "partly"
assert rows[2][0] == "no" and rows[2][1][-1] == "\u2718 v0 10: the target first breaks at sigma = never", rows[2]
assert rows[3][0] == "no", rows[3]
assert [c for c in rows[4][1] if "E_sr carries" in c] == [c for c in rows[4][1] if c.startswith("\u2718") and "carries 0 %" in c], rows[4]
assert len([c for c in rows[4][1] if "E_sr carries" in c]) == 2 and rows[4][0] in ("no", "partly"), rows[4]
assert rows[5][0] == "undecided" and all("fewer than 2 values" in c for c in rows[5][1]), rows[5]
yes = sum(v == "yes" for v, _ in rows.values())
short = [l for l in open(d + "/README.md") if l.startswith("In short: ")]
assert len(short) == 1 and short[0].startswith("In short: %d of the five findings" % yes), short
print("ok")
PY
  assert_success
  assert_output ok
  run grep -F 'collide wall time per run' "$D/README.md"
  assert_success
  # the kinetic energy left: a row per run (4 runs) with its value at t = 0
  # (the later times lie past this sweep's t_end of 4 ms: –)
  run grep -cE '^\| [0-9.]+ \| [0-9.]+ \| 1 \| [0-9.e+]+ \| – \|' <(grep -A7 -F 'The motion left' "$D/README.md")
  assert_output 4
}

@test "paper sweep: a digest per run, small, with the results, the census, the filling factors and the view" {
  D="$BATS_FILE_TMPDIR/docs/scene/paper/runs"
  for d in sigma0_v10_seed1 sigma0_v12.5_seed1 sigma0.05_v10_seed1 sigma0.05_v12.5_seed1; do
    assert_file_exists "$D/$d.h5"
  done
  run $PY - "$D" "$BATS_FILE_TMPDIR/runs/scene" <<'PY'
import os, sys, h5py, numpy as np
d, r = sys.argv[1], sys.argv[2]
f = h5py.File(os.path.join(d, "sigma0.05_v12.5_seed1.h5"))
src = h5py.File(os.path.join(r, "sigma0.05_v12.5_seed1", "fourpop.h5"))
assert f.attrs["format"] == "dustsph-run-digest" and f.attrs["run"] == "sigma0.05_v12.5_seed1"
for k in ("m1", "E_tot", "N_pw", "outcome"):
    assert f.attrs[k] == src.attrs[k], k
n = f.attrs["n_particles"]
assert f["initial/phi_counts"][:].sum() == n
assert abs(f["final/phi_mass"][:].sum() - f.attrs["m_target"] - f.attrs["m_projectile"]) < 1e-9
assert abs(f["fragments/mass"][:].sum() - f["final/phi_mass"][:].sum()) < 1e-9
img = f["final/view/fragment"][:]
assert img.max() < len(f["final/view/fragment_n_particles"]) and (img >= 0).any()
assert f["run"].attrs["time"] > 0 and "provenance" in f and "power_law" in f
# the kinetic energy in the centre-of-mass frame starts as the approach of the bodies
t, e = f["energy/time"][:], f["energy/kinetic_com"][:]
mt, mp, v0 = f.attrs["m_target"], f.attrs["m_projectile"], f.attrs["v0"]
assert len(t) == len(e) > 2 and t[0] == 0 and (np.diff(t) > 0).all()
assert abs(e[0] / (mt * mp * v0**2 / (2 * (mt + mp))) - 1) < 1e-9, e[0]
assert 0 <= e[-1] < e[0]
assert os.path.getsize(os.path.join(d, "sigma0.05_v12.5_seed1.h5")) < 400e3
print("ok")
PY
  assert_success
  assert_output ok
}

@test "paper sweep: the report is rebuilt from the digests alone, and names the runs not yet complete" {
  cp -r "$BATS_FILE_TMPDIR/docs" "$BATS_TEST_TMPDIR/docs"
  fresh() {
    make --no-print-directory -C "$ROOT/pipelines" "$@" RUNS="$BATS_TEST_TMPDIR/runs" DOCS="$BATS_TEST_TMPDIR/docs" \
      SCENE=scenes/small.toml RES=scene SIGMAS="0 0.05 0.02" VELOCITIES="10 12.5" T_END=0.004 \
      EXTRA_SET="--set target.radius=0.025 --set projectile.radius=0.015"
  }
  rm "$BATS_TEST_TMPDIR"/docs/scene/paper/table2.csv
  run fresh paper-report
  assert_success
  refute_output --partial 'bin/collide'
  assert_output --partial 'runs not yet complete: sigma0.02_v10_seed1 sigma0.02_v12.5_seed1'
  assert_file_exists "$BATS_TEST_TMPDIR/docs/scene/paper/table2.csv"
  run grep -c '^0' "$BATS_TEST_TMPDIR/docs/scene/paper/table2.csv"
  assert_output 4
  run grep -F '| runs not yet complete | sigma0.02_v10_seed1, sigma0.02_v12.5_seed1 |' "$BATS_TEST_TMPDIR/docs/scene/paper/README.md"
  assert_success
}

@test "paper sweep: what is done is not redone; one chosen run prints its rows" {
  run sweep paper
  assert_success
  refute_output --partial 'bin/collide'
  refute_output --partial 'run-digest'
  run --separate-stderr sweep run SIGMA=0.05 V=12.5 SEED=1
  assert_success
  assert_line --regexp '^table2	0.05	12.5	'
  refute_output --partial 'bin/collide'
}

@test "paper sweep: an interrupted collide resumes from its checkpoint on the next make" {
  R="$BATS_TEST_TMPDIR/runs"
  resumable() {
    make --no-print-directory -C "$ROOT/pipelines" paper-runs RUNS="$R" DOCS="$BATS_TEST_TMPDIR/docs" \
      SCENE=scenes/small.toml RES=scene SIGMAS=0.05 VELOCITIES=10 T_END=0.004 \
      EXTRA_SET="--set target.radius=0.025 --set projectile.radius=0.015 --set run.max_steps=15"
  }
  D="$R/scene/sigma0.05_v10_seed1"
  run resumable                      # stops after 15 steps with a checkpoint, no output
  assert_failure
  assert_file_exists "$D/collide.checkpoint.h5"
  assert_file_not_exists "$D/collide.h5"
  run resumable
  run resumable
  assert_success
  assert_file_exists "$D/fourpop.h5"
  assert_file_not_exists "$D/collide.checkpoint.h5"
  run grep -c '^collide: resuming from' "$D/collide.log"
  assert_output 2
}
