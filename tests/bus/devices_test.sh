#!/bin/sh
# What answers on the bus, the devices file and the REPL across processes (docs/devices.md): each
# mode starts its own `slp slave` processes on loopback and a domain of its own, and ends them.
#   devices_test.sh listing|nothing|devices-file|partitions|repl|io SLP SOURCE_DIR DOMAIN
set -u
mode=$1 slp=$2 source=$3 domain=$4
cells=$source/definitions/layup
work=$(mktemp -d)
slave_pids=
cleanup() {
  for pid in $slave_pids; do kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# start_slave NAME OPTIONS...: a slave of the lay-up cell, its messages in $work/NAME.err.
start_slave() {
  name=$1
  shift
  "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
    "$@" 2>"$work/$name.err" &
  slave_pids="$slave_pids $!"
}

# expect_line FILE PATTERN: some line of FILE matches the extended regular expression.
expect_line() {
  grep -Eq "$2" "$1" || fail "no line like \`$2\` in: $(cat "$1")"
}

cd "$source/programs" || fail "no programs folder"
case $mode in
  listing)
    # The slave's devices, each with its address and whether it answers, within the time limit.
    start_slave slave --domain "$domain"
    "$slp" devices --domain "$domain" --time-limit 1 >"$work/out" 2>"$work/err" \
      || fail "status $?: $(cat "$work/out" "$work/err")"
    expect_line "$work/out" "^devices on domain $domain, partition \`cell\` \(loopback\), heard within 1 s:$"
    expect_line "$work/out" "^kind +address +name +reply +served by$"
    expect_line "$work/out" "^simulated cell +- +.*/layup.itask +answers +.* pid [0-9]+$"
    expect_line "$work/out" "^actuator +80 +puma +answers "
    expect_line "$work/out" "^actuator +82 +table +answers "
    expect_line "$work/out" "^sensor +83/10 +camera +announced "
    expect_line "$work/out" "^sensor +83/20 +force +announced "
    # Under the table, the simulated cell's hold (docs/devices.md, "One run at a time").
    expect_line "$work/out" "^simulated cell of .* pid [0-9]+: not held$"
    [ "$(wc -l <"$work/out")" -eq 8 ] || fail "not 8 lines: $(cat "$work/out")"
    [ ! -s "$work/err" ] || fail "messages: $(cat "$work/err")"
    # Once the slave is gone, its devices are no longer listed.
    for pid in $slave_pids; do kill "$pid" && wait "$pid"; done
    slave_pids=
    "$slp" devices --domain "$domain" --time-limit 1 >"$work/out" 2>"$work/err"
    status=$?
    [ $status -eq 1 ] || fail "status $status after the slave ended: $(cat "$work/out")"
    ;;
  nothing)
    # Nothing on the domain: said within the time limit, status 1, nothing on standard output.
    "$slp" devices --domain "$domain" --time-limit 0.5 >"$work/out" 2>"$work/err"
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1"
    [ ! -s "$work/out" ] || fail "output: $(cat "$work/out")"
    expected="slp devices: nothing answers on domain $domain, partition \`cell\` (loopback) within 0.5 s"
    [ "$(cat "$work/err")" = "$expected" ] || fail "message: $(cat "$work/err")"
    ;;
  devices-file)
    # Domain, partition and time limits from a devices file, given to the slave, the run and `slp
    # devices` alike: the run's output is the in-process one.
    cat >"$work/cell.devices" <<END
# the lay-up cell of this test
DOMAIN $domain
PARTITION layup-test
NETWORK LOOPBACK
TIME LIMIT READING 5 SECONDS
TIME LIMIT COMMAND 5
TIME LIMIT MOTION 20
END
    start_slave slave --devices-file "$work/cell.devices"
    "$slp" run layup.slp --cycles 2 --seed 3 >"$work/in.out" 2>&1 || fail "in process: $(cat "$work/in.out")"
    "$slp" run layup.slp --cycles 2 --seed 3 --devices dds --devices-file "$work/cell.devices" \
      >"$work/bus.out" 2>&1 || fail "across processes: $(cat "$work/bus.out")"
    cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "output differs"; }
    "$slp" devices --devices-file "$work/cell.devices" --time-limit 1 >"$work/out" 2>&1 || fail "devices: $(cat "$work/out")"
    expect_line "$work/out" "^devices on domain $domain, partition \`layup-test\` \(loopback\), heard within 1 s:$"
    expect_line "$work/out" "^actuator +80 +puma +answers "
    # An option overrides the file: the default partition has nothing.
    "$slp" devices --devices-file "$work/cell.devices" --partition cell --time-limit 0.5 >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "the default partition answered: $(cat "$work/out")"
    expect_line "$work/out" "^slp devices: nothing answers on domain $domain, partition \`cell\` \(loopback\) within 0.5 s$"
    ;;
  partitions)
    # Two cells on two partitions of one domain never see each other's devices.
    start_slave a --domain "$domain" --partition cell-a
    start_slave b --domain "$domain" --partition cell-b
    for cell in a b; do
      "$slp" devices --domain "$domain" --partition "cell-$cell" --time-limit 1 >"$work/$cell.out" 2>&1 \
        || fail "cell $cell: $(cat "$work/$cell.out")"
      [ "$(grep -cE "^simulated cell +- " "$work/$cell.out")" -eq 1 ] || fail "cell $cell: $(cat "$work/$cell.out")"
      [ "$(grep -cE "^actuator +80 " "$work/$cell.out")" -eq 1 ] || fail "cell $cell: $(cat "$work/$cell.out")"
    done
    pid_a=$(sed -n 's/^simulated cell .* pid \([0-9]*\)$/\1/p' "$work/a.out")
    pid_b=$(sed -n 's/^simulated cell .* pid \([0-9]*\)$/\1/p' "$work/b.out")
    [ -n "$pid_a" ] && [ "$pid_a" != "$pid_b" ] || fail "one slave on both partitions: $pid_a $pid_b"
    ;;
  repl)
    # A session on the bus prints what a session on the cell in process prints, for the same seed.
    start_slave slave --domain "$domain"
    "$slp" repl --seed 4 <layup.slp >"$work/in.out" 2>&1 || fail "in process: $(cat "$work/in.out")"
    "$slp" repl --seed 4 --devices dds --domain "$domain" <layup.slp >"$work/bus.out" 2>&1 \
      || fail "across processes: $(cat "$work/bus.out")"
    cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "output differs"; }
    [ "$(cat "$work/bus.out")" = "ply 1 laid" ] || fail "output: $(cat "$work/bus.out")"
    # The slave's cell served the session: it answered requests (--verbose shows them go out).
    "$slp" repl --seed 4 --devices dds --domain "$domain" --verbose <layup.slp >"$work/verbose.out" 2>&1 \
      || fail "verbose: $(cat "$work/verbose.out")"
    expect_line "$work/verbose.out" "puma \(address 80\)"
    for pid in $slave_pids; do kill "$pid" && wait "$pid"; done
    slave_pids=
    # With the slave gone, the session says so in the run's words.
    printf 'TIME LIMIT START 0.5\n' >"$work/start.devices"
    "$slp" repl --devices dds --domain "$domain" --devices-file "$work/start.devices" <layup.slp >"$work/out" 2>&1
    status=$?
    [ $status -ne 0 ] || fail "status 0 without a slave: $(cat "$work/out")"
    expect_line "$work/out" "nothing answers on domain $domain, partition \`cell\` within 0.5 s: is \`slp slave\` \(or the cell's own slaves\) running there\?"
    # What needs no cell runs before it (issue 24): the session ends at the first statement that
    # does, status 1, and nothing after it runs.
    printf 'PRINT "before"\nLET x = 2\nMOVE puma TO start\nPRINT "after"\n' >"$work/lines.slp"
    "$slp" repl --task "$source/definitions/layup/layup.itask" --states "$source/definitions/layup/layup.states" \
      --positions "$source/definitions/layup/layup.pos" --devices dds --domain "$domain" \
      --devices-file "$work/start.devices" <"$work/lines.slp" >"$work/out" 2>"$work/err"
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out" "$work/err")"
    [ "$(cat "$work/out")" = "before" ] || fail "standard output: $(cat "$work/out")"
    [ "$(cat "$work/err")" = "slp repl: nothing answers on domain $domain, partition \`cell\` within 0.5 s: is \`slp slave\` (or the cell's own slaves) running there?" ] \
      || fail "standard error: $(cat "$work/err")"
    ;;
  io)
    # The peg-transfer cell's I/O lines (docs/devices.md, "What answers on the bus"): split across
    # two slaves, the arm's with the valve on the gripper's tool (85 bit 0), the I/O module's with
    # the part-present switch (86 bit 0); each line is listed with its slave, and a run whose
    # installed task has a line no slave announces stops before anything moves, the line named.
    pegs=$source/definitions/pegs
    start_pegs() {
      name=$1
      shift
      "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
        --domain "$domain" "$@" 2>"$work/$name.err" &
      slave_pids="$slave_pids $!"
    }
    start_pegs arm --serve puma,gripper,ircc,tactile
    printf 'TIME LIMIT START 0.5\n' >"$work/start.devices"
    printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nMOVE puma TO hole\nSET valve OF gripper TO ON\nPRINT "set"\n' \
      "$pegs/pegs.itask" "$pegs/pegs.states" "$pegs/pegs.pos" >"$work/set.slp"
    "$slp" run "$work/set.slp" --devices dds --domain "$domain" --devices-file "$work/start.devices" \
      >"$work/out" 2>&1 && fail "ran without the I/O module's slave: $(cat "$work/out")"
    [ "$(cat "$work/out")" = "slp run: not every device of the installed task answers on domain $domain, partition \`cell\` within 0.5 s, so nothing has moved: input \`present\` of \`partswitch\` (address 86, bit 0) is not announced" ] \
      || fail "not the check's fault: $(cat "$work/out")"
    grep -q "halt" "$work/arm.err" && fail "the arm was commanded: $(cat "$work/arm.err")"
    start_pegs module --serve partswitch --no-simulation
    "$slp" devices --domain "$domain" --time-limit 1 >"$work/list" 2>"$work/err" \
      || fail "status $?: $(cat "$work/list" "$work/err")"
    arm=$(sed -n 's/^actuator  *80  *puma  *answers  *//p' "$work/list")
    module=$(sed -n 's/^input  *86\/0  *present of partswitch  *answers  *//p' "$work/list")
    [ -n "$arm" ] && [ -n "$module" ] && [ "$arm" != "$module" ] || fail "not the two slaves: $(cat "$work/list")"
    expect_line "$work/list" "^output +85/0 +valve of gripper +answers +$arm\$"
    [ "$(grep -c "^input\|^output" "$work/list")" -eq 2 ] || fail "not two I/O lines: $(cat "$work/list")"
    # The I/O lines come after the sensors and actuators.
    # (The module's slave, a real cell's, is listed first by its hold row: no fixed line number.)
    awk '/^(input|output) /{io=1} /^(actuator|sensor) /{if (io) late=1} END{exit late}' "$work/list" \
      || fail "not in order: $(cat "$work/list")"
    grep -q "^devices of .*: not held$" "$work/list" || fail "the module's hold not listed: $(cat "$work/list")"
    # Both lines served: the run passes the check and sets the valve.
    "$slp" run "$work/set.slp" --devices dds --domain "$domain" >"$work/out" 2>&1 || fail "the run: $(cat "$work/out")"
    [ "$(sed -n 1p "$work/out")" = "set" ] || fail "the run's output: $(cat "$work/out")"
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac
echo "ok: $mode"
