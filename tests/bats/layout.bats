#!/usr/bin/env bats
# The layout of the tree (README.md, "Layout"): lib/ in folders by stage,
# each of which includes only the folders below it that its README names;
# tools/ holds the programs and shell helpers only.

load common

CHECK="$ROOT/tests/bats/helpers/check_layers.sh"

@test "every lib/ folder has its README and includes only what it names" {
  run "$CHECK" "$ROOT/lib"
  assert_success
  assert_output ""
}

@test "the layer check catches an include that runs back up" {
  cp -r "$ROOT/lib" lib
  sed -i '0,/#include "scene.hpp"/s//#include "scene.hpp"\n#include "solver.hpp"/' lib/core/scene_keys.cpp
  run "$CHECK" lib
  assert_failure
  assert_output --partial "lib/core/scene_keys.cpp: includes sph/solver.hpp, but core/ may include only: nothing"
}

@test "the layer check catches a folder without README and a file outside the folders" {
  cp -r "$ROOT/lib" lib
  rm lib/setup/README.md
  touch lib/stray.hpp
  run "$CHECK" lib
  assert_failure
  assert_line "lib/setup: no README.md"
  assert_line "lib/stray.hpp: a file outside the folders of lib"
}

@test "the Makefile builds every folder of lib/" {
  dirs=$(make -s -C "$ROOT" -f - print-dirs <<<'include Makefile
print-dirs: ; @echo $(LIB_DIRS)' 2>/dev/null)
  for d in "$ROOT"/lib/*/; do
    d=${d%/}; d=${d##*/}
    [[ " $dirs " == *" $d "* ]] || fail "lib/$d is not in the Makefile's LIB_DIRS ($dirs)"
  done
}

@test "tools/ holds the programs and shell helpers, no Python" {
  run find "$ROOT/tools" -name '*.py'
  assert_output ""
  for f in "$ROOT"/tools/*; do
    case "$f" in *.cpp|*.sh) ;; *) fail "tools/ holds $f" ;; esac
  done
}

@test "h5py is imported only inside python/dustsph, and every pipeline script imports the package" {
  cd "$ROOT"
  run grep -rlE '^\s*(import h5py|from h5py)' --include='*.py' pipelines tools tests/make-test-data.py tests/bats/helpers python
  assert_success
  assert_output --regexp '^(python/dustsph/[a-z_]+\.py\s*)+$'
  # the report and analysis scripts of the pipelines (bench/ reads text files only)
  for f in pipelines/*/*.py; do
    case "$f" in pipelines/bench/*) continue ;; esac
    grep -qE '^\s*(import dustsph|from dustsph)' "$f" || fail "$f does not use python/dustsph"
  done
}
