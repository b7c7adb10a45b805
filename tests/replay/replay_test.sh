#!/bin/sh
# Record and replay's edges (docs/commands.md, *Record and replay*), one mode a CTest test:
#   replay_test.sh MODE SLP SOURCE_DIR [DOMAIN]
# changed     a changed program departs from the record at its statement (file:line:col) and halts
# cycles      more cycles than the record holds stop where it ends; fewer are told
# damaged     a damaged record is refused at its line and column; a cut one replays as far as it goes
# readings    --replay-match readings: another weighting on the recorded readings
# outputs     the record obeys the rules of the run's outputs (*Files*), and the usage errors
# bus         a run on the bus (--devices dds) recorded, and replayed in process, gives its output
set -u
mode=$1 slp=$(realpath "$2") source=$(realpath "$3") domain=${4:-170}
work=$(mktemp -d)
slave_pid=
cleanup() {
  [ -n "$slave_pid" ] && kill "$slave_pid" 2>/dev/null && wait "$slave_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
[ -n "${KEEP:-}" ] && trap - EXIT
fail() { echo "FAIL: $*"; exit 1; }
# expect STATUS FILE TEXT: the last command's status was STATUS and FILE holds the line TEXT.
expect() {
  [ "$status" -eq "$1" ] || fail "status $status, not $1: $(cat "$2")"
  grep -qxF -- "$3" "$2" || { cat "$2"; fail "no line: $3"; }
}
cd "$source/programs" || fail "no programs/"
# The lay-up, 3 cycles: the record every mode replays.
"$slp" run layup.slp --cycles 3 --trace "$work/run.csv" --record "$work/run.rec" >"$work/run.out" 2>&1 ||
  fail "the recorded run failed: $(cat "$work/run.out")"
# How many exchanges it holds: the replay's warning when it answers none of them says.
"$slp" run "$source/programs/layup.slp" --replay "$work/run.rec" --cycles 1 >"$work/count" 2>&1
exchanges=$(sed -n 's/^slp run: warning: the replay answered [0-9]* of the \([0-9]*\) exchanges.*/\1/p' "$work/count")
[ -n "$exchanges" ] && [ "$exchanges" -gt 100 ] || fail "the record holds $exchanges exchanges: $(cat "$work/count")"

case $mode in
changed)
  # The table indexed 14 degrees, not 15: the record holds the 15 it was sent; the run halts there.
  sed 's/MOVE table BY (0, 0, 0, 15, 0, 0)/MOVE table BY (0, 0, 0, 14, 0, 0)/' layup.slp >"$work/changed.slp"
  cp layup.slp "$work/layup.slp"
  cd "$work" || exit 1
  sed -i 's#"\.\./definitions#"'"$source"'/definitions#' changed.slp
  "$slp" run changed.slp --cycles 3 --replay run.rec --verbose >out 2>&1
  status=$?
  line=$(grep -n 'MOVE table BY' changed.slp | cut -d: -f1)
  grep -q "^changed.slp:$line:1: error: the replay departs from the record: the run asks \`table\` (address 82): 5 (move relative by a correction) (0, 0, 0, 14, 0, 0), where the record (run.rec, exchange [0-9]* at byte [0-9]*) holds \`table\` (address 82): 5 (move relative by a correction) (0, 0, 0, 15, 0, 0); the record answers only the requests of the run that wrote it, in its order (\`--replay-match readings\` serves the readings alone)$" out ||
    fail "changed: $(cat out)"
  expect 1 out "changed.slp: the run stopped in cycle 1 of 3 (seed 1); no cycle was completed before it"
  # Halted as at any fault: command 12 to every actuator, acknowledged.
  grep -q '^`puma` (address 80): 12 (halt) -> 99$' out || grep -q 'puma (address 80): 12' out || fail "no halt: $(cat out)"
  # A TRY does not catch it: the record lacks what the program asks, no fault of the cell.
  printf 'TRY\n  MOVE table BY (0, 0, 0, 14, 0, 0)\nON ANY\n  PRINT "caught"\nEND TRY\n' >try.slp
  sed -n '1,/^MOVE puma TO safe/p' changed.slp | grep -v '^MOVE table' >tried.slp
  cat try.slp >>tried.slp
  "$slp" run tried.slp --replay run.rec >out 2>&1
  status=$?
  [ "$status" -eq 1 ] || fail "a TRY around the departure: status $status: $(cat out)"
  grep -q caught out && fail "a TRY caught the replay's departure: $(cat out)"
  grep -q 'error: the replay departs from the record' out || fail "no departure: $(cat out)"
  ;;
cycles)
  "$slp" run layup.slp --cycles 4 --replay "$work/run.rec" >"$work/out" 2>&1
  status=$?
  grep -q "^layup.slp: error: cycle 4 cannot begin: the replay departs from the record: the run asks the simulator: program cycle, where the record ($work/run.rec, exchange $exchanges at byte [0-9]*) holds the simulator: time; the record answers only the requests of the run that wrote it, in its order (\`--replay-match readings\` serves the readings alone)$" "$work/out" ||
    fail "cycles: $(cat "$work/out")"
  expect 1 "$work/out" "layup.slp: the run stopped in cycle 4 of 4 (seed 1); the report counts the 3 program cycles completed before it (its pairs, their servos up to the stop)"
  "$slp" run layup.slp --cycles 2 --replay "$work/run.rec" >"$work/out" 2>&1
  status=$?
  grep -q '^slp run: warning: the replay answered [0-9]* of the '"$exchanges"' exchanges of its record' "$work/out" ||
    fail "fewer cycles not told: $(cat "$work/out")"
  [ "$status" -eq 0 ] || fail "fewer cycles: status $status"
  # The record's seed is the replay's: another seed given is only a name in the trace and report.
  "$slp" run layup.slp --cycles 3 --seed 7 --replay "$work/run.rec" >"$work/out" 2>&1
  status=$?
  expect 0 "$work/out" "ply 3 laid"
  ;;
damaged)
  cd "$work" || exit 1
  export LC_ALL=C
  # The header is text: an error at its line and column.
  sed '1s/1/2/' run.rec >newer.rec
  "$slp" run "$source/programs/layup.slp" --replay newer.rec >out 2>&1
  status=$?
  expect 2 out "newer.rec:1:12: error: the record's format version is 2; this slp reads version 1 (a newer slp wrote it)"
  sed '5s/^seed 1$/seed one/' run.rec >seed.rec
  "$slp" run "$source/programs/layup.slp" --replay seed.rec >out 2>&1
  status=$?
  expect 2 out "seed.rec:5:6: error: expected the seed, a whole number from 0 to 18446744073709551615, found \`one\`"
  # The exchanges are frames: an error at its byte. The first frame's kind spoilt:
  first=$(($(grep -abo '^exchanges$' run.rec | cut -d: -f1) + 10))
  cp run.rec bad.rec
  printf 'x' | dd of=bad.rec bs=1 seek="$first" conv=notrunc 2>/dev/null
  "$slp" run "$source/programs/layup.slp" --cycles 3 --replay bad.rec >out 2>&1
  status=$?
  expect 2 out "bad.rec: error: byte $first (exchange 1): an exchange begins with byte 0x78, not \`r\` (a reading), \`c\` (a command), \`s\` (a call of the simulator) or \`E\` (the end)"
  # Bytes after the end.
  cp run.rec long.rec
  printf 'more' >>long.rec
  "$slp" run "$source/programs/layup.slp" --cycles 3 --replay long.rec >out 2>&1
  status=$?
  grep -q "^long.rec: error: byte [0-9]* (exchange $((exchanges + 1))): 4 bytes follow the record's end$" out || fail "long: $(cat out)"
  [ "$status" -eq 2 ] || fail "long: status $status"
  # Cut in the middle (a run killed as it wrote): read up to its last whole exchange, told; the
  # replay runs until the record ends, and stops there as at a fault.
  head -c $(($(wc -c <run.rec) / 2)) run.rec >cut.rec
  "$slp" run "$source/programs/layup.slp" --cycles 3 --replay cut.rec >out 2>&1
  status=$?
  grep -q "^cut.rec: warning: the record is cut short in its exchange [0-9]* at byte [0-9]* (the run that wrote it was stopped as it wrote): its [0-9]* whole exchanges are replayed, and the replay stops where they end$" out ||
    fail "cut: $(cat out)"
  grep -q "error: the replay has nothing more to answer: .* (it has no end: the run that wrote it did not finish)" out ||
    fail "cut, the replay's end: $(cat out)"
  [ "$status" -eq 1 ] || fail "cut: status $status"
  # Cut in its header, not a record at all, and an empty file.
  head -n 3 run.rec >header.rec
  "$slp" run "$source/programs/layup.slp" --replay header.rec >out 2>&1
  status=$?
  expect 2 out "header.rec:4:1: error: the record ends in its header: no \`exchanges\` line (the run that wrote it stopped before it began)"
  "$slp" run "$source/programs/layup.slp" --replay "$source/programs/layup.slp" >out 2>&1
  status=$?
  grep -q "layup.slp:1:1: error: not an slp record" out || fail "a program: $(cat out)"
  : >empty.rec
  "$slp" run "$source/programs/layup.slp" --replay empty.rec >out 2>&1
  status=$?
  expect 2 out "empty.rec:1:1: error: the record is empty: no \`slp-record 1\` line"
  ;;
readings)
  # The same program and weighting on the readings alone: the estimates are the recorded run's.
  "$slp" run layup.slp --cycles 3 --trace "$work/readings.csv" --replay "$work/run.rec" --replay-match readings \
    >"$work/out" 2>&1
  status=$?
  expect 0 "$work/out" "ply 3 laid"
  # K, P, v, u, r and the readings of every row as recorded (columns 9-12 ... of each component);
  # the times and true errors are not the record's to tell.
  cut -d, -f1-5,9-13,15-19,21-25,27-31,33-37,39-43,45-46 "$work/run.csv" >"$work/run.cut"
  cut -d, -f1-5,9-13,15-19,21-25,27-31,33-37,39-43,45-46 "$work/readings.csv" >"$work/readings.cut"
  cmp -s "$work/run.cut" "$work/readings.cut" || { diff "$work/run.cut" "$work/readings.cut" | head; fail "readings: the estimates differ"; }
  # Another weighting on the same readings: it runs to its end, and estimates otherwise.
  "$slp" run layup.slp --cycles 3 --weighting thesis --trace "$work/thesis.csv" --replay "$work/run.rec" \
    --replay-match readings >"$work/out" 2>&1
  status=$?
  expect 0 "$work/out" "ply 3 laid"
  cmp -s "$work/run.csv" "$work/thesis.csv" && fail "thesis weighting estimated as adaptive"
  # A program that reads more than the record holds stops at the reading.
  printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nMOVE puma TO stack\nLET n = 0\nWHILE n < 100000\n  PRINT btow OF camera\n  LET n = n + 1\nEND WHILE\n' \
    "$source/definitions/layup/layup.itask" "$source/definitions/layup/layup.states" \
    "$source/definitions/layup/layup.pos" >"$work/more.slp"
  "$slp" run "$work/more.slp" --replay "$work/run.rec" --replay-match readings --iteration-limit 1000000 >"$work/out" 2>&1
  status=$?
  [ "$status" -eq 1 ] || fail "more readings: status $status"
  grep -q "more.slp:7:9: error: the replay has nothing more to answer: the run asks sensor \`camera\` (address 83, activation 10): reading, and the record ($work/run.rec) holds no further one before its next move to a state ($work/run.rec, exchange [0-9]* at byte [0-9]*): the run reads more here than the run that wrote it" "$work/out" ||
    fail "more readings: $(tail -5 "$work/out")"
  ;;
outputs)
  "$slp" run layup.slp --record /dev/full >"$work/out" 2>&1
  status=$?
  expect 2 "$work/out" "/dev/full: error: --record: cannot write: No space left on device"
  "$slp" run layup.slp --record layup.slp >"$work/out" 2>&1
  status=$?
  expect 2 "$work/out" "layup.slp: error: --record is the program, which this run reads: writing it would destroy it (give --record a file of its own)"
  "$slp" run layup.slp --replay "$work/run.rec" --record "$work/run.rec" >"$work/out" 2>&1
  status=$?
  expect 2 "$work/out" "$work/run.rec: error: --record is the record of --replay, which this run reads: writing it would destroy it (give --record a file of its own)"
  "$slp" run layup.slp --replay "$work/run.rec" --trace "$work/run.rec" >"$work/out" 2>&1
  status=$?
  expect 2 "$work/out" "$work/run.rec: error: --trace is the record of --replay, which this run reads: writing it would destroy it (give --trace a file of its own)"
  cp "$work/run.rec" "$work/kept.rec"
  "$slp" run layup.slp --replay "$work/run.rec" --record "$work/run.rec" >/dev/null 2>&1
  cmp -s "$work/run.rec" "$work/kept.rec" || fail "the record was touched"
  # To standard output, as the trace may be.
  "$slp" run layup.slp --record /dev/stdout --summary json 2>/dev/null | grep -aq '^slp-record 1$' || fail "--record /dev/stdout"
  for usage in "--seeds 1-2 --record $work/x.rec" "--replay-match readings" "--replay $work/run.rec --seeds 1-2" \
               "--replay $work/run.rec --dry-run" "--replay $work/run.rec --devices dds" \
               "--replay $work/run.rec --replay-match sometimes"; do
    # shellcheck disable=SC2086
    "$slp" run layup.slp $usage >"$work/out" 2>&1
    status=$?
    [ "$status" -eq 2 ] || fail "$usage: status $status"
    grep -q '^slp run: error: ' "$work/out" || fail "$usage: $(cat "$work/out")"
  done
  ;;
bus)
  "$slp" slave --task ../definitions/layup/layup.itask --states ../definitions/layup/layup.states \
    --positions ../definitions/layup/layup.pos --domain "$domain" 2>"$work/slave.err" &
  slave_pid=$!
  "$slp" run layup.slp --cycles 2 --devices dds --domain "$domain" --trace "$work/bus.csv" --record "$work/bus.rec" \
    >"$work/bus.out" 2>&1 || fail "the bus run failed: $(cat "$work/bus.out"); the slave: $(cat "$work/slave.err")"
  grep -qx 'cell simulated' "$work/bus.rec" || fail "the bus record's cell: $(sed -n 8p "$work/bus.rec")"
  "$slp" run layup.slp --cycles 2 --trace "$work/replay.csv" --replay "$work/bus.rec" >"$work/replay.out" 2>&1
  cmp -s "$work/bus.out" "$work/replay.out" || { diff "$work/bus.out" "$work/replay.out"; fail "bus: output differs"; }
  cmp -s "$work/bus.csv" "$work/replay.csv" || fail "bus: trace differs"
  grep -q "^ply 2 laid$" "$work/bus.out" || fail "bus: $(cat "$work/bus.out")"
  echo "bus record: $(grep -c "^[rcs] " "$work/bus.rec") exchanges"
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac
echo "ok: $mode"
