#!/usr/bin/env bats
# Slips that gave a run that looks fine and is wrong, or lost work without
# a word: each is refused or said now (docs/scenes.md "Which stage owns a
# key", docs/exit-status.md).
load common
load clean_failure
bats_require_minimum_version 1.5.0

PY=/usr/bin/python3
TINY=(--set target.radius=0.03 --set projectile.radius=0.02 --set run.t_end=0.002)

grid() { mkgrid --config "$SCENES/small.toml" "${TINY[@]}" -o "$1" --quiet "${@:2}"; }

# --- 1. a later stage does not contradict the particle file --------------------

@test "collide refuses --set of the lattice or the bodies that differ from the file, naming the key and mkgrid" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --set lattice.spacing=1e-3
  assert_clean_failure 1 collide out.h5 "key 'lattice.spacing' describes the particles of in.h5 and belongs to mkgrid"
  [[ "$stderr" == *"(--set)" ]] || fail "$stderr"
  run --separate-stderr collide in.h5 -o out.h5 --set target.radius=0.5
  assert_clean_failure 1 collide out.h5 "key 'target.radius' describes the particles of in.h5 and belongs to mkgrid"
  [[ "$stderr" == *"0.03 in the file, 0.5 asked"* ]] || fail "$stderr"
}

@test "collide refuses a scene file of other bodies (paper.toml on a small-scene file), naming its line" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --config "$SCENES/paper.toml"
  assert_clean_failure 1 collide out.h5 "key 'lattice.spacing' describes the particles of in.h5 and belongs to mkgrid"
  [[ "$stderr" == *"target.radius"*"projectile.radius"* ]] || fail "the other keys are not named: $stderr"
  [[ "$stderr" == *"(${SCENES}/paper.toml:8)" ]] || fail "$stderr"
}

@test "the same scene file at every stage, and --set of the stage's own keys, still run; /parameters holds the file's values" {
  BODIES=(--set target.radius=0.03 --set projectile.radius=0.02)
  mkgrid --config "$SCENES/small.toml" "${BODIES[@]}" -o grid.h5 --quiet
  seedclumps grid.h5 -o clumps.h5 --quiet --config "$SCENES/small.toml" "${BODIES[@]}" --set clumps.sigma=0.02 > /dev/null
  # the scene's lattice and bodies equal the file's; its clumps.sigma (0) does not
  run --separate-stderr collide clumps.h5 -o out.h5 --quiet --config "$SCENES/small.toml" "${BODIES[@]}"
  assert_clean_failure 1 collide out.h5 "key 'clumps.sigma' describes the particles of clumps.h5 and belongs to seedclumps"
  run --separate-stderr collide grid.h5 -o out.h5 --quiet --config "$SCENES/small.toml" "${BODIES[@]}" \
    --set sph.alpha=0.5 --set run.t_end=0.001 --set lattice.spacing=5.2e-3
  [ "$status" -eq 0 ] || fail "$stderr"
  run $PY -c 'import h5py; t = h5py.File("out.h5")["parameters"].attrs["toml"]; print("radius = 0.03" in t, "alpha = 0.5" in t)'
  assert_output "True True"
}

# --- 2. a rerun without --resume does not lose the checkpoint ------------------

@test "collide refuses to start over an existing checkpoint without --resume or --force" {
  grid in.h5
  collide in.h5 -o part.h5 --quiet --set run.max_steps=5 2> /dev/null || true  # exit 0 or, before, 1
  assert_file_exists part.checkpoint.h5
  before=$(sha256sum part.checkpoint.h5)
  run --separate-stderr collide in.h5 -o part.h5 --quiet
  assert_clean_failure 1 collide part.h5 "a checkpoint of this output exists (t = "
  [[ "$stderr" == *"--resume"*"--force"*"(part.checkpoint.h5)" ]] || fail "$stderr"
  [ "$(sha256sum part.checkpoint.h5)" = "$before" ] || fail "the checkpoint changed"
  # --force starts again from the input, and says so
  run --separate-stderr collide in.h5 -o part.h5 --force --quiet
  assert_success
  [[ "$stderr" == *"collide: warning: --force without --resume: removing the checkpoint part.checkpoint.h5"* ]] || fail "$stderr"
  assert_file_not_exists part.checkpoint.h5
  run $PY -c 'import h5py; print(h5py.File("part.h5")["log/step"][0])'
  assert_output "0"
}

@test "a resume with other parameters names the keys that differ" {
  grid in.h5
  collide in.h5 -o part.h5 --quiet --set run.max_steps=5 2> /dev/null || true  # exit 0 or, before, 1
  assert_file_exists part.checkpoint.h5
  run --separate-stderr collide in.h5 -o part.h5 --quiet --resume --set sph.alpha=0.5
  assert_clean_failure 1 collide part.h5 "sph.alpha (1.0 there, 0.5 now)"
}

# --- 3. inconsistent physics is refused before any work ------------------------

@test "collide refuses a smoothing length below the lattice spacing (no neighbours), with the reason" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --set sph.smoothing_length=5e-3
  assert_clean_failure 1 collide out.h5 "gives a particle in the bulk 0 neighbours"
  [[ "$stderr" == *"h > 2 dx = 0.0104 m (--set)" ]] || fail "$stderr"
}

@test "mkgrid refuses fewer than 30 neighbours (h = 1.95 dx: 26), and takes h = 2.1 dx (32)" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set lattice.spacing=0.01 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "gives a particle in the bulk 26 neighbours; SPH needs about 30 or more"
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set lattice.spacing=0.01 --set sph.smoothing_length=0.021 -o ok.h5 --quiet
  assert_success
}

@test "mkgrid refuses phi_min above phi_max and phi_i outside (phi_min + epsilon, phi_max)" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set material.phi_min=0.6 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "material.phi_min = 0.6 must be below material.phi_max = 0.58"
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set material.phi_i=0.9 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "material.phi_i = 0.9 must lie in (phi_min + epsilon, phi_max) = (0.125, 0.58)"
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set material.phi_i=0.12 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "material.phi_i = 0.12 must lie in"
}

@test "collide refuses a body at phi_i = 0.9 that an older mkgrid made" {
  grid in.h5
  # the file an unchecked mkgrid wrote: phi_i = 0.9 in /parameters and in the densities
  $PY - <<'PY'
import h5py
with h5py.File("in.h5", "r+") as f:
    g = f["parameters"]
    g.attrs["toml"] = g.attrs["toml"].replace("phi_i = 0.35", "phi_i = 0.9")
    f["particles/density"][:] = 1800.0
    f["particles/reference_filling_factor"][:] = 0.9
    f["particles/mass"][:] = f["particles/mass"][:] * 0.9 / 0.35
PY
  run --separate-stderr collide in.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "material.phi_i = 0.9 must lie in (phi_min + epsilon, phi_max)"
  [[ "$stderr" == *"(in.h5:/parameters:"* ]] || fail "$stderr"
}

# --- 4. a size guard before mkgrid allocates ----------------------------------

@test "mkgrid refuses a lattice beyond the machine's memory at once, with the figures" {
  # a memory limit, so that a build without the guard fails instead of swapping
  run --separate-stderr bash -c "ulimit -v 4000000; timeout 60 mkgrid --config '$SCENES/small.toml' --set lattice.spacing=1e-5 -o out.h5"
  assert_clean_failure 1 mkgrid out.h5 "the scene gives about 6.37e+11 particles"
  [[ "$stderr" == *" GB in mkgrid and "*" GB in collide; this machine has "*" GB"* ]] || fail "$stderr"
}

# --- 5. fof and fourpop label from the data ------------------------------------

@test "fourpop labels phi_sigma and v0 from the data and refuses --set of them" {
  grid g.h5 --set projectile.velocity=12.5
  seedclumps g.h5 -o c.h5 --quiet --set clumps.sigma=0.03 > /dev/null
  fof c.h5 -o f.h5 --quiet
  run --separate-stderr fourpop f.h5 -o p.h5 --set clumps.sigma=0.05
  assert_clean_failure 1 fourpop p.h5 "key 'clumps.sigma' describes the particles of f.h5 and belongs to seedclumps"
  run --separate-stderr fourpop f.h5 -o p.h5 --set projectile.velocity=10
  assert_clean_failure 1 fourpop p.h5 "key 'projectile.velocity' describes the particles of f.h5 and belongs to mkgrid"
  run --separate-stderr fof c.h5 -o f2.h5 --set clumps.sigma=0.05
  assert_clean_failure 1 fof f2.h5 "belongs to seedclumps"
  run --separate-stderr fourpop f.h5 -o p.h5 --quiet
  assert_success
  run $PY -c 'import h5py; a = h5py.File("p.h5").attrs; print(a["phi_sigma"], a["v0"])'
  assert_output "0.03 12.5"
}

@test "fof and fourpop say 'intermediate, t = ... of t_end' for a checkpoint, and fourpop's file records it" {
  grid in.h5
  collide in.h5 -o part.h5 --quiet --set run.max_steps=5 2> /dev/null || true  # exit 0 or, before, 1
  assert_file_exists part.checkpoint.h5
  run --separate-stderr fof part.checkpoint.h5 -o f.h5
  assert_success
  [[ "$stderr" == *"fof: warning: intermediate, t = "*" s of t_end = 0.002 s: the run has not ended (part.checkpoint.h5)"* ]] || fail "$stderr"
  [[ "$output" == *"; intermediate, t = "* ]] || fail "$output"
  run --separate-stderr fourpop f.h5 -o p.h5
  assert_success
  [[ "$stderr" == *"fourpop: warning: the outcome 'sticking' is not the run's: intermediate, t = "*" of t_end = 0.002 s"* ]] || fail "$stderr"
  run $PY -c 'import h5py; a = h5py.File("p.h5").attrs; print(a["state"], a["t_end"])'
  assert_output "intermediate 0.002"
  # the finished run is final and gives no warning
  collide in.h5 -o part.h5 --quiet --resume
  fof part.h5 -o f2.h5 --quiet
  run --separate-stderr fourpop f2.h5 -o p2.h5 --quiet
  assert_success
  [[ "$stderr" != *"intermediate"* ]] || fail "$stderr"
  run $PY -c 'import h5py; print(h5py.File("p2.h5").attrs["state"])'
  assert_output "final"
}

# --- 6. messages -------------------------------------------------------------------

@test "a missing file and a file that cannot be read get different messages" {
  run --separate-stderr collide nothere.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "no such file (nothere.h5)"
  cp "$DATA/tiny.h5" locked.h5
  chmod 000 locked.h5
  if [ "$(id -u)" -eq 0 ]; then
    command -v setpriv > /dev/null || skip "root without setpriv cannot be refused a file"
    as_other=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  else
    as_other=()
  fi
  run --separate-stderr "${as_other[@]}" "$ROOT/bin/collide" locked.h5 -o out.h5
  assert_clean_failure 1 collide out.h5 "cannot read file: Permission denied (locked.h5)"
}

@test "a cross-key error names the source of the key that was set (--set), not the stored parameters" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --set integrator.scheme=heun
  assert_clean_failure 1 collide out.h5 "needs integrator.scheme"
  [[ "$stderr" == *"(--set)" ]] || fail "$stderr"
}

@test "a non-finite value is reported by particle id and component, not by flat element index" {
  run --separate-stderr collide "$DATA/nan_position.h5" -o out.h5
  assert_clean_failure 1 collide out.h5 "dataset /particles/position holds a non-finite value for particle id 2 (row 2), component y"
  # the fragment catalogue likewise, by fragment and component
  grid g.h5
  fof g.h5 -o f.h5 --quiet
  $PY -c 'import h5py; f = h5py.File("f.h5", "r+"); v = f["fragments/velocity"]; v[1, 2] = float("nan")'
  run --separate-stderr fourpop f.h5 -o p.h5
  assert_clean_failure 1 fourpop p.h5 "dataset /fragments/velocity holds a non-finite value for fragment 1, component z (f.h5)"
}

@test "a misspelt key gets the nearest known key" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --set sph.smothing_length=0.02
  assert_clean_failure 1 collide out.h5 "unknown key 'sph.smothing_length'; did you mean 'sph.smoothing_length'? (--set)"
  printf '[integrator]\ncourrant = 0.2\n' > s.toml
  run --separate-stderr collide in.h5 -o out.h5 --config s.toml
  assert_clean_failure 1 collide out.h5 "did you mean 'integrator.courant'? (s.toml:2)"
}

@test "snapshot times beyond t_end are said, not dropped silently" {
  grid in.h5
  run --separate-stderr collide in.h5 -o out.h5 --quiet --set 'run.snapshots=[0.001, 0.5]'
  assert_success
  [[ "$stderr" == *"collide: warning: run.snapshots 0.5 s lies beyond run.t_end = 0.002 s"* ]] || fail "$stderr"
  assert_file_exists out.snap000.h5
}

# --- 7. smaller ----------------------------------------------------------------

@test "the README's worked example writes only where .gitignore covers it" {
  outs=$(sed -n '/^## A worked example/,/^## /p' "$ROOT/README.md" | grep -o -- '-o [^ ]*' | cut -c4-)
  [ -n "$outs" ] || fail "no -o in the worked example"
  for o in $outs; do
    [[ "$o" == */* ]] || fail "the example writes $o into the repository root"
    git -C "$ROOT" check-ignore -q "$o" || fail "$o is not covered by .gitignore"
  done
  git -C "$ROOT" check-ignore -q grid.h5 || fail "an .h5 in the repository root is not ignored"
}

@test "the README says how long the paper-scene collide takes, and which files have a .xmf" {
  example=$(sed -n '/^## A worked example/,/^## /p' "$ROOT/README.md" | tr '\n' ' ')
  [[ "$example" == *"collide"*"minutes"* ]] || fail "no wall time for collide in the worked example"
  [[ "$example" != *"Each \`.h5\` has a \`.xmf\`"* ]] || fail "the README still says every .h5 has a .xmf"
  grid g.h5
  fof g.h5 -o f.h5 --quiet
  fourpop f.h5 -o p.h5 --quiet
  assert_file_exists g.xmf
  assert_file_exists f.xmf
  assert_file_not_exists p.xmf
  [[ "$example" == *"fourpop"*"no \`.xmf\`"* ]] || fail "the README does not say fourpop's file has no .xmf"
}

@test "--list-keys says which stage sets a key and which tools read it" {
  run mkgrid --list-keys
  assert_success
  assert_line --index 0 "| key | type | default | range | unit | set by | read by | meaning |"
  assert_output --partial "| \`clumps.sigma\` | real | \`0.0\` | [0, 1) | 1 | seedclumps | seedclumps, fourpop"
  assert_output --partial "| \`lattice.spacing\` | real | \`0.0026\` | (0, inf) | m | mkgrid |"
}

@test "fof says '1 fragment', not '1 fragments'" {
  grid in.h5
  run fof in.h5 -o f.h5 --set fof.linking_length=1
  assert_success
  assert_output --partial "1 fragment (0 single particles)"
}
