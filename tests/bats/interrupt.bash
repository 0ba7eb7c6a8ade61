# Interrupting a tool at a known place: its input (or scene file) is a FIFO
# that nobody writes, so the tool waits in open() until the signal comes.

# interrupt_waiting SIGNAL FIFO TOOL ARGS...: starts the tool with stderr in
# err.txt, sends SIGNAL once it waits on FIFO, and sets $status and $stderr.
# A tool still alive a second later is killed and the test fails.
interrupt_waiting() {
  local sig=$1 fifo=$2
  shift 2
  mkfifo "$fifo"
  "$@" 2> err.txt &
  local pid=$!
  sleep 0.5
  kill -"$sig" "$pid"
  local i
  for i in 1 2 3 4 5 6 7 8 9 10; do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid"
    wait "$pid" || true
    fail "$1 did not stop on SIG$sig"
  fi
  status=0
  wait "$pid" || status=$?
  stderr=$(cat err.txt)
}
