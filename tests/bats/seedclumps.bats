#!/usr/bin/env bats
# seedclumps end to end: what it changes and keeps, the sigma row it prints,
# determinism, and every bad input (data_small/, made by
# tests/make-test-data.py) or parameter, leaving no output.
bats_require_minimum_version 1.5.0
load common
load clean_failure

small_grid() {
  mkgrid --quiet --config "$SCENES/small.toml" -o grid.h5
}

# h5py check of one expression over the file $1 (Debian's Python has h5py).
h5check() {
  /usr/bin/python3 -c "import sys, h5py, numpy as np; f = h5py.File(sys.argv[1], 'r'); sys.exit(0 if ($2) else 1)" "$1"
}

# --- what it does -------------------------------------------------------------

@test "seedclumps: keeps masses and positions, changes density and phi0, fills the clumps" {
  small_grid
  run seedclumps grid.h5 -o c.h5 --set clumps.sigma=0.03
  assert_success
  for d in mass position velocity id body; do
    run h5diff grid.h5 c.h5 /particles/$d /particles/$d
    assert_success
  done
  for d in density reference_filling_factor clump; do
    run h5diff -q grid.h5 c.h5 /particles/$d /particles/$d
    assert_failure 1
  done
  h5check c.h5 "(f['particles/clump'][:] >= 0).all()"
  h5check c.h5 "np.allclose(f['particles/density'][:], 2000 * f['particles/reference_filling_factor'][:], rtol=1e-15)"
  h5check c.h5 "f['clumps'].attrs['n_clumps'] == f['particles/clump'][:].max() + 1"
  h5check c.h5 "list(f['provenance']) == ['000_mkgrid', '001_seedclumps'] and f['provenance/001_seedclumps'].attrs['seed'] == 1"
  assert_file_exists c.xmf
}

@test "seedclumps: reports its sigma row" {
  small_grid
  run seedclumps grid.h5 -o c.h5 --set clumps.sigma=0.03
  assert_success
  assert_line --index 0 "$(printf 'sigma_algorithmic\tsigma_std\tsigma_fwhm\tsigma_fwhm_smoothed\tclumps\tphi_min\tphi_max')"
  assert_line --index 1 --regexp "^0\.0300	0\.0[0-9]+	[0-9.]+	[0-9.]+	[0-9]+	0\.[0-9]+	0\.[0-9]+$"
  h5check c.h5 "f['clumps'].attrs['sigma_algorithmic'] == 0.03 and 0.02 < f['clumps'].attrs['sigma_std'] < 0.04"
}

@test "seedclumps: same seed, same bits with 1 and 2 threads" {
  small_grid
  OMP_NUM_THREADS=1 seedclumps --quiet grid.h5 -o one.h5 --set clumps.sigma=0.05
  OMP_NUM_THREADS=2 seedclumps --quiet grid.h5 -o two.h5 --set clumps.sigma=0.05
  run h5diff one.h5 two.h5 /particles /particles
  assert_success
  run h5diff one.h5 two.h5 /clumps /clumps
  assert_success
}

@test "seedclumps: one seed gives one clump pattern for every sigma, another seed another" {
  small_grid
  seedclumps --quiet grid.h5 -o a.h5 --set clumps.sigma=0.01
  seedclumps --quiet grid.h5 -o b.h5 --set clumps.sigma=0.05
  seedclumps --quiet grid.h5 -o c.h5 --set clumps.sigma=0.05 --set clumps.seed=2
  run h5diff a.h5 b.h5 /particles/clump /particles/clump
  assert_success
  run h5diff -q b.h5 c.h5 /particles/clump /particles/clump
  assert_failure 1
}

@test "seedclumps: the parameters stored by mkgrid carry over, --set wins" {
  mkgrid --quiet --config "$SCENES/small.toml" --set clumps.sigma=0.02 -o grid.h5
  seedclumps --quiet grid.h5 -o c.h5
  h5check c.h5 "f['clumps'].attrs['sigma_algorithmic'] == 0.02"
  seedclumps --quiet grid.h5 -o d.h5 --set clumps.sigma=0.04
  h5check d.h5 "f['clumps'].attrs['sigma_algorithmic'] == 0.04"
  run h5dump -a /parameters/toml d.h5
  assert_output --partial "sigma = 0.04"
}

@test "seedclumps: policies redraw and clip keep phi in [phi_min, phi_max]" {
  small_grid
  for policy in redraw clip; do
    run --separate-stderr seedclumps grid.h5 -o $policy.h5 --set clumps.sigma=0.3 --set clumps.policy=$policy
    assert_success
    [[ "$stderr" == *"seedclumps: warning: "*"policy $policy applied"* ]]
    h5check $policy.h5 "((f['particles/density'][:] >= 240 * (1 - 1e-12)) & (f['particles/density'][:] <= 1160 * (1 + 1e-12))).all()"
  done
}

@test "seedclumps: an existing output needs --force" {
  small_grid
  seedclumps --quiet grid.h5 -o c.h5 --set clumps.sigma=0.01
  before=$(sha256sum c.h5)
  run --separate-stderr seedclumps grid.h5 -o c.h5 --set clumps.sigma=0.02
  [ "$status" -eq 1 ]
  [[ "$stderr" == "seedclumps: error: output exists; use --force to overwrite it (c.h5)" ]]
  [ "$(sha256sum c.h5)" = "$before" ]
  run seedclumps --quiet --force grid.h5 -o c.h5 --set clumps.sigma=0.02
  assert_success
  h5check c.h5 "f['clumps'].attrs['sigma_algorithmic'] == 0.02"
  [ -z "$(find . -name '*.tmp-*')" ]
}

@test "seedclumps: the output may not be the input, even with --force" {
  cp "$DATA/tiny.h5" in.h5
  before=$(sha256sum in.h5)
  run --separate-stderr seedclumps in.h5 -o in.h5 --force
  [ "$status" -eq 1 ]
  [[ "$stderr" == "seedclumps: error: the output would overwrite the input (in.h5)" ]]
  [ "$(sha256sum in.h5)" = "$before" ]
}

@test "seedclumps: the tiny data file is valid input" {
  run seedclumps "$DATA/tiny.h5" -o c.h5 --set clumps.sigma=0.02
  assert_success
  assert_line --index 1 --regexp "^0\.0200	"
}

# --- bad input files (exit 1) ---------------------------------------------------

@test "seedclumps: a missing input file" {
  run --separate-stderr seedclumps nothere.h5 -o out.h5
  assert_clean_failure 1 seedclumps out.h5 "no such file (nothere.h5)"
}

@test "seedclumps: an unreadable input (a directory)" {
  # The tests run as root, for whom chmod 000 changes nothing: a directory
  # stands in for a file that cannot be read.
  mkdir adir
  run --separate-stderr seedclumps adir -o out.h5
  assert_clean_failure 1 seedclumps out.h5 "is a directory, not a particle file (adir)"
}

@test "seedclumps: an unreadable input (chmod 000), as an unprivileged user" {
  # Root reads any file: as root the tool runs as the unprivileged user
  # nobody (setpriv, util-linux), in a folder of its own that nobody may
  # write (the test's folder is private to root). The same user first reads
  # a readable copy there, so that the failure is the mode's and not the
  # folder's.
  local as_user=() dir
  if [ "$(id -u)" -eq 0 ]; then
    as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
    dir=$(mktemp -d /tmp/dustsph-unreadable.XXXXXX)
    chmod 777 "$dir"
  else
    dir=$(mktemp -d "$BATS_TEST_TMPDIR/unreadable.XXXXXX")
  fi
  cd "$dir"
  cp "$DATA/tiny.h5" readable.h5
  cp "$DATA/tiny.h5" locked.h5
  chmod 644 readable.h5
  chmod 000 locked.h5
  run "${as_user[@]}" "$ROOT/bin/seedclumps" --quiet readable.h5 -o ok.h5 --set clumps.sigma=0.02
  assert_success
  assert_file_exists ok.h5
  run --separate-stderr "${as_user[@]}" "$ROOT/bin/seedclumps" locked.h5 -o out.h5
  assert_clean_failure 1 seedclumps out.h5 "cannot read file: Permission denied (locked.h5)"
  cd "$BATS_TEST_TMPDIR"
  rm -rf "$dir"
}

check_bad() {  # check_bad FILE MESSAGE
  run --separate-stderr seedclumps "$DATA/$1" -o out.h5
  assert_clean_failure 1 seedclumps out.h5 "$2"
  [[ "$stderr" == *"($DATA/$1)" ]] || fail "the message does not name the file: $stderr"
}

@test "seedclumps: not an HDF5 file" { check_bad not_hdf5.h5 "not an HDF5 file"; }
@test "seedclumps: a wrong format name" { check_bad wrong_format.h5 "not a dustsph particle file"; }
@test "seedclumps: a wrong format version" { check_bad wrong_version.h5 "unsupported format version 2"; }
@test "seedclumps: a missing dataset" { check_bad missing_mass.h5 "missing dataset /particles/mass"; }
@test "seedclumps: a dataset of the wrong shape" {
  check_bad wrong_shape.h5 "dataset /particles/velocity has shape 52 x 2, expected 52 x 3"
}
@test "seedclumps: a NaN value" {
  check_bad nan_position.h5 "dataset /particles/position holds a non-finite value for particle id 2 (row 2), component y"
}
@test "seedclumps: an inf value" {
  check_bad inf_velocity.h5 "dataset /particles/velocity holds a non-finite value for particle id 1 (row 1), component y"
}
@test "seedclumps: zero particles" { check_bad zero_particles.h5 "the file holds no particles (N = 0)"; }
@test "seedclumps: a negative mass" {
  check_bad negative_mass.h5 "dataset /particles/mass holds a non-positive value for particle id 3 (row 3)"
}
@test "seedclumps: a zero density" {
  check_bad zero_density.h5 "dataset /particles/density holds a non-positive value for particle id 0 (row 0)"
}
@test "seedclumps: duplicate ids" { check_bad duplicate_ids.h5 "dataset /particles/id holds duplicate ids"; }

# --- bad parameters --------------------------------------------------------------

@test "seedclumps: sigma < 0" {
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.sigma=-0.01
  assert_clean_failure 1 seedclumps out.h5 "key 'clumps.sigma' must be in [0.0, 1.0), got -0.01 (--set)"
  printf '[clumps]\nsigma = -0.02\n' > neg.toml
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --config neg.toml
  assert_clean_failure 1 seedclumps out.h5 "(neg.toml:2)"
}

@test "seedclumps: R_c <= 0" {
  for v in 0 -9.75e-3; do
    run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.radius=$v
    assert_clean_failure 1 seedclumps out.h5 "key 'clumps.radius' must be in (0.0, inf)"
  done
}

@test "seedclumps: an unknown scene key" {
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.sigmaa=0.01
  assert_clean_failure 1 seedclumps out.h5 "unknown key 'clumps.sigmaa'; did you mean 'clumps.sigma'? (--set)"
  printf '[clump]\nsigma = 0.02\n' > u.toml
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --config u.toml
  assert_clean_failure 1 seedclumps out.h5 "unknown key 'clump'; did you mean 'clumps'? (u.toml:1)"
}

@test "seedclumps: an unknown policy" {
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.policy=ignore
  assert_clean_failure 1 seedclumps out.h5 "key 'clumps.policy' must be one of error|redraw|clip"
}

@test "seedclumps: a draw outside the material's range stops the run under policy error" {
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.sigma=0.9
  assert_clean_failure 1 seedclumps out.h5 "drew a filling factor outside [0.12, 0.58]"
}

@test "seedclumps: usage errors exit 2" {
  run --separate-stderr seedclumps -o out.h5
  assert_clean_failure 2 seedclumps out.h5 "INPUT is required"
  run --separate-stderr seedclumps "$DATA/tiny.h5"
  assert_clean_failure 2 seedclumps out.h5 "--output is required"
  run --separate-stderr seedclumps "$DATA/tiny.h5" -o out.h5 --set clumps.sigma
  assert_clean_failure 2 seedclumps out.h5 "--set takes key=value"
}
