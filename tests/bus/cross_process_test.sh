#!/bin/sh
# The cell across processes (docs/devices.md): starts its own `slp slave` on loopback and a domain
# of its own, runs `slp run --devices dds` against it, and ends the slave.
#   cross_process_test.sh same-output|slave-killed|no-slave SLP SOURCE_DIR DOMAIN
set -u
mode=$1 slp=$2 source=$3 domain=$4
cells=$source/definitions/layup
work=$(mktemp -d)
slave_pid=
cleanup() {
  [ -n "$slave_pid" ] && kill "$slave_pid" 2>/dev/null && wait "$slave_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

start_slave() {
  "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
    --domain "$domain" "$@" 2>"$work/slave.err" &
  slave_pid=$!
}

cd "$source/programs" || fail "no programs folder"
case $mode in
  same-output)
    # The same program and seed: the same output, report and trace in process and across processes.
    start_slave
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
    # The slave ends abruptly in the middle of the first lay-up (its 53rd answer is the one before a
    # force reading: the request pattern is deterministic for the seed): a positioned device fault naming
    # the sensor and what went wrong, status 1, well within the limits (no hang).
    start_slave --exit-after 53
    "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" --time-limit 0.5 >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    grep -q "^layup.slp:25:1: error: sensor \`force\` (address 83, activation 20) did not answer a reading within its time limit: its slave is lost or too slow$" "$work/out" \
      || fail "no device fault: $(cat "$work/out")"
    grep -q "the run stopped in cycle 1 of 3" "$work/out" || fail "no stop line: $(cat "$work/out")"
    wait "$slave_pid"
    slave_status=$?
    slave_pid=
    [ $slave_status -eq 137 ] || fail "slave status $slave_status"
    ;;
  no-slave)
    # Nothing answers on the domain: a clear error within the time limit, status 1.
    "$slp" run layup.slp --devices dds --domain "$domain" --time-limit 0.5 >"$work/out" 2>&1
    status=$?
    [ $status -eq 1 ] || fail "status $status, not 1: $(cat "$work/out")"
    expected="slp run: the simulated cell did not answer \`start\` within 0.5 s: is \`slp slave\` running on domain $domain, partition \`cell\`?"
    [ "$(cat "$work/out")" = "$expected" ] || fail "message: $(cat "$work/out")"
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac
echo "ok: $mode"
