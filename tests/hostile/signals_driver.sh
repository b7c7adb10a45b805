#!/bin/bash
# Drives `slp run --step` through a FIFO for tests/hostile/signals.cases, so that a signal arrives
# at a known place: confirms the first CONFIRM motions, waits until the prompt after them is shown
# (slp is then waiting at it), sends the signals, and passes on slp's output and exit status.
#
# Usage: signals_driver.sh CONFIRM SIGNALS SLP ARGS...
#   SIGNALS: comma-separated names for kill, e.g. INT, or STOP,INT,TERM,CONT (two signals that
#   arrive together: both are pending when slp continues).
# slp's standard output and error are kept in out.txt and err.txt (for the case's `after:` lines)
# and copied to this script's.

set -u
confirm=$1
signals=$2
shift 2

rm -f step.fifo
mkfifo step.fifo
"$@" < step.fifo > out.txt 2> err.txt &
slp=$!
exec 3> step.fifo  # held open: slp sees no end of input

prompts() { grep -o 'step: ' err.txt 2>/dev/null | wc -l; }
# Waits (a bounded number of polls; the runner's wall guard catches a hang) for prompt number $1.
wait_prompt() {
  local tries=0
  while [ "$(prompts)" -lt "$1" ]; do
    tries=$((tries + 1))
    if [ "$tries" -gt 2000 ] || ! kill -0 "$slp" 2>/dev/null; then
      echo "signals_driver: prompt $1 never came" >&2
      break
    fi
    sleep 0.02
  done
}

for ((n = 1; n <= confirm; n++)); do
  wait_prompt "$n"
  echo >&3
done
wait_prompt $((confirm + 1))
for s in ${signals//,/ }; do kill -s "$s" "$slp"; done
wait "$slp"
status=$?
exec 3>&-
cat out.txt
cat err.txt >&2
exit "$status"
