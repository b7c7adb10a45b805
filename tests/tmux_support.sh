# The tmux scaffolding of the pseudo-terminal tests (tests/repl/terminal_test.sh,
# tests/define/terminal_test.sh), sourced by them after they set `session` (the tmux session's
# name) and `what` (what ends, for messages): skips without tmux (exit 77, CTest's
# SKIP_RETURN_CODE), makes the scratch folder and a private tmux server that ends with the script,
# and waits that poll the screen a bounded number of times, never a fixed sleep.

if ! command -v tmux >/dev/null 2>&1; then
  echo "tmux is not installed (tools/bootstrap installs it): skipped"
  exit 77
fi

scratch=$(mktemp -d "${TMPDIR:-/tmp}/slp-$session-tty-XXXXXX")
socket="$scratch/tmux.socket"
tmux_() { tmux -S "$socket" "$@"; }
cleanup() {
  tmux_ kill-server >/dev/null 2>&1
  rm -rf "$scratch"
}
trap cleanup EXIT

screen() { tmux_ capture-pane -p -t "$session" 2>/dev/null; }

# Starts the session $session in a COLUMNSxROWS terminal ($1, $2) running the shell command $3. A
# server that is still going away, or one that exits as it starts on a loaded machine ("server
# exited unexpectedly", seen once in CI), can refuse the new session: a few tries.
new_session() {
  for try in 1 2 3 4 5; do
    tmux_ -f /dev/null new-session -d -x "$1" -y "$2" -s "$session" "$3" && return 0
    tmux_ kill-server >/dev/null 2>&1
    sleep 0.5
  done
  fail "tmux could not start a session"
}

fail() {
  echo "FAILED: $1"
  echo "--- the screen:"
  screen
  echo "---"
  exit 1
}

# Waits until the screen shows the fixed string $1 (in at least $2 lines, default 1).
wait_for() {
  want=${2:-1}
  tries=0
  while [ "$tries" -lt 300 ]; do  # 30 s at most: the machine may be busy
    count=$(screen | grep -cF -- "$1")
    [ "$count" -ge "$want" ] && return 0
    tries=$((tries + 1))
    sleep 0.1
  done
  fail "the screen never showed '$1' ($want times)"
}

# Waits until the command has ended and left its exit status in $scratch/status.
wait_for_exit() {
  tries=0
  while [ "$tries" -lt 300 ]; do
    [ -s "$scratch/status" ] && return 0
    tries=$((tries + 1))
    sleep 0.1
  done
  fail "$what did not end"
}
