#!/bin/sh
# The cell across processes (docs/devices.md): starts its own `slp slave` processes on loopback and
# a domain of its own, runs `slp run --devices dds` against them, and ends them.
#   cross_process_test.sh MODE SLP SOURCE_DIR DOMAIN [BUS_INTRUDER]
# The fault modes make their fault at a force reading of the second cycle (a moment of the slave's
# faults: the Nth reading of a sensor in a program cycle, counted per device), so that the learned
# model is the one written at the end of cycle 1: the same file as an in-process run of one cycle
# writes.
set -u
mode=$1 slp=$2 source=$3 domain=$4 intruder=${5:-}
cells=$source/definitions/layup
work=$(mktemp -d)
pids=
cleanup() {
  for pid in $pids; do
    kill -CONT "$pid" 2>/dev/null
    kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.err; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}

# start_slave NAME [OPTION...]: a slave in the background, its stderr in $work/NAME.err, its pid
# in $slave_pid.
start_slave() {
  name=$1
  shift
  "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
    --domain "$domain" "$@" 2>"$work/$name.err" &
  slave_pid=$!
  pids="$pids $slave_pid"
}
# stop_slave PID: ends it with SIGTERM and waits (its summary line is then in its .err).
stop_slave() {
  kill "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

# The moments of the faults (docs/devices.md, "Faults on purpose"): the 4th force reading of a cycle
# is in the straight line under force control (line 25: the press at START, line 24, reads force
# twice, the line once a step); the 2nd set speed of puma in cycle 2 is the one before its move to
# START (line 22).
cycle1_force=force:4@1
cycle2_force=force:4@2
cycle2_set_speed=puma/1:2@2
force="sensor \`force\` (address 83, activation 20)"

# The reference: the learned model an in-process run writes after one cycle.
reference_model() {
  "$slp" run layup.slp --cycles 1 --learned "$work/ref.model" >/dev/null 2>&1 || fail "in-process reference run"
}

# fault_run EXPECTED SLAVE_OPTION...: a slave making the fault, a run of three cycles against it:
# status 1, the positioned error EXPECTED (a whole line), the stop line, the learned model intact,
# and every actuator halted by the slave when it was still reachable.
fault_run() {
  expected=$1
  shift
  reference_model
  start_slave slave "$@"
  "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 0.5 \
    --learned "$work/m.model" >"$work/out" 2>&1
  status=$?
  [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
  grep -qxF "$expected" "$work/out" || fail "not the expected error: $(cat "$work/out")"
  grep -q "the run stopped in cycle 2 of 3" "$work/out" || fail "no stop line: $(cat "$work/out")"
  cmp -s "$work/ref.model" "$work/m.model" || fail "the learned model is not the one of cycle 1"
}

halted_all() {
  grep -q "^slp slave: actuator at address 80: 12 halt$" "$work/slave.err" || fail "puma not halted"
  grep -q "^slp slave: actuator at address 82: 12 halt$" "$work/slave.err" || fail "table not halted"
}

cd "$source/programs" || fail "no programs folder"
case $mode in
  digital-io)
    # Digital I/O across processes (docs/devices.md, "Digital I/O"): commands 14 and 15 and the
    # side channel's SIMULATE INPUT give the in-process output, faults and halts included; a slave
    # whose cell has no I/O lines announces none, which the run reports before its first motion.
    pegs=$source/definitions/pegs
    scripts=$source/tests/scripts/run
    "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
      --domain "$domain" 2>"$work/slave.err" &
    slave_pid=$!
    pids="$pids $slave_pid"
    cd "$scripts" || fail "no folder $scripts"
    for script in digital_io.slp digital_io_halts.slp digital_io_timeout.slp; do
      "$slp" run "$script" --verbose >"$work/in.out" 2>&1
      in_status=$?
      "$slp" run "$script" --verbose --devices dds --domain "$domain" >"$work/bus.out" 2>&1
      bus_status=$?
      [ $in_status -eq $bus_status ] || fail "$script: status $in_status in process, $bus_status across"
      cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "$script: output differs"; }
      grep -q "15 (report a channel's level)" "$work/bus.out" || fail "$script: no command 15 shown"
    done
    stop_slave "$slave_pid"
    # The fixture's installed task has no I/O lines: its slave announces none, and a run whose
    # installed task has them stops before the first motion, each line named (issue 24, item 10; it
    # used to start, and fail at the SET, where nothing answered command 14).
    "$slp" slave --task "$pegs/itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
      --domain "$domain" 2>"$work/plain.err" &
    slave_pid=$!
    pids="$pids $slave_pid"
    printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nSET valve OF gripper TO ON\nPRINT "not reached"\n' \
      "$pegs/pegs.itask" "$pegs/pegs.states" "$pegs/pegs.pos" >"$work/set.slp"
    printf 'TIME LIMIT START 0.5\n' >"$work/start.devices"
    "$slp" run "$work/set.slp" --devices dds --domain "$domain" --devices-file "$work/start.devices" >"$work/out" 2>&1 \
      && fail "the SET ran: $(cat "$work/out")"
    grep -qxF "slp run: not every device of the installed task answers on domain $domain, partition \`cell\` within 0.5 s, so nothing has moved: output \`valve\` of \`gripper\` (address 85, bit 0) is not announced; input \`present\` of \`partswitch\` (address 86, bit 0) is not announced" \
      "$work/out" || fail "no fault before the first motion: $(cat "$work/out")"
    grep -q "not reached" "$work/out" && fail "the run went on after the fault"
    ;;
  same-output)
    # The same program and seed: the same output, report and trace in process and across processes.
    start_slave slave
    for seed in 1 2 7; do
      "$slp" run layup.slp --cycles 3 --seed "$seed" --trace "$work/in.csv" >"$work/in.out" 2>&1 \
        || fail "in process, seed $seed: $(cat "$work/in.out")"
      "$slp" run layup.slp --cycles 3 --seed "$seed" --trace "$work/bus.csv" --devices dds --domain "$domain" \
        >"$work/bus.out" 2>&1 || fail "across processes, seed $seed: $(cat "$work/bus.out")"
      cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "output differs, seed $seed"; }
      cmp -s "$work/in.csv" "$work/bus.csv" || fail "trace differs, seed $seed"
      [ "$(wc -l <"$work/bus.csv")" -gt 3 ] || fail "trace has no rows, seed $seed"
    done
    ;;
  slave-killed)
    # The slave ends abruptly in the middle of the first lay-up, just before a force reading: a
    # positioned device fault naming the sensor and what went wrong, status 1, well within the
    # limits (no hang).
    start_slave slave --exit-at $cycle1_force
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 0.5 >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -qxF "layup.slp:25:1: error: $force did not answer a reading within its time limit: its slave is lost or too slow" "$work/out" \
      || fail "no device fault: $(cat "$work/out")"
    grep -q "the run stopped in cycle 1 of 3" "$work/out" || fail "no stop line: $(cat "$work/out")"
    wait "$slave_pid"
    slave_status=$?
    pids=
    [ $slave_status -eq 137 ] || fail "slave status $slave_status"
    ;;
  no-slave)
    # Nothing answers on the domain: a clear error within the start limit (the devices file's TIME
    # LIMIT START; --time-limit sets the command classes only), status 1.
    printf 'TIME LIMIT START 0.5\n' >"$work/start.devices"
    "$slp" run layup.slp --devices dds --domain "$domain" --devices-file "$work/start.devices" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    expected="slp run: nothing answers on domain $domain, partition \`cell\` within 0.5 s: is \`slp slave\` (or the cell's own slaves) running there?"
    [ "$(cat "$work/out")" = "$expected" ] || fail "message: $(cat "$work/out")"
    ;;
  slave-late)
    # The reading answered 2 s late: no reply within the 0.5 s limit; the late reply is dropped; the
    # slave, still reachable, halts both actuators.
    fault_run "layup.slp:25:1: error: $force did not answer a reading within its time limit: its slave is lost or too slow" \
      --delay-at $cycle2_force 2
    halted_all
    ;;
  error-code)
    # The slave answers the reading with terminator 2: the message of a failed sensor in process.
    fault_run "layup.slp:25:1: error: $force answered terminator 2 (sensor failure) instead of 99" \
      --reply-error-code $cycle2_force 2
    halted_all
    stop_slave "$slave_pid"
    # And an actuator's: the set speed before the second cycle's move to START answered code 7.
    fault_run "layup.slp:22:1: error: actuator \`puma\` (address 80) answered code 7 (speed is zero) to command 1 (set speed) instead of 99" \
      --reply-error-code $cycle2_set_speed 7
    halted_all
    ;;
  wrong-count)
    fault_run "layup.slp:25:1: error: $force sent 3 attribute values but its definition has 1: the slave is out of step" \
      --wrong-count $cycle2_force 3
    halted_all
    ;;
  malformed-nan)
    fault_run "layup.slp:25:1: error: $force answered a reading with a malformed sample: a value that is not finite" \
      --malformed $cycle2_force nan
    halted_all
    ;;
  malformed-code)
    fault_run "layup.slp:25:1: error: $force answered a reading with a malformed sample: a terminator outside 1 to 255" \
      --malformed $cycle2_force code
    halted_all
    ;;
  malformed-seq)
    fault_run "layup.slp:25:1: error: $force answered a reading only with a sequence number it was never sent: its slave is out of step" \
      --malformed $cycle2_force seq
    halted_all
    ;;
  liveliness-lost)
    # The slave stops itself (SIGSTOP, a hung controller) before the reading, with a lease of 0.3 s;
    # the run's limits are long (--time-limit 30): the lost lease, not a limit, ends the wait. No
    # actuator is reachable to halt.
    reference_model
    start_slave slave --freeze-at $cycle2_force --lease 0.3
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 30 \
      --learned "$work/m.model" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -qxF "layup.slp:25:1: error: $force did not answer a reading: its slave lost liveliness (no sign of life within its lease)" "$work/out" \
      || fail "not the expected error: $(cat "$work/out")"
    cmp -s "$work/ref.model" "$work/m.model" || fail "the learned model is not the one of cycle 1"
    ;;
  restart-resume)
    # Killed in cycle 2, restarted, `--resume`: the run goes on from the model of cycle 1, as the
    # same resumed run does in process.
    reference_model
    start_slave slave --exit-at $cycle2_force
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 0.5 \
      --learned "$work/m.model" >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "the killed run did not fail: $(cat "$work/out")"
    cmp -s "$work/ref.model" "$work/m.model" || fail "the learned model is not the one of cycle 1"
    wait "$slave_pid"
    pids=
    start_slave restarted
    cp "$work/m.model" "$work/in.model"
    "$slp" run layup.slp --cycles 2 --resume --learned "$work/in.model" >"$work/in.out" 2>&1 \
      || fail "resumed in process: $(cat "$work/in.out")"
    "$slp" run layup.slp --cycles 2 --resume --learned "$work/m.model" --devices dds --domain "$domain" \
      >"$work/bus.out" 2>&1 || fail "resumed across processes: $(cat "$work/bus.out")"
    cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "resumed output differs"; }
    cmp -s "$work/in.model" "$work/m.model" || fail "resumed learned models differ"
    ;;
  two-partitions)
    # Two cells on one domain at the same time, partitions a and b. Cell b's slave streams its force
    # sensor with samples far too old: its run fails on them; cell a's run, at the same time, gives
    # the in-process output, so it saw none of cell b's samples.
    start_slave a --partition a
    start_slave b --partition b --stream force 500 --stream-lag 100
    "$slp" run layup.slp --cycles 3 --seed 3 >"$work/in.out" 2>&1 || fail "in process"
    "$slp" run layup.slp --cycles 3 --seed 3 --devices dds --domain "$domain" --partition a >"$work/a.out" 2>&1 &
    run_a=$!
    "$slp" run layup.slp --cycles 3 --seed 3 --devices dds --domain "$domain" --partition b >"$work/b.out" 2>&1
    status_b=$?
    wait $run_a
    status_a=$?
    [ $status_a -eq 0 ] || fail "cell a: status $status_a: $(cat "$work/a.out")"
    cmp -s "$work/in.out" "$work/a.out" || { diff "$work/in.out" "$work/a.out"; fail "cell a's output differs"; }
    [ $status_b -eq 1 ] || fail "cell b: status $status_b: $(cat "$work/b.out")"
    grep -q "$force: a reading found its latest streamed sample older than its maximum age" "$work/b.out" \
      || fail "cell b: $(cat "$work/b.out")"
    ;;
  stream)
    # The force sensor streamed at 500 Hz: the run reads the latest samples and completes.
    start_slave slave --stream force 500
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --max-age 5 >"$work/out" 2>&1 \
      || fail "streamed run: $(cat "$work/out")"
    grep -q "^ply 3 laid$" "$work/out" || fail "streamed run: $(cat "$work/out")"
    stop_slave "$slave_pid"
    grep -q "^slp slave: answered [0-9]* requests, streamed [1-9][0-9]* samples$" "$work/slave.err" \
      || fail "no samples streamed"
    ;;
  stream-stale)
    # The stream's samples stamped 10 s late: the first force reading refuses them.
    start_slave slave --stream force 500 --stream-lag 10
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --learned "$work/m.model" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -qxF "layup.slp:24:1: error: $force: a reading found its latest streamed sample older than its maximum age: the stream is late or stopped" "$work/out" \
      || fail "not the expected error: $(cat "$work/out")"
    halted_all
    ;;
  stream-forged)
    # A forger on the stream's topic (tests/bus/intruder --forge-stream) beside a slave streaming
    # force at 500 Hz: samples of force stamped a minute ahead, then with the largest stamp there is
    # (they used to hold the sensor at the forged value for the rest of the run). They are refused
    # and the slave's samples read: the run completes, and the alarm names the sensor.
    start_slave slave --stream force 500
    for ahead in 60 max; do
      "$intruder" --forge-stream "$ahead" "$domain" cell >/dev/null 2>&1 &
      forger=$!
      pids="$pids $forger"
      "$slp" run layup.slp --cycles 2 --devices dds --domain "$domain" --max-age 5 >"$work/out" 2>&1
      status=$?
      kill "$forger"
      wait "$forger" 2>/dev/null
      [ $status -eq 0 ] || fail "forged $ahead: status $status: $(cat "$work/out")"
      grep -q "^ply 2 laid$" "$work/out" || fail "forged $ahead: $(cat "$work/out")"
      [ "$(grep -c "^slp: alarm: " "$work/out")" -eq 1 ] || fail "forged $ahead: not one alarm: $(cat "$work/out")"
      grep -q "^slp: alarm: $force: a streamed sample refused, stamped [0-9.e+]* s ahead of the run's clock (more than the 0.05 s it allows): the slave's clock is off, or another participant forges samples (each one refused is counted, none is read)$" \
        "$work/out" || fail "forged $ahead: no alarm: $(cat "$work/out")"
    done
    ;;
  secured)
    # A secured cell: the slave and the run with certificates of the cell's authority give the
    # in-process output; a monitor may read a sensor but not command an actuator. A participant without a certificate, and one with a certificate of another
    # authority, cannot command an actuator or read a sensor (their requests are refused: no
    # reply), and a slave without a certificate on the same partition, streaming samples far too
    # old, feeds the secured run nothing.
    "$source/tools/make-secure-cell" "$work/cell" slave run control watcher:monitor >/dev/null || fail "make-secure-cell"
    "$source/tools/make-secure-cell" "$work/rogue" intruder >/dev/null || fail "make-secure-cell (rogue)"
    start_slave slave --security "$work/cell/slave"
    secured_slave=$slave_pid
    start_slave rogue --stream force 500 --stream-lag 100
    rogue=$slave_pid
    "$slp" run layup.slp --cycles 2 --seed 4 >"$work/in.out" 2>&1 || fail "in process"
    # Beside each secured run, the cell's monitor reads the force sensor 5,000 times a second
    # (issue 23, item 6: it used to make the run fail, blaming the slave).
    secured_run() {
      "$intruder" --flood monitor 10000 5000 "$domain" cell "$work/cell/watcher" >"$work/monitor" 2>&1 &
      flooder=$!
      "$slp" run layup.slp --cycles 2 --seed 4 --devices dds --domain "$domain" --security "$work/cell/run" \
        >"$work/bus.out" 2>&1
      run_status=$?
      wait "$flooder"
      return $run_status
    }
    # Cyclone DDS 0.10.2's security handshake can time out on a loaded machine (seen once in CI, the
    # run's first contact with the secured slave never completing within the 10 s start limit):
    # the run then ends before its first motion, nothing moved, and a second run is safe. Only
    # that one message is retried, once (docs/devices.md, "A secured cell").
    if ! secured_run; then
      grep -q "^slp run: the simulated cell did not answer \`start\` within 10 s" "$work/bus.out" \
        || fail "secured run: $(cat "$work/bus.out")"
      echo "note: the secured run's first contact timed out; once more: $(cat "$work/bus.out")"
      secured_run || fail "secured run, twice: $(cat "$work/bus.out")"
    fi
    # Cyclone's security plug-ins may log on standard error that a participant was refused (a line
    # `SECONDS [DOMAIN] dq.builtin: Remote secure participant ... not allowed`, when the rogue's
    # discovery meets the secured run): that line is Cyclone's, not the run's output.
    grep -v '^[0-9][0-9]*\.[0-9]* \[[0-9]*\] ' "$work/bus.out" >"$work/bus.filtered"
    cmp -s "$work/in.out" "$work/bus.filtered" || { diff "$work/in.out" "$work/bus.filtered"; fail "secured output differs"; }
    stop_slave "$rogue"
    grep -q "^slp slave: answered 0 requests" "$work/rogue.err" || fail "the rogue slave was asked"
    "$intruder" "$domain" cell >"$work/none.out" 2>&1
    [ $? -eq 3 ] || fail "without a certificate: $(cat "$work/none.out")"
    "$intruder" "$domain" cell "$work/rogue/intruder" >"$work/rogue.out" 2>&1
    [ $? -eq 3 ] || fail "with another authority's certificate: $(cat "$work/rogue.out")"
    "$intruder" "$domain" cell "$work/cell/control" >"$work/control.out" 2>&1
    [ $? -eq 0 ] || fail "with the cell's certificate: $(cat "$work/control.out")"
    # A monitor of the cell (role `monitor`): its reading is answered; its permissions refuse it a
    # writer of commands, so its emergency stop is never sent.
    "$intruder" "$domain" cell "$work/cell/watcher" >"$work/watcher.out" 2>&1
    [ $? -eq 4 ] || fail "the monitor: $(cat "$work/watcher.out")"
    grep -q "^reading: 99$" "$work/watcher.out" || fail "the monitor: $(cat "$work/watcher.out")"
    grep -q "^emergency stop: refused: " "$work/watcher.out" || fail "the monitor: $(cat "$work/watcher.out")"
    [ "$(grep -c ": 13 emergency stop$" "$work/slave.err")" -eq 1 ] || fail "not exactly one emergency stop"
    ;;
  secured-expiry)
    # Permissions that expired (issue 23, item 11; docs/devices.md, "A secured cell"). A slave or a
    # run whose permissions document's validity has passed is refused before it joins, the file and
    # its not_after named (Cyclone used to print its own line and slp `cannot join the domain ...:
    # Error`); a slave whose permissions expire while it serves says so and ends, status 1 (it used
    # to run on, off the bus); a run whose own expire while it runs is told so at its next request;
    # a run that finds nothing on a secured cell is pointed at the slaves' permissions.
    "$source/tools/make-secure-cell" "$work/cell" slave run >/dev/null || fail "make-secure-cell"
    "$source/tools/make-secure-cell" --valid-from "3 days ago" --valid-until "2 days ago" "$work/cell" \
      old-slave old-run >/dev/null || fail "make-secure-cell (expired)"
    old_date=$(sed -n 's/.*<not_after>\([^<]*\)<.*/\1/p' "$work/cell/old-run/permissions.p7s")
    [ -n "$old_date" ] || fail "no not_after in the expired permissions"
    refused="cannot join the secured cell on the bus (domain $domain, partition \`cell\`): the permissions document"
    "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
      --domain "$domain" --security "$work/cell/old-slave" >"$work/old-slave.out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "expired slave: status $status: $(cat "$work/old-slave.out")"
    grep -qF "slp slave: $refused $work/cell/old-slave/permissions.p7s expired at $old_date (its not_after; now " \
      "$work/old-slave.out" || fail "expired slave: $(cat "$work/old-slave.out")"
    grep -q "cannot join the domain" "$work/old-slave.out" && fail "expired slave: DDS's words: $(cat "$work/old-slave.out")"
    "$slp" run layup.slp --devices dds --domain "$domain" --security "$work/cell/old-run" >"$work/old-run.out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "expired run: status $status: $(cat "$work/old-run.out")"
    grep -qF "slp run: $refused $work/cell/old-run/permissions.p7s expired at $old_date (its not_after; now " \
      "$work/old-run.out" || fail "expired run: $(cat "$work/old-run.out")"
    # Permissions that expire within seconds: a slave serving, and a run of many cycles against a
    # slave whose permissions hold. Each ends when its permissions' validity passes (the dates have
    # whole seconds: 3 to 4 s from now; on a loaded machine the run may still be finding the cell
    # then, and is told so too); a machine so loaded that either joins only after that is refused
    # before it joins instead, which the test says and accepts.
    "$source/tools/make-secure-cell" --valid-until "+4 seconds" "$work/cell" brief-slave brief-run >/dev/null \
      || fail "make-secure-cell (brief)"
    start_slave slave --security "$work/cell/slave"
    start_slave brief --security "$work/cell/brief-slave" --partition brief
    brief=$slave_pid
    "$slp" run layup.slp --cycles 100000 --devices dds --domain "$domain" --time-limit 0.5 \
      --security "$work/cell/brief-run" \
      >"$work/brief-run.out" 2>&1
    status=$?
    # The slave ends by itself (it used to run on): at most 30 s are waited for it.
    waited=0
    while kill -0 "$brief" 2>/dev/null && [ $waited -lt 300 ]; do
      sleep 0.1
      waited=$((waited + 1))
    done
    kill -0 "$brief" 2>/dev/null && fail "brief slave: still running 30 s after the run ended, its permissions expired"
    wait "$brief"
    brief_status=$?
    [ $brief_status -eq 1 ] || fail "brief slave: status $brief_status"
    if grep -qF "slp slave: $refused" "$work/brief.err"; then
      echo "note: the brief slave joined only after its permissions expired: $(cat "$work/brief.err")"
    else
      grep -q "^slp slave: its permissions are no longer valid: the permissions document .*/brief-slave/permissions.p7s expired at .*: DDS Security has taken this slave off the bus" \
        "$work/brief.err" || fail "brief slave: $(cat "$work/brief.err")"
    fi
    [ $status -eq 1 ] || fail "brief run: status $status: $(tail -3 "$work/brief-run.out")"
    if grep -qF "slp run: $refused" "$work/brief-run.out"; then
      echo "note: the brief run joined only after its permissions expired: $(cat "$work/brief-run.out")"
    else
      # At a device's request, or at the side channel's (a servo's truth, say).
      grep -qE "(did not answer .*|nothing answers on .*): this run's own permissions expired while it ran" \
        "$work/brief-run.out" || fail "brief run: $(tail -3 "$work/brief-run.out")"
    fi
    # Nothing else on the partition: a secured run is pointed at the slaves' permissions.
    stop_slave "$slave_pid"
    printf 'TIME LIMIT START 0.5\n' >"$work/start.devices"
    "$slp" run layup.slp --devices dds --domain "$domain" --partition empty --devices-file "$work/start.devices" \
      --security "$work/cell/run" >"$work/none.out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "nothing there: status $status: $(cat "$work/none.out")"
    grep -qF "In a secured cell a slave whose permissions have expired (or whose certificate is of another authority) is refused by every participant and cannot be heard: look at the not_after of the slaves' permissions first (this run's own are valid)" \
      "$work/none.out" || fail "nothing there: $(cat "$work/none.out")"
    ;;
  first-contact)
    # A first contact that stalls is retried by joining afresh (issue 23, item 11; docs/devices.md,
    # "Discovery"). SLP_BUS_TEST_STALLED_JOINS=N makes the run's first N joins in a partition no
    # slave serves, as a lost discovery leaves them: the announcements are heard (they have a
    # participant's listing of their own), the pairs are never matched. One stalled join: after
    # half the start limit (0.5 s of 1) the run joins afresh, says so, and gives the in-process
    # output; two: it ends before anything is asked of the cell, status 1, naming what was not
    # discovered (it used to wait the start limit at `start`, and fail with "did not answer").
    start_slave slave
    printf 'TIME LIMIT START 1\n' >"$work/start.devices"
    "$slp" run layup.slp --cycles 1 --seed 3 >"$work/in.out" 2>&1 || fail "in process"
    note="slp: note: the first contact with the cell on domain $domain, partition \`cell\` stalled (its slaves' readers and writers not discovered within 0.5 s), so the run left the bus and joined it afresh"
    { echo "$note"; cat "$work/in.out"; } >"$work/expected.out"
    SLP_BUS_TEST_STALLED_JOINS=1 "$slp" run layup.slp --cycles 1 --seed 3 --devices dds --domain "$domain" \
      --devices-file "$work/start.devices" >"$work/out" 2>&1
    status=$?
    [ $status -eq 0 ] || fail "one stalled join: status $status: $(cat "$work/out")"
    cmp -s "$work/expected.out" "$work/out" || { diff "$work/expected.out" "$work/out"; fail "one stalled join: output"; }
    SLP_BUS_TEST_STALLED_JOINS=2 "$slp" run layup.slp --cycles 1 --seed 3 --devices dds --domain "$domain" \
      --devices-file "$work/start.devices" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "two stalled joins: status $status: $(cat "$work/out")"
    expected="slp run: the first contact with the cell on domain $domain, partition \`cell\` did not complete within 1 s, so nothing has moved: its devices are announced, but the readers and writers of the actuators' commands, the sensors' readings and the simulated cell's side channel were not discovered, even after joining the bus afresh"
    [ "$(cat "$work/out")" = "$note
$expected" ] || fail "two stalled joins: $(cat "$work/out")"
    stop_slave "$slave_pid"
    [ "$(grep -c "^slp slave: held by " "$work/slave.err")" -eq 1 ] || fail "the cell was started by a stalled run"
    ;;
  real-hold)
    # A real cell's slave keeps a hold as a simulated cell's does (issue 23, item 3; docs/devices.md,
    # "One run at a time"): `slp slave --no-simulation` announces a hold, which a session takes
    # before its first motion; a second run is refused, naming the session; `slp devices` shows
    # the hold and breaks it, and the old holder's next motion is refused (code 8); a run after it
    # takes the cell and releases it at its end. (A real cell's slaves kept no hold: the second run
    # went on and commanded the same arm.)
    start_slave slave --no-simulation
    {
      echo "USE TASK \"$cells/layup.itask\""
      echo "USE STATES \"$cells/layup.states\""
      echo "USE POSITIONS \"$cells/layup.pos\""
      echo "MOVE puma TO stack"
    } >"$work/first.slp"
    real_held() {
      for _ in $(seq 40); do
        "$slp" devices --domain "$domain" --time-limit 0.2 >"$work/list" 2>&1
        grep -q "^devices of .*: $1" "$work/list" && return 0
      done
      fail "the hold never showed \`$1\`: $(cat "$work/list")"
    }
    mkfifo "$work/a.in"
    "$slp" repl --devices dds --domain "$domain" <"$work/a.in" >"$work/a.out" 2>&1 &
    session=$!
    pids="$pids $session"
    exec 3>"$work/a.in"
    cat "$work/first.slp" >&3
    real_held "held by .* pid $session, for "
    grep -q "^hold  *- .* answers  *.* pid $slave_pid$" "$work/list" || fail "no hold row: $(cat "$work/list")"
    "$slp" run "$work/first.slp" --devices dds --domain "$domain" >"$work/b.out" 2>&1
    [ $? -eq 1 ] || fail "the second run was not refused: $(cat "$work/b.out")"
    grep -qx "slp run: the real cell of .* pid $slave_pid is held by another run (.* pid $session, for [0-9.]* s): a cell serves one run at a time; wait for that run to end, or break a stale hold with \`slp devices --break-hold\`" \
      "$work/b.out" || fail "the refusal: $(cat "$work/b.out")"
    "$slp" devices --domain "$domain" --time-limit 0.3 --break-hold >"$work/break" 2>&1 || fail "break: $(cat "$work/break")"
    grep -q "^devices of .* pid $slave_pid: broke the hold of .* pid $session, for " "$work/break" || fail "break: $(cat "$work/break")"
    echo "MOVE puma TO start" >&3
    exec 3>&-
    wait "$session"
    grep -q "answered code 8 (the cell is not this run's: held by another, or its hold broken)" "$work/a.out" \
      || fail "the broken holder went on: $(cat "$work/a.out")"
    # The old holder's fault stopped the arm (its halt after the fault is an emergency stop, which
    # anyone may send): a real cell's arm moves again after INITIALIZE (no simulated cell is built afresh).
    { sed -n 1,3p "$work/first.slp"; echo "INITIALIZE puma"; echo "MOVE puma TO stack"; } >"$work/after.slp"
    "$slp" run "$work/after.slp" --devices dds --domain "$domain" >"$work/c.out" 2>&1 || fail "after the break: $(cat "$work/c.out")"
    real_held "not held"
    stop_slave "$slave_pid"
    grep -q "^slp slave: released by .* pid " "$work/slave.err" || fail "not released: $(cat "$work/slave.err")"
    ;;
  missing-device)
    # The slave serves a cell whose table answers at another address and whose force sensor has
    # another activation: before the first motion the run names both, status 1, nothing sent to
    # an actuator but its pose question (--verbose shows no command: the output is the one line).
    sed -e 's/^table 82$/table 90/' -e 's/^83 20 1$/83 21 1/' "$cells/layup.itask" >"$work/lacking.itask"
    grep -q "^table 90$" "$work/lacking.itask" && grep -q "^83 21 1$" "$work/lacking.itask" || fail "no lacking cell"
    "$slp" slave --task "$work/lacking.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
      --domain "$domain" 2>"$work/slave.err" &
    slave_pid=$!
    pids="$pids $slave_pid"
    # The force sensor is never announced: the check waits the whole start limit (5 s here).
    printf 'TIME LIMIT START 5\n' >"$work/start.devices"
    "$slp" run layup.slp --devices dds --domain "$domain" --time-limit 0.5 --devices-file "$work/start.devices" \
      --verbose >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    expected="slp run: not every device of the installed task answers on domain $domain, partition \`cell\` within 5 s, so nothing has moved: actuator \`table\` (address 82) does not answer; $force is not announced"
    [ "$(cat "$work/out")" = "$expected" ] || fail "message: $(cat "$work/out")"
    ;;
  real-cell)
    # A slave serving the devices only (no simulator's side channel, as a real cell's slaves): a
    # program without SIMULATE statements runs (WAIT waits in real time); one with a SIMULATE
    # statement stops there with a runtime error, every actuator halted first.
    start_slave slave --no-simulation
    {
      echo "USE TASK \"$cells/layup.itask\""
      echo "USE STATES \"$cells/layup.states\""
      echo "USE POSITIONS \"$cells/layup.pos\""
      echo "MOVE puma TO stack"
      echo "MOVE puma TO start"
      echo "WAIT 0.05 SECONDS"
      echo "MOVE table BY (0, 0, 0, 15, 0, 0)"
      echo "PRINT \"moved in cycle \", cycle"
    } >"$work/moves.slp"
    "$slp" run "$work/moves.slp" --cycles 2 --devices dds --domain "$domain" >"$work/out" 2>&1 \
      || fail "on the real cell: $(cat "$work/out")"
    grep -qx "moved in cycle 2" "$work/out" || fail "output: $(cat "$work/out")"
    { sed -n 1,5p "$work/moves.slp"; echo "SIMULATE OFFSET OF start AS (1.2, 0, 0, 0, 0, 0)"; echo 'PRINT "went on"'; } \
      >"$work/simulate.slp"
    "$slp" run "$work/simulate.slp" --devices dds --domain "$domain" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -qF "simulate.slp:6:1: error: SIMULATE OFFSET needs a simulated cell, and the cell on the bus (domain $domain, partition \`cell\`) is a real one: its slaves announce no simulated cell" "$work/out" \
      || fail "message: $(cat "$work/out")"
    ! grep -q "went on" "$work/out" || fail "went on: $(cat "$work/out")"
    halted_all
    stop_slave "$slave_pid"
    # Digital I/O on a real cell (the pegs cell's slave, no simulation): the SET is acknowledged,
    # and WAIT FOR polls the input at once and every 0.1 s up to the limit (four reads for 0.3 s,
    # which pass in real time there: counted here, not timed), and, the input reading OFF (no
    # simulator sets it), times out with every actuator halted.
    pegs=$source/definitions/pegs
    "$slp" slave --task "$pegs/pegs.itask" --states "$pegs/pegs.states" --positions "$pegs/pegs.pos" \
      --domain "$domain" --no-simulation 2>"$work/pegs.err" &
    slave_pid=$!
    pids="$pids $slave_pid"
    printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nSET valve OF gripper TO ON\nWAIT FOR present OF partswitch WITHIN 0.3 SECONDS\nPRINT "not reached"\n' \
      "$pegs/pegs.itask" "$pegs/pegs.states" "$pegs/pegs.pos" >"$work/wait.slp"
    "$slp" run "$work/wait.slp" --verbose --devices dds --domain "$domain" >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "WAIT FOR: status $status, not 1: $(cat "$work/out")"
    grep -qx "gripper (address 85): 14 (set an output) bit 0 ON -> 99" "$work/out" \
      || fail "the SET was not acknowledged: $(cat "$work/out")"
    reads=$(grep -cx "partswitch (address 86): 15 (report a channel's level) bit 0 -> 99 level 0" "$work/out")
    [ "$reads" -eq 4 ] || fail "$reads reads of the input, not 4: $(cat "$work/out")"
    grep -qF "wait.slp:5:1: error: \`WAIT FOR\` timed out: input \`present\` of \`partswitch\` did not read ON within 0.3 seconds" \
      "$work/out" || fail "no TIMEOUT: $(cat "$work/out")"
    ! grep -q "not reached" "$work/out" || fail "went on after the TIMEOUT: $(cat "$work/out")"
    grep -q "^slp slave: actuator at address 80: 12 halt$" "$work/pegs.err" || fail "puma not halted: $(cat "$work/pegs.err")"
    ;;
  motion-limit)
    # The first move of puma to a state answered 1 s late. With a motion limit of 0.3 s and no
    # speed floor it is a late reply; with a floor of 100 mm/s the move's distance gives it seconds
    # more, and the run is the in-process one; a move answered far too late (stuck) still fails.
    printf 'TIME LIMIT MOTION 0.3\nSPEED FLOOR 100 MM PER SECOND\n' >"$work/floor.devices"
    printf 'TIME LIMIT MOTION 0.3\n' >"$work/fixed.devices"
    "$slp" run layup.slp --cycles 1 --seed 5 >"$work/in.out" 2>&1 || fail "in process"
    start_slave slave --delay-at puma/3:1 1
    "$slp" run layup.slp --cycles 1 --seed 5 --devices dds --domain "$domain" --devices-file "$work/floor.devices" \
      >"$work/bus.out" 2>&1 || fail "with a speed floor: $(cat "$work/bus.out")"
    cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "output differs"; }
    stop_slave "$slave_pid"
    late="layup.slp:21:1: error: actuator \`puma\` (address 80) did not answer command 3 (move to a state) within its time limit: its slave is lost or too slow"
    start_slave slave --delay-at puma/3:1 1
    "$slp" run layup.slp --cycles 1 --devices dds --domain "$domain" --devices-file "$work/fixed.devices" >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "without a floor: $(cat "$work/out")"
    grep -qxF "$late" "$work/out" || fail "without a floor: $(cat "$work/out")"
    stop_slave "$slave_pid"
    start_slave slave --delay-at puma/3:1 600
    "$slp" run layup.slp --cycles 1 --devices dds --domain "$domain" --devices-file "$work/floor.devices" >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "stuck: $(cat "$work/out")"
    grep -qxF "$late" "$work/out" || fail "stuck: $(cat "$work/out")"
    ;;
  sensor-max-age)
    # The force sensor streamed with samples 10 s old. The devices file's maximum age of the force
    # sensor wins over the one of every sensor: 60 s lets the run complete; 1 s stops it at the
    # first force reading; a name the task has not is told where it is written.
    start_slave slave --stream force 500 --stream-lag 10
    printf 'MAXIMUM AGE 0.5\nMAXIMUM AGE OF force 60 SECONDS\n' >"$work/old.devices"
    printf 'MAXIMUM AGE 600\nMAXIMUM AGE OF force 1\n' >"$work/young.devices"
    printf '# two typos\nMAXIMUM AGE OF forse 60\nMAXIMUM AGE OF camra 1\n' >"$work/typo.devices"
    "$slp" run layup.slp --cycles 2 --devices dds --domain "$domain" --devices-file "$work/old.devices" \
      >"$work/out" 2>&1 || fail "an age of 60 s: $(cat "$work/out")"
    grep -q "^ply 2 laid$" "$work/out" || fail "an age of 60 s: $(cat "$work/out")"
    "$slp" run layup.slp --cycles 2 --devices dds --domain "$domain" --devices-file "$work/young.devices" \
      >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "an age of 1 s: $(cat "$work/out")"
    grep -qxF "layup.slp:24:1: error: $force: a reading found its latest streamed sample older than its maximum age: the stream is late or stopped" "$work/out" \
      || fail "an age of 1 s: $(cat "$work/out")"
    "$slp" run layup.slp --devices dds --domain "$domain" --devices-file "$work/typo.devices" >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "a typo: $(cat "$work/out")"
    # Both at once, each at the name, with the file's line and a caret (as any definition file's).
    printf '%s\n' "$work/typo.devices:2:16: error: MAXIMUM AGE OF \`forse\`: the installed task has no sensor \`forse\` (did you mean \`force\`?)" \
      "MAXIMUM AGE OF forse 60" "               ^~~~~" \
      "$work/typo.devices:3:16: error: MAXIMUM AGE OF \`camra\`: the installed task has no sensor \`camra\` (did you mean \`camera\`?)" \
      "MAXIMUM AGE OF camra 1" "               ^~~~~" >"$work/typo.expected"
    cmp -s "$work/out" "$work/typo.expected" || { diff "$work/typo.expected" "$work/out"; fail "a typo"; }
    ;;
  hostile-values)
    # A participant sending what no run sends (issue 23, item 9; tests/bus/intruder --hostile-values):
    # each is refused, none moves the simulated arm (a side channel's program cycle of 1e300 was
    # converted to an int, undefined behaviour that the sanitizer build aborted on), and the slave
    # then serves a run as before.
    start_slave slave
    "$intruder" --hostile-values "$domain" cell >"$work/hostile" 2>&1 || fail "intruder: $(cat "$work/hostile")"
    printf '%s\n' "move to x 1e300: 4" "move by nan: 4" "reading at 1000: no reply" \
      "teach nan: 1 teach: value 3 is nan, not finite" "teach: 0 " \
      "program cycle 1e300: 1 program cycle: the cycle number 1e+300 is no whole number from 0 to 2147483647" \
      "pose: 99 (0, 0, 0, 0, 0, 0)" >"$work/hostile.expected"
    cmp -s "$work/hostile" "$work/hostile.expected" || { diff "$work/hostile.expected" "$work/hostile"; fail "hostile values"; }
    "$slp" run layup.slp --cycles 2 --seed 3 >"$work/in.out" 2>&1 || fail "in process"
    "$slp" run layup.slp --cycles 2 --seed 3 --devices dds --domain "$domain" >"$work/out" 2>&1 || fail "the run after: $(cat "$work/out")"
    cmp -s "$work/in.out" "$work/out" || fail "the run after is not the in-process one: $(cat "$work/out")"
    ;;
  forged-names)
    # A forged slave (tests/bus/intruder --forge-slave) announces names with a terminal's escape
    # sequences, one with a line break that forges a row of the listing, and refuses the run's
    # `start` with words that clear the screen (issue 23, item 10): each control character is
    # printed escaped, as \xHH.
    "$intruder" --forge-slave "$domain" cell >/dev/null 2>&1 &
    pids="$pids $!"
    esc=$(printf '\033')
    "$slp" devices --domain "$domain" >"$work/list" 2>&1
    grep -q "$esc" "$work/list" && fail "an escape printed raw: $(od -c "$work/list" | head -20)"
    grep -q '^simulated cell  -        \\x1b\]0;owned\\x07cell ' "$work/list" || fail "the cell's name: $(cat "$work/list")"
    grep -q '^sensor          84/1     x\\x0aactuator        99       fake ' "$work/list" || fail "the forged row: $(cat "$work/list")"
    grep -q '^actuator        99' "$work/list" && fail "a forged row: $(cat "$work/list")"
    grep -q '^output          86/0     valve of \\x1b\]0;owned\\x07module ' "$work/list" || fail "the I/O line's name: $(cat "$work/list")"
    "$slp" run layup.slp --devices dds --domain "$domain" >"$work/out" 2>&1
    [ $? -eq 1 ] || fail "the run: $(cat "$work/out")"
    grep -q "$esc" "$work/out" && fail "an escape printed raw by the run: $(od -c "$work/out" | head)"
    grep -qxF 'slp run: \x1b[2J\x1b]0;owned\x07refused' "$work/out" || fail "the run: $(cat "$work/out")"
    ;;
  flood)
    # A flood (issue 23, item 1; tests/bus/intruder --flood): 5,000 readings at random addresses
    # and 5,000 side-channel calls from new client keys. The slave answers only what it serves
    # (the readings are left unanswered, and counted), takes every request waiting rather than 8 at
    # a time (a run's requests waited behind a flood's, and runs failed until the slave was
    # restarted), and a run after the flood gets the in-process output.
    start_slave slave
    "$intruder" --flood readings 5000 0 "$domain" cell >/dev/null 2>&1 || fail "the readings' flood"
    "$intruder" --flood teach 5000 0 "$domain" cell >/dev/null 2>&1 || fail "the calls' flood"
    "$slp" run layup.slp --cycles 2 --seed 5 >"$work/in.out" 2>&1 || fail "in process"
    "$slp" run layup.slp --cycles 2 --seed 5 --devices dds --domain "$domain" >"$work/out" 2>&1 || fail "the run after: $(cat "$work/out")"
    cmp -s "$work/in.out" "$work/out" || fail "the run after is not the in-process one: $(cat "$work/out")"
    # A monitor reading the force sensor 5,000 times a second beside a run (issue 23, item 6): the
    # run holds the cell, so the monitor's readings are not answered while it runs (they drew from
    # the run's random numbers, and made its replies late): the run's output is the in-process one.
    "$intruder" --flood monitor 10000 5000 "$domain" cell >"$work/monitor" 2>&1 &
    flooder=$!
    "$slp" run layup.slp --cycles 2 --seed 5 --devices dds --domain "$domain" >"$work/out" 2>&1 || fail "the run beside a monitor: $(cat "$work/out")"
    wait "$flooder" || fail "the monitor's flood: $(cat "$work/monitor")"
    cmp -s "$work/in.out" "$work/out" || { diff "$work/in.out" "$work/out"; fail "the run beside a monitor is not the in-process one"; }
    stop_slave "$slave_pid"
    grep -q "^slp slave: answered [0-9]* requests, \(refused [1-9][0-9]* requests of other runs while the cell was held, \)\?left 5000 requests for devices it does not serve unanswered$" "$work/slave.err" \
      || fail "the slave's count: $(cat "$work/slave.err")"
    ;;
  one-run)
    # A cell belongs to one run at a time (issue 23, item 3; docs/devices.md, "One run at a time").
    # Session A (the REPL, fed line by line through a FIFO) holds the cell from its first motion
    # on; a second run is refused before anything moves, naming A; a side-channel call and a
    # command from another participant are refused too; A's output is the in-process one. Then a
    # killed session's hold goes stale with its liveliness and the next run takes the cell, and an
    # operator breaks a live hold with `slp devices --break-hold`.
    start_slave slave
    "$slp" repl --seed 4 <layup.slp >"$work/in.out" 2>&1 || fail "in process: $(cat "$work/in.out")"
    # held_by PATTERN: polls `slp devices` until its hold line matches (at most 40 listings).
    held_by() {
      for _ in $(seq 40); do
        "$slp" devices --domain "$domain" --time-limit 0.2 >"$work/list" 2>&1
        grep -q "^simulated cell of .*: $1" "$work/list" && return 0
      done
      fail "the hold never showed \`$1\`: $(cat "$work/list")"
    }
    mkfifo "$work/a.in"
    "$slp" repl --seed 4 --devices dds --domain "$domain" <"$work/a.in" >"$work/a.out" 2>&1 &
    session=$!
    pids="$pids $session"
    exec 3>"$work/a.in"
    sed -n 1,21p layup.slp >&3  # up to the first motion: the session's `start` holds the cell
    held_by "held by .* pid $session, for "
    "$slp" run layup.slp --devices dds --domain "$domain" >"$work/b.out" 2>&1
    [ $? -eq 1 ] || fail "the second run was not refused: $(cat "$work/b.out")"
    grep -qx "slp run: the simulated cell is held by another run (.* pid $session, for [0-9.]* s): a cell serves one run at a time; wait for that run to end, or break a stale hold with \`slp devices --break-hold\`" \
      "$work/b.out" || fail "the refusal: $(cat "$work/b.out")"
    "$intruder" --hostile-values "$domain" cell >"$work/hostile" 2>&1 || fail "intruder: $(cat "$work/hostile")"
    grep -qx "teach nan: 1 the simulated cell is held by another run (.* pid $session, for [0-9.]* s): a cell serves one run at a time; wait for that run to end, or break a stale hold with \`slp devices --break-hold\`" "$work/hostile" \
      || fail "a side-channel call of another participant: $(cat "$work/hostile")"
    grep -qx "teach: 1 the simulated cell is held by another run (.* pid $session, for [0-9.]* s): .*" "$work/hostile" \
      || fail "a well-formed teach of another participant: $(cat "$work/hostile")"
    grep -qx "move by nan: 8" "$work/hostile" || fail "a command of another participant: $(cat "$work/hostile")"
    grep -q "^program cycle 1e300: 1 the simulated cell is held by another run" "$work/hostile" || fail "cycle: $(cat "$work/hostile")"
    tail -n +22 layup.slp >&3
    exec 3>&-
    wait "$session" || fail "session A: $(cat "$work/a.out")"
    cmp -s "$work/in.out" "$work/a.out" || { diff "$work/in.out" "$work/a.out"; fail "session A's output changed"; }
    held_by "not held"
    # A session killed while it holds: its hold goes stale when its liveliness is lost, and the next
    # run takes the cell.
    mkfifo "$work/c.in"
    "$slp" repl --devices dds --domain "$domain" <"$work/c.in" >"$work/c.out" 2>&1 &
    session=$!
    exec 3>"$work/c.in"
    sed -n 1,21p layup.slp >&3
    held_by "held by .* pid $session, for "
    kill -9 "$session"
    wait "$session" 2>/dev/null
    exec 3>&-
    held_by "held by .* pid $session, for [0-9.]* s (stale: "
    "$slp" run layup.slp --cycles 2 --seed 5 >"$work/in2.out" 2>&1 || fail "in process"
    "$slp" run layup.slp --cycles 2 --seed 5 --devices dds --domain "$domain" >"$work/d.out" 2>&1 \
      || fail "after a killed session: $(cat "$work/d.out")"
    cmp -s "$work/in2.out" "$work/d.out" || fail "after a killed session: $(cat "$work/d.out")"
    grep -q "^slp slave: the stale hold of .* pid $session (its liveliness lost) taken over$" "$work/slave.err" \
      || fail "no takeover: $(cat "$work/slave.err")"
    # An operator breaks a live hold (a session that went on holding, as a hung run would): the
    # old holder's next motion is refused.
    mkfifo "$work/e.in"
    "$slp" repl --devices dds --domain "$domain" <"$work/e.in" >"$work/e.out" 2>&1 &
    session=$!
    pids="$pids $session"
    exec 3>"$work/e.in"
    sed -n 1,21p layup.slp >&3
    held_by "held by .* pid $session, for "
    "$slp" devices --domain "$domain" --time-limit 0.3 --break-hold >"$work/break" 2>&1 || fail "break: $(cat "$work/break")"
    grep -q "^simulated cell of .*: broke the hold of .* pid $session, for " "$work/break" || fail "break: $(cat "$work/break")"
    echo "MOVE puma TO start" >&3
    exec 3>&-
    wait "$session"
    grep -q "answered code 8 (the cell is not this run's: held by another, or its hold broken)" "$work/e.out" \
      || fail "the broken holder went on: $(cat "$work/e.out")"
    ;;
  lost-writer)
    # Liveliness per slave, not per topic (issue 23, item 5): another participant's writers of
    # replies live (tests/bus/intruder --live-writers) while the slave, with a lease of 0.3 s, ends
    # abruptly before a force reading; the run's limit is 5 s. The run finds the slave lost by its
    # own writer's lease and says so (it used to wait out the limit and call the slave too slow).
    "$intruder" --live-writers "$domain" cell >"$work/live.out" 2>&1 &
    pids="$pids $!"
    start_slave slave --lease 0.3 --exit-at $cycle1_force
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 5 >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -q "^live$" "$work/live.out" || fail "the live writers: $(cat "$work/live.out")"
    grep -qxF "layup.slp:25:1: error: $force did not answer a reading: its slave lost liveliness (no sign of life within its lease)" "$work/out" \
      || fail "not the lost slave: $(cat "$work/out")"
    ;;
  duplicates)
    # Two slaves serving the same devices on one partition (issue 23, item 4): a fault before the
    # first motion naming both, nothing asked of either; the same cell split across two slaves
    # (`--serve`, each device announced once) runs as in process.
    start_slave one
    one=$slave_pid
    start_slave two
    two=$slave_pid
    # Both slaves discovered first (a slave that joins after the run's check is not seen by it).
    for _ in $(seq 40); do
      "$slp" devices --domain "$domain" --time-limit 0.2 >"$work/list" 2>&1
      [ "$(grep -cE "^simulated cell +- " "$work/list")" -eq 2 ] && break
    done
    # The run's check sees a slave its own participant has discovered: one still being discovered
    # when the check has heard every device is not seen (docs/devices.md, "Before the first
    # motion"), so a run that went on with one slave is tried again, at most three times in all.
    for _ in 1 2 3; do
      "$slp" run layup.slp --cycles 1 --devices dds --domain "$domain" >"$work/out" 2>&1
      status=$?
      [ $status -eq 1 ] && break
      echo "note: the run did not see the second slave: $(head -1 "$work/out")"
    done
    [ $status -eq 1 ] || fail "two slaves of one cell: $(cat "$work/out")"
    grep -q "^slp run: two slaves on domain $domain, partition \`cell\` serve the same devices, so nothing has moved (each would answer, and a command would move both cells): the simulated cell by .* pid [0-9]* and .* pid [0-9]*; actuator \`puma\` (address 80) by " "$work/out" \
      || fail "the duplicates: $(cat "$work/out")"
    grep -q "pid $one" "$work/out" && grep -q "pid $two" "$work/out" || fail "not both named: $(cat "$work/out")"
    stop_slave "$one"
    stop_slave "$two"

    start_slave arm --serve puma,camera,force
    arm=$slave_pid
    start_slave table --serve table --no-simulation
    table=$slave_pid
    # (Not the in-process output: the table's slave is not the simulated cell, whose table then
    # never turns.)
    "$slp" run layup.slp --cycles 2 --seed 5 --devices dds --domain "$domain" >"$work/out" 2>&1 \
      || fail "the split cell: $(cat "$work/out")"
    grep -q "^ply 2 laid$" "$work/out" || fail "the split cell: $(cat "$work/out")"
    stop_slave "$arm"
    stop_slave "$table"
    grep -q "^slp slave: answered [1-9][0-9]* requests" "$work/table.err" || fail "the table's slave: $(cat "$work/table.err")"
    ;;
  own-stall)
    # A run stopped for 3 s (SIGSTOP) in the middle of its cycles, with a time limit of 1 s (issue
    # 23, item 11): when it goes on, the slave's lease seems to have run out and a reply's limit too,
    # only because the run itself heard nothing; it tells its own stall from a lost slave and
    # completes with the in-process output.
    start_slave slave
    "$slp" run layup.slp --cycles 60 --seed 6 >"$work/in.out" 2>&1 || fail "in process"
    "$slp" run layup.slp --cycles 60 --seed 6 --devices dds --domain "$domain" --time-limit 1 >"$work/out" 2>&1 &
    run=$!
    pids="$pids $run"
    for _ in $(seq 500); do
      grep -q "^slp slave: held by .* pid $run$" "$work/slave.err" && break
      sleep 0.01
    done
    kill -STOP "$run" || fail "the run ended before it was stopped: $(cat "$work/out")"
    for _ in $(seq 50); do
      grep -q "^State:.*T" "/proc/$run/status" && break
      sleep 0.02
    done
    grep -q "^State:.*T" "/proc/$run/status" || fail "the run is not stopped: $(cat "/proc/$run/status")"
    sleep 3
    kill -CONT "$run"
    wait "$run" || fail "the run after its stall: $(cat "$work/out")"
    cmp -s "$work/in.out" "$work/out" || { diff "$work/in.out" "$work/out"; fail "output after the stall"; }
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac
echo "ok: $mode"
