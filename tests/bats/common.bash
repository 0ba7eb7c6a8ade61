# Shared set-up for the Bats tests: the tools on PATH, a scratch folder.
load '/usr/lib/bats/bats-support/load'
load '/usr/lib/bats/bats-assert/load'
load '/usr/lib/bats/bats-file/load'

ROOT="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
export PATH="$ROOT/bin:$PATH"
# The Python package of the reports (python/dustsph), for the tests' own scripts.
export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"
SCENES="$ROOT/pipelines/scenes"
DATA="$ROOT/data_small"

setup() {
  cd "$BATS_TEST_TMPDIR"
}
