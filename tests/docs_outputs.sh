#!/bin/sh
# The example outputs of docs/commands.md and docs/devices.md are what `slp` prints (issue 24,
# item 9; repl.md's transcript is tests/repl/transcript_test.sh's, definitions.md's
# tests/define/pipe_test.sh's). Each block checked stands after a line
#   <!-- output checked: ID -->
# and the case ID below makes the same output. A case on the bus uses DOMAIN, a domain of its own,
# and the shortest time limits that show the message; the docs show domain 7 and the default
# limits (10 s to start, 2 s a command), so those numbers, and the pid that serves a device, are
# written as the docs write them before the comparison. Every marker needs a case, every case its
# marker.
# Usage: docs_outputs.sh SLP SOURCE_DIR DOMAIN
set -u
slp=$1 source=$2 domain=$3
cells=definitions/layup
work=$(mktemp -d)
slave_pids=
cleanup() {
  for pid in $slave_pids; do kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  exit 1
}
cd "$source" || fail "no source folder"

# block DOC ID: the block after the marker of ID in docs/DOC, its indentation taken off.
block() {
  awk -v id="$2" '
    $0 ~ "^ *<!-- output checked: " id " -->$" { marked = 1; next }
    marked && /^ *```/ { if (inside) exit; inside = 1; match($0, /^ */); indent = RLENGTH; next }
    inside { print substr($0, indent + 1) }
  ' "docs/$1"
}

# As the docs write what is set short here: the domain, the start limit.
as_documented() {
  sed -e "s/domain $domain\\b/domain 7/g" -e 's/within 0\.5 s/within 10 s/'
}
# Who serves a device (host and pid) differs from run to run, in the docs as in the output (at a
# line's end, and before the colon of a simulated cell's hold line).
any_slave() {
  sed -e 's/ [^ ][^ ]* pid [0-9][0-9]*$/ HOST pid PID/' -e 's/ [^ ][^ ]* pid [0-9][0-9]*: / HOST pid PID: /' \
    "$1" >"$1.any" && mv "$1.any" "$1"
}

# A slave of the lay-up cell on DOMAIN (its errors in $work/NAME.err), until the script ends.
start_slave() {
  name=$1
  shift
  "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
    --domain "$domain" "$@" 2>"$work/$name.err" &
  slave_pids="$slave_pids $!"
}
stop_slaves() {
  for pid in $slave_pids; do kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; done
  slave_pids=
}

printf 'TIME LIMIT START 0.5\n' >"$work/short.devices"

run_case() {
  case $1 in
    usage-errors)
      for arguments in "chek" "run programs/layup.slp --cycle 3" "run programs/layup.slp --cycles abc" \
        "run programs/layup.slp --seed -1" "run programs/layup.slp --weighting kalman" \
        "run programs/layup.slp --cycles" "run programs/layup.slp --jobs 2" "run"; do
        # shellcheck disable=SC2086  # the words of the command line
        "$slp" $arguments 2>&1
      done
      ;;
    define-from-a-pipe)
      printf '%s\n' "\$ printf 'puma\\n300\\n' | slp define actuator"
      (cd "$work" && printf 'puma\n300\n' | "$slp" define actuator 2>&1)
      ;;
    nothing-on-the-bus)
      "$slp" devices --domain "$domain" 2>&1
      ;;
    no-slave)
      "$slp" run programs/layup.slp --devices dds --domain "$domain" --devices-file "$work/short.devices" 2>&1
      ;;
    devices-listing)
      start_slave listing
      echo "\$ slp devices --domain 7"
      "$slp" devices --domain "$domain" 2>&1
      stop_slaves
      ;;
    io-listing)
      # The peg-transfer cell, its I/O module (86) served by a slave of its own.
      pegs=definitions/pegs
      "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
        --domain "$domain" --serve puma,gripper,ircc,tactile 2>"$work/arm.err" &
      slave_pids="$slave_pids $!"
      "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
        --domain "$domain" --serve partswitch --no-simulation 2>"$work/module.err" &
      slave_pids="$slave_pids $!"
      echo "\$ slp devices --domain 7"
      "$slp" devices --domain "$domain" 2>&1
      stop_slaves
      ;;
    missing-io-line)
      pegs=definitions/pegs
      "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
        --domain "$domain" --serve puma,gripper,ircc,tactile 2>"$work/arm.err" &
      slave_pids="$slave_pids $!"
      printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nMOVE puma TO hole\n' \
        "$source/$pegs/pegs.itask" "$source/$pegs/pegs.states" "$source/$pegs/pegs.pos" >"$work/io.slp"
      "$slp" run "$work/io.slp" --devices dds --domain "$domain" --devices-file "$work/short.devices" 2>&1
      stop_slaves
      ;;
    missing-device)
      # A slave whose table answers at another address and whose force sensor has another activation.
      sed -e 's/^table 82$/table 90/' -e 's/^83 20 1$/83 21 1/' "$cells/layup.itask" >"$work/lacking.itask"
      "$slp" slave --task "$work/lacking.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
        --domain "$domain" 2>"$work/lacking.err" &
      slave_pids="$slave_pids $!"
      "$slp" run programs/layup.slp --devices dds --domain "$domain" --devices-file "$work/short.devices" 2>&1
      stop_slaves
      ;;
    simulate-on-a-real-cell)
      start_slave real --no-simulation
      {
        echo "USE TASK \"$source/$cells/layup.itask\""
        echo "USE STATES \"$source/$cells/layup.states\""
        echo "USE POSITIONS \"$source/$cells/layup.pos\""
        echo "MOVE puma TO stack"
        echo "MOVE puma TO start"
        echo "SIMULATE OFFSET OF start AS (1.2, 0, 0, 0, 0, 0)"
      } >"$work/sim.slp"
      (cd "$work" && "$slp" run sim.slp --devices dds --domain "$domain" 2>&1 | sed -n 1p)
      stop_slaves
      ;;
    beyond-reach)
      # A learned model edited to put START 5 m away (its `reach x` line refuses the move), and a
      # SEARCH whose far points no cell reaches.
      sed -e 's/^0\.1 0\.005$/0.1 0.005\nreach x: -800 to 800/' "$cells/layup.itask" >"$work/reach.itask"
      printf 'USE TASK "reach.itask"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nMOVE puma TO start ACHIEVING 30 IN angle OF force\n' \
        "$source/$cells/layup.states" "$source/$cells/layup.pos" >"$work/layup.slp"
      (cd "$work" && "$slp" run layup.slp --learned m.model >/dev/null 2>&1 &&
        sed -i 's/^\(state START estimate\) [^ ]*/\1 5451.09/' m.model &&
        "$slp" run layup.slp --learned m.model --resume 2>&1 | grep -m 1 ": error: ")
      sed -e "s#\"\.\./definitions#\"$source/definitions#" -e 's/WITHIN 25 MM STEP 4 MM/WITHIN 1e300 MM STEP 1e299 MM/' \
        programs/peg_search.slp >"$work/p.slp"
      (cd "$work" && "$slp" run p.slp 2>&1 | grep -m 1 ": error: ")
      ;;
    *)
      return 1
      ;;
  esac
}

cases="commands.md:usage-errors commands.md:define-from-a-pipe devices.md:nothing-on-the-bus \
devices.md:no-slave devices.md:devices-listing devices.md:io-listing devices.md:missing-device \
devices.md:missing-io-line devices.md:simulate-on-a-real-cell devices.md:beyond-reach"
checked=0
for entry in $cases; do
  doc=${entry%%:*} id=${entry#*:}
  block "$doc" "$id" >"$work/documented"
  [ -s "$work/documented" ] || fail "docs/$doc has no block marked \`<!-- output checked: $id -->\`"
  run_case "$id" | as_documented >"$work/printed"
  any_slave "$work/documented"
  any_slave "$work/printed"
  # define-from-a-pipe is the end of its block (the block's first half is a terminal's).
  if [ "$id" = define-from-a-pipe ]; then
    tail -n "$(wc -l <"$work/printed")" "$work/documented" >"$work/tail" && mv "$work/tail" "$work/documented"
  fi
  cmp -s "$work/documented" "$work/printed" || fail "docs/$doc, the output marked $id is not what slp prints:
$(diff "$work/documented" "$work/printed")"
  checked=$((checked + 1))
done
# Every marker of the two pages has its case.
for doc in commands.md devices.md; do
  # shellcheck disable=SC2013  # a marker's ID is one word
  for id in $(sed -n 's/^ *<!-- output checked: \(.*\) -->$/\1/p' "docs/$doc"); do
    case " $cases " in
      *" $doc:$id "*) ;;
      *) fail "docs/$doc marks \`$id\`, which no case of tests/docs_outputs.sh makes" ;;
    esac
  done
done
echo "$checked example outputs as slp prints them"
