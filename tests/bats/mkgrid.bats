#!/usr/bin/env bats
# mkgrid end to end: the counts it reports, determinism, and every bad
# scene or command line (exit 1: failed run, 2: usage), leaving no output.
bats_require_minimum_version 1.5.0
load common
load clean_failure

# --- what it builds ---------------------------------------------------------

@test "mkgrid: the paper scene has 238,329 + 51,483 particles of 1.2303e-5 kg" {
  run mkgrid --config "$SCENES/paper.toml" -o paper.h5
  assert_success
  assert_output --partial "289812 particles (body 0: 238329, body 1: 51483), particle mass 1.2303e-05 kg"
  assert_file_exists paper.xmf
}

@test "mkgrid: the small scene's counts and the parameters it stores" {
  run mkgrid --config "$SCENES/small.toml" -o small.h5
  assert_success
  assert_output --partial "4542 particles (body 0: 3743, body 1: 799)"
  run h5dump -a /parameters/toml small.h5
  assert_output --partial "spacing = 0.0052"
  assert_output --partial "linking_length = 0.0195  (follows sph.smoothing_length)"
  run h5dump -a /n_particles small.h5
  assert_output --partial "4542"
}

@test "mkgrid: --set overrides the scene file" {
  run mkgrid --config "$SCENES/small.toml" --set scene.geometry=sphere --set target.radius=0.0104 -o s.h5
  assert_success
  assert_output --partial "33 particles (body 0: 33, body 1: 0)"
}

@test "mkgrid: same scene, same bits with 1 and 2 threads" {
  OMP_NUM_THREADS=1 mkgrid --quiet --config "$SCENES/small.toml" -o one.h5
  OMP_NUM_THREADS=2 mkgrid --quiet --config "$SCENES/small.toml" -o two.h5
  run h5diff one.h5 two.h5 /particles /particles
  assert_success
  run h5diff one.h5 two.h5 /parameters /parameters
  assert_success
}

@test "mkgrid: --quiet prints nothing, --version and --help work" {
  run mkgrid --quiet --config "$SCENES/small.toml" -o q.h5
  assert_success
  assert_output ""
  run mkgrid --version
  assert_success
  assert_output --regexp "^mkgrid "
  run mkgrid --help
  assert_success
  assert_output --partial "--config"
}

@test "mkgrid: an existing output needs --force" {
  mkgrid --quiet --config "$SCENES/small.toml" -o out.h5
  before=$(sha256sum out.h5)
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set lattice.spacing=0.008 -o out.h5
  [ "$status" -eq 1 ]
  [[ "$stderr" == "mkgrid: error: output exists; use --force to overwrite it (out.h5)" ]]
  [ "$(sha256sum out.h5)" = "$before" ]
  run mkgrid --quiet --force --config "$SCENES/small.toml" --set lattice.spacing=0.008 -o out.h5
  assert_success
  [ "$(sha256sum out.h5)" != "$before" ]
  [ -z "$(find . -name '*.tmp-*')" ]
}

# --- bad scene files ----------------------------------------------------------

@test "mkgrid: a missing scene file" {
  run --separate-stderr mkgrid --config nothere.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "no such scene file (nothere.toml)"
}

@test "mkgrid: an unreadable scene file (a directory)" {
  # The tests run as root, for whom chmod 000 changes nothing: a directory
  # stands in for a file that cannot be read.
  mkdir adir
  run --separate-stderr mkgrid --config adir -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "(adir)"
}

@test "mkgrid: a scene file that is not TOML" {
  printf 'lattice spacing: 2 mm\n' > bad.toml
  run --separate-stderr mkgrid --config bad.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "(bad.toml:1)"
}

@test "mkgrid: an unknown key, and a key in an unknown section" {
  printf '[lattice]\nspacin = 2e-3\n' > a.toml
  run --separate-stderr mkgrid --config a.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "unknown key 'lattice.spacin'; did you mean 'lattice.spacing'? (a.toml:2)"
  printf '[latice]\nspacing = 2e-3\n' > b.toml
  run --separate-stderr mkgrid --config b.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "unknown key 'latice'; did you mean 'lattice'? (b.toml:1)"
  run --separate-stderr mkgrid --set lattice.spacin=2e-3 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "unknown key 'lattice.spacin'; did you mean 'lattice.spacing'? (--set)"
}

@test "mkgrid: a duplicate key names the file" {
  printf '[lattice]\nspacing = 2e-3\nspacing = 3e-3\n' > dup.toml
  run --separate-stderr mkgrid --config dup.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "(dup.toml:3)"
}

@test "mkgrid: a wrong type" {
  printf '[target]\nradius = "big"\n' > t.toml
  run --separate-stderr mkgrid --config t.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "key 'target.radius' must be a number (t.toml:2)"
  run --separate-stderr mkgrid --set target.radius=big -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "key 'target.radius' must be a number, got 'big' (--set)"
}

@test "mkgrid: a zero or negative radius" {
  for v in 0 -0.1; do
    run --separate-stderr mkgrid --config "$SCENES/small.toml" --set target.radius=$v -o out.h5
    assert_clean_failure 1 mkgrid out.h5 "key 'target.radius' must be in (0.0, inf)"
    run --separate-stderr mkgrid --config "$SCENES/small.toml" --set projectile.radius=$v -o out.h5
    assert_clean_failure 1 mkgrid out.h5 "key 'projectile.radius' must be in (0.0, inf)"
  done
}

@test "mkgrid: a zero or negative spacing" {
  for v in 0 0.0 -2.6e-3; do
    run --separate-stderr mkgrid --config "$SCENES/small.toml" --set lattice.spacing=$v -o out.h5
    assert_clean_failure 1 mkgrid out.h5 "key 'lattice.spacing' must be in (0.0, inf)"
  done
  printf '[lattice]\nspacing = -1e-3\n' > neg.toml
  run --separate-stderr mkgrid --config neg.toml -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "(neg.toml:2)"
}

@test "mkgrid: a spacing larger than a body" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set lattice.spacing=0.04 --set sph.smoothing_length=0.1 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "key 'projectile.radius' (0.030000 m) is smaller than lattice.spacing"
  run --separate-stderr mkgrid --set scene.geometry=box --set box.size=[0.1,0.001,0.02] -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "key 'box.size'"
}

@test "mkgrid: sigma < 0 and R_c <= 0 are refused in any scene" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set clumps.sigma=-0.01 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "key 'clumps.sigma' must be in [0.0, 1.0), got -0.01 (--set)"
  for v in 0 -0.01; do
    run --separate-stderr mkgrid --config "$SCENES/small.toml" --set clumps.radius=$v -o out.h5
    assert_clean_failure 1 mkgrid out.h5 "key 'clumps.radius' must be in (0.0, inf)"
  done
}

@test "mkgrid: an impact parameter that misses" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" --set projectile.impact_parameter=0.09 -o out.h5
  assert_clean_failure 1 mkgrid out.h5 "impact_parameter"
}

# --- bad command lines (exit 2) -----------------------------------------------

@test "mkgrid: usage errors exit 2" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml"
  assert_clean_failure 2 mkgrid out.h5 "--output is required"
  run --separate-stderr mkgrid --no-such-option -o out.h5
  assert_clean_failure 2 mkgrid out.h5
  run --separate-stderr mkgrid --set lattice.spacing -o out.h5
  assert_clean_failure 2 mkgrid out.h5 "--set takes key=value"
  run --separate-stderr mkgrid --set lattice.spacing=1e-3 --set lattice.spacing=2e-3 -o out.h5
  assert_clean_failure 2 mkgrid out.h5 "key 'lattice.spacing' is set twice"
  run --separate-stderr mkgrid --config "$SCENES/small.toml" -o out.xmf
  assert_clean_failure 2 mkgrid out.xmf "must not end in .xmf"
}

@test "mkgrid: an output folder that does not exist" {
  run --separate-stderr mkgrid --config "$SCENES/small.toml" -o nodir/out.h5
  assert_clean_failure 1 mkgrid nodir/out.h5 "output folder does not exist (nodir)"
}

@test "mkgrid: docs/scenes.md lists the keys of --list-keys" {
  mkgrid --list-keys > keys.md
  sed -n '/<!-- BEGIN KEYS/,/<!-- END KEYS/p' "$ROOT/docs/scenes.md" | sed '1d;$d' > documented.md
  run diff keys.md documented.md
  [ "$status" -eq 0 ] || fail "docs/scenes.md is out of date; run tools/update-scenes-doc.sh: $output"
}
