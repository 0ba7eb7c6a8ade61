# Assertions on a failed run (docs/model.md Sect. 10): the exit
# status, `tool: error:` on stderr, and no output, sidecar or temporary file
# left behind. Use after `run --separate-stderr`.

# assert_clean_failure STATUS TOOL OUTPUT [MESSAGE]
assert_clean_failure() {
  local want=$1 tool=$2 out=$3 message=${4:-}
  if [ "$status" -ne "$want" ]; then
    fail "exit status $status, expected $want (stderr: $stderr)"
  fi
  if [[ "$stderr" != "$tool: error: "* ]]; then
    fail "stderr does not start with '$tool: error: ': $stderr"
  fi
  if [ -n "$message" ] && [[ "$stderr" != *"$message"* ]]; then
    fail "stderr lacks '$message': $stderr"
  fi
  assert_file_not_exists "$out"
  assert_file_not_exists "${out%.*}.xmf"
  local left
  left=$(find . -name '*.tmp-*' | head -1)
  [ -z "$left" ] || fail "temporary file left behind: $left"
}
