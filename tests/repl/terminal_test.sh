#!/bin/sh
# `slp repl` in a real pseudo-terminal: drives it in a private tmux server and reads the screen.
# Checks the prompts, tab completion of names, keywords and commands, a block with the
# continuation prompt, an error that does not end the session, Ctrl-D in a block, Ctrl-C in a
# running statement and at the prompt, two signals in one stop, completion by context and into
# subfolders, the history file across two sessions, and a history folder that does not exist. Each
# wait polls the screen a bounded number of times, not a fixed sleep.
#
# Usage: terminal_test.sh SLP_EXECUTABLE DEFINITIONS_DIR (the lay-up cell's folder)
# Exit status: 0 passed, 1 failed, 77 skipped (no tmux: CTest SKIP_RETURN_CODE).

set -u
slp=$1
definitions=$2

session=repl what="slp repl"
. "$(dirname "$0")/../tmux_support.sh"
history="$scratch/history"

# Starts a session in a 120x40 terminal, with its own HOME and history file, in a UTF-8 locale.
start_session() {
  rm -f "$scratch/status"
  new_session 120 40 \
    "cd '$scratch' && env HOME='$scratch' SLP_HISTORY='$history' LC_ALL=C.UTF-8 TERM=screen '$slp' repl \
       --task '$definitions/layup.itask' --states '$definitions/layup.states' \
       --positions '$definitions/layup.pos'; echo \$? > '$scratch/status'; sleep 600"
  wait_for "slp>"
}

# --- The first session ------------------------------------------------------------------------

start_session
wait_for ":help lists the commands"

# An actuator name, then a state name, completed with Tab.
tmux_ send-keys -t repl "MOVE pu" Tab
wait_for "slp> MOVE puma"
tmux_ send-keys -t repl "TO sa" Tab
wait_for "slp> MOVE puma TO SAFE"
tmux_ send-keys -t repl Enter
wait_for "slp>" 2

# A keyword in the case it is typed in; C-u clears the line again.
tmux_ send-keys -t repl "fee" Tab
wait_for "slp> feed-forward"
tmux_ send-keys -t repl C-u

# A block: the continuation prompt until its END, then it runs.
tmux_ send-keys -t repl 'REPEAT 2 TIMES' Enter
wait_for "...>"
tmux_ send-keys -t repl 'PRINT "round ", 1 + 1' Enter
wait_for "...>" 2
tmux_ send-keys -t repl 'END REPEAT' Enter
wait_for "round 2" 2
wait_for "slp>" 3

# Nothing so far was an error; then one is reported and the session goes on.
screen | grep -q "error:" && fail "an error before the one the test makes"
tmux_ send-keys -t repl 'MOVE pumaa TO start' Enter
wait_for "error: unknown actuator \`pumaa\`; did you mean \`puma\`?"
tmux_ send-keys -t repl 'PRINT "still ", "here"' Enter
wait_for "still here"

# Characters outside ASCII are kept as typed (issue 24: libedit in the "C" locale dropped them, so
# `PRINT "größe ä"` printed `gre `), in a string and in the error about a name.
tmux_ send-keys -t repl 'PRINT "größe ä"' Enter
wait_for "größe ä" 2
tmux_ send-keys -t repl 'LET länge = 5' Enter
wait_for "\`ä\` in \`länge\` is not allowed"

# A command and its arguments completed: `:pa` to `:pair`, a state, a sensor.
tmux_ send-keys -t repl ":pa" Tab
wait_for "slp> :pair"
tmux_ send-keys -t repl "star" Tab
wait_for "slp> :pair START"
tmux_ send-keys -t repl "fo" Tab
wait_for "slp> :pair START force"
tmux_ send-keys -t repl Enter
wait_for "No servo or feed-forward has used state \`START\` with sensor \`force\` yet."

# Completion follows the words before it: after OF a sensor (not the keyword FOR), after TO a state.
tmux_ send-keys -t repl "PRINT angle OF fo" Tab
wait_for "slp> PRINT angle OF force"
tmux_ send-keys -t repl C-u
tmux_ send-keys -t repl "MOVE puma TO st" Tab Tab
wait_for "START"
screen | grep -q "STATES" && fail "a keyword was offered after TO"
tmux_ send-keys -t repl C-u

# `:load` completes into subfolders: the folder with its `/`, then a file in it.
mkdir -p "$scratch/programs/more"
printf 'PRINT "loaded from ", "a subfolder"\n' > "$scratch/programs/more/sub.slp"
tmux_ send-keys -t repl ":load prog" Tab
wait_for "slp> :load programs/"
tmux_ send-keys -t repl "mo" Tab
wait_for "slp> :load programs/more/"
tmux_ send-keys -t repl "s" Tab
wait_for "slp> :load programs/more/sub.slp"
tmux_ send-keys -t repl Enter
wait_for "loaded from a subfolder"

# Ctrl-D in a block drops it and brings the first prompt back.
tmux_ send-keys -t repl 'IF 1 < 2 THEN' Enter
wait_for "...>" 3
tmux_ send-keys -t repl C-d
wait_for "(dropped the unfinished block of 1 line)"
tmux_ send-keys -t repl 'PRINT "after the ", "drop"' Enter
wait_for "after the drop"

# Types a loop of 10^9 rounds counting in the variable $1, which prints $2$3 in its first round
# (the two halves apart, so that the typed line does not show the word), and waits for the word.
start_long_loop() {
  tmux_ send-keys -t repl "LET $1 = 0" Enter
  tmux_ send-keys -t repl 'REPEAT 1000000000 TIMES' Enter
  tmux_ send-keys -t repl "LET $1 = $1 + 1" Enter
  tmux_ send-keys -t repl "IF $1 = 1 THEN" Enter
  tmux_ send-keys -t repl "PRINT \"$2\", \"$3\"" Enter
  tmux_ send-keys -t repl 'END IF' Enter
  tmux_ send-keys -t repl 'END REPEAT' Enter
  wait_for "$2$3"
}

# Ctrl-C while a statement runs (the loop) stops it with "interrupted", and the session goes on
# with its variables.
start_long_loop n count ing
tmux_ send-keys -t repl C-c
wait_for "error: interrupted by SIGINT"
tmux_ send-keys -t repl 'IF n > 0 THEN' Enter
tmux_ send-keys -t repl 'PRINT "n kept", " its value"' Enter
tmux_ send-keys -t repl 'END IF' Enter
wait_for "n kept its value"

# Two signals in one stop (issue 24, item 8): Ctrl-C typed and a SIGTERM, both pending while the
# session is stopped (SIGSTOP), so that the second arrives while the first stops the statement. The
# note says an emergency stop was sent; the next motion is refused with the hint to INITIALIZE.
start_long_loop k loop ing
repl_pid=$(ps -o pid= --ppid "$(tmux_ display-message -p -t repl '#{pane_pid}')" | tr -d ' ')
[ -n "$repl_pid" ] || fail "no slp process under the pane"
kill -STOP "$repl_pid"
tmux_ send-keys -t repl C-c
tries=0  # until the terminal's SIGINT is pending (bit 2 of the process's pending set)
until [ $(( 0x$(sed -n 's/^ShdPnd:[[:space:]]*//p' "/proc/$repl_pid/status") & 2 )) -ne 0 ]; do
  tries=$((tries + 1))
  [ "$tries" -lt 300 ] || fail "Ctrl-C sent no SIGINT to the stopped session"
  sleep 0.1
done
kill -TERM "$repl_pid"
kill -CONT "$repl_pid"
wait_for "a second signal: an emergency stop (command 13) was sent to every actuator"
tmux_ send-keys -t repl 'MOVE puma TO start' Enter
wait_for "an emergency stop holds \`puma\`: \`INITIALIZE puma\` lets it move again"
tmux_ send-keys -t repl 'INITIALIZE puma' Enter
tmux_ send-keys -t repl 'MOVE puma TO start' Enter
tmux_ send-keys -t repl 'PRINT "moves ", "again"' Enter
wait_for "moves again"

# Ctrl-C at the prompt clears the line, as shells do: the line never runs, and slp goes on.
tmux_ send-keys -t repl 'PRINT "not ", "run"'
wait_for 'slp> PRINT "not ", "run"'
tmux_ send-keys -t repl C-c
wait_for '"run"^C'
tmux_ send-keys -t repl 'PRINT "after the ", "clear"' Enter
wait_for "after the clear"
screen | grep -q "not run" && fail "the line cleared by Ctrl-C ran"

tmux_ send-keys -t repl ':quit' Enter
wait_for_exit
[ "$(cat "$scratch/status")" = 0 ] || fail "slp repl exited with status $(cat "$scratch/status"), not 0"
tmux_ kill-server >/dev/null 2>&1

[ -s "$history" ] || fail "no history file was written at $history"
grep -q "END" "$history" || fail "the history file does not hold the session's lines"

# --- A second session remembers the first one's lines -------------------------------------------

start_session
tmux_ send-keys -t repl Up
wait_for "slp> :quit"
tmux_ send-keys -t repl Up
wait_for 'slp> PRINT "after the ", "clear"'
tmux_ send-keys -t repl Enter
wait_for "after the clear"
tmux_ send-keys -t repl C-d  # Ctrl-D on an empty line ends the session
wait_for_exit
[ "$(cat "$scratch/status")" = 0 ] || fail "slp repl exited with status $(cat "$scratch/status") after Ctrl-D"

# --- $SLP_HISTORY in a folder that does not exist: a warning, and no folder is made; and a locale
# that names no encoding (LC_ALL=C) still reads the characters of a UTF-8 terminal ---------------

tmux_ kill-server >/dev/null 2>&1
tries=0  # the server ends asynchronously: wait until the old session is gone
while tmux_ has-session -t repl 2>/dev/null && [ "$tries" -lt 100 ]; do
  tries=$((tries + 1))
  sleep 0.1
done
rm -f "$scratch/status"
new_session 120 40 \
  "cd '$scratch' && env HOME='$scratch' SLP_HISTORY='$scratch/no/such/history' LC_ALL=C TERM=screen \
     '$slp' repl; \
     echo \$? > '$scratch/status'; sleep 600"
wait_for "the folder of the history file"
wait_for "does not exist; history is kept for t"
tmux_ send-keys -t repl 'PRINT "without ", "history"' Enter
wait_for "without history"
tmux_ send-keys -t repl 'PRINT "Grüße"' Enter
wait_for "Grüße" 2
tmux_ send-keys -t repl C-d
wait_for_exit
[ -e "$scratch/no" ] && fail "slp made the folder of \$SLP_HISTORY"

# --- On the bus with no slave: the banner and the prompt at once, a statement that needs no cell
# runs, the first that needs one ends the session with the run's message, status 1 (issue 24) ------

tmux_ kill-server >/dev/null 2>&1
tries=0
while tmux_ has-session -t repl 2>/dev/null && [ "$tries" -lt 100 ]; do
  tries=$((tries + 1))
  sleep 0.1
done
rm -f "$scratch/status"
printf 'TIME LIMIT START 0.5\n' >"$scratch/start.devices"
new_session 120 40 \
  "cd '$scratch' && env HOME='$scratch' SLP_HISTORY= TERM=screen '$slp' repl \
     --task '$definitions/layup.itask' --states '$definitions/layup.states' \
     --positions '$definitions/layup.pos' --devices dds --domain 160 --devices-file start.devices; \
     echo \$? > '$scratch/status'; sleep 600"
wait_for "SLP "
screen | grep -q "on the bus (domain 160, partition \`cell\`)" || fail "the banner does not name the bus"
wait_for "slp>"
tmux_ send-keys -t repl 'PRINT "no cell ", "needed"' Enter
wait_for "no cell needed"
tmux_ send-keys -t repl 'MOVE puma TO start' Enter
wait_for "nothing answers on domain 160"
wait_for_exit
[ "$(cat "$scratch/status")" = 1 ] || fail "slp repl on the bus without a slave: status $(cat "$scratch/status"), not 1"

echo "slp repl in a terminal: passed"
exit 0
