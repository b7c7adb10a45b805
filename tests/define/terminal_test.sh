#!/bin/sh
# `slp define` and `slp run`'s offer in a real pseudo-terminal, driven by tmux (as the REPL's
# test): a wrong answer is told and asked again, the file is written after the right one; a
# program naming a state its state file lacks is offered the dialogue, and runs once it is
# defined. Each wait polls the screen a bounded number of times.
#
# Usage: terminal_test.sh SLP_EXECUTABLE DEFINITIONS_DIR (the lay-up cell's folder)
# Exit status: 0 passed, 1 failed, 77 skipped (no tmux).

set -u
slp=$1
definitions=$2

session=define what="the command"
. "$(dirname "$0")/../tmux_support.sh"

# Runs $1 (a shell command) in a fresh 140x40 terminal in the scratch folder.
start() {
  rm -f "$scratch/status"
  tmux_ kill-server >/dev/null 2>&1
  new_session 140 40 "cd '$scratch' && env HOME='$scratch' TERM=screen $1; echo \$? > '$scratch/status'; sleep 600"
}

answer() {
  [ -n "$1" ] && tmux_ send-keys -t define -l -- "$1"
  tmux_ send-keys -t define Enter
}

# --- slp define actuator: a wrong address is asked again -----------------------------------------

start "'$slp' define actuator"
wait_for "the actuator's name:"
answer puma
wait_for "the bus address of \`puma\` (0-255):"
answer 300
wait_for "error: the bus address of actuator \`puma\` is 300, outside 0 to 255"
[ "$(screen | grep -cF 'the bus address of `puma` (0-255):')" -ge 2 ] || fail "the address was not asked again"
answer 80
wait_for "the translational resolution of \`puma\` (mm):"
answer .2
answer .01
answer .1
wait_for "the rotational repeatability of \`puma\` (degrees):"
answer .005
wait_for "wrote \`puma.act\`"
wait_for_exit
[ "$(cat "$scratch/status")" = 0 ] || fail "slp define ended with status $(cat "$scratch/status")"
[ "$(cat "$scratch/puma.act")" = "$(printf 'puma, 80\n.2, .01\n.1, .005')" ] || fail "puma.act is $(cat "$scratch/puma.act")"

# --- slp run offers to define a state its state file lacks ----------------------------------------

cat > "$scratch/offer.slp" <<PROGRAM
USE TASK "$definitions/layup.itask"
USE STATES "cell.states"
USE POSITIONS "cell.pos"
MOVE puma TO over
PRINT "arrived"
PROGRAM
printf 'above (0, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n(1, 1, 1, 1, 1, 1)\n' > "$scratch/cell.states"
printf 'over (450, 0, 150, 0, 0, 0)\n' > "$scratch/cell.pos"
printf 'further (450, 0, 160, 0, 0, 0)\n' > "$scratch/further.pos"
start "'$slp' run offer.slp"
wait_for "lacks state over that \`offer.slp\` names; define it now? [y]:"
answer ""
wait_for "the departure of \`over\`"
answer ""
answer "-1 0 0 0 0 0"
wait_for "error: state \`over\`: system noise of component x is -1"
answer "0 0 0 0 0 0"
wait_for "the tolerance of \`over\`"
answer "1 1 1 1 1 1"
wait_for "wrote \`cell.states\`"
wait_for "arrived"  # the run read the state file as written
wait_for_exit
grep -q '^over (0, 0, 0, 0, 0, 0)$' "$scratch/cell.states" || fail "cell.states lacks over: $(cat "$scratch/cell.states")"
# --- The REPL's :define, on the session's line editor ----------------------------------------------

cp "$definitions/layup.states" "$scratch/session.states"  # the shipped file is never written
start "env SLP_HISTORY= '$slp' repl --task '$definitions/layup.itask' --states session.states"
wait_for "slp>"
answer ":define actuator gripper.act"
wait_for "the actuator's name:"
answer gripper
answer 85
answer "-.5"
wait_for "error: actuator \`gripper\`: translational resolution is -0.5 mm; resolutions cannot be negative"
answer .5
answer 0
answer .1
answer 0
wait_for "wrote \`gripper.act\`"
# `:load` of a program that names a state its state file lacks: offered, defined, then run.
cat > "$scratch/offer2.slp" <<PROGRAM
USE TASK "$definitions/layup.itask"
USE STATES "cell.states"
USE POSITIONS "further.pos"
MOVE puma TO further
PRINT "loaded"
PROGRAM
answer ":load offer2.slp"
wait_for "lacks state further that \`offer2.slp\` names; define it now? [y]:"
answer y
answer ""
answer "0 0 0 0 0 0"
answer "1 1 1 1 1 1"
wait_for "The definition files are read again"
wait_for "loaded"
answer ":quit"
wait_for_exit
grep -q '^further (0, 0, 0, 0, 0, 0)$' "$scratch/cell.states" || fail "cell.states lacks further: $(cat "$scratch/cell.states")"
[ "$(cat "$scratch/gripper.act")" = "$(printf 'gripper, 85\n.5, 0\n.1, 0')" ] ||
  fail "gripper.act is $(cat "$scratch/gripper.act")"
echo "passed"
