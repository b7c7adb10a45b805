#!/bin/sh
# A slave under a flood (docs/performance.md, "The slave under a flood"; issue 23, item 1): one
# `slp slave` of the lay-up cell, a hostile participant (tests/bus/intruder --flood) sending
# COUNT requests of a KIND (`readings` at random addresses, `monitor` readings of the force sensor
# the run reads too, issue 23 item 6, `teach` calls from new client keys) at
# RATE a second (0: as fast as it can), FLOODS times one after another, each with a run of
# programs/layup.slp (3 cycles) against the slave while it floods, then a run after them. Prints the slave's resident memory before, after the flood
# and at the end (VmRSS, MiB), the flood's rate, and each run's status and wall time: memory that
# stops growing from one flood to the next is bounded. Run it in a
# network namespace of its own (`unshare -n`, loopback up). With SECURE=1 in the environment the
# cell is secured (tools/make-secure-cell): the slave and the run with the `cell` role, the flooder
# with the `monitor` role.
#   bench/slave_flood.sh SLP SOURCE_DIR INTRUDER KIND COUNT RATE [FLOODS [DOMAIN]]
set -u
slp=$1 source=$2 intruder=$3 kind=$4 count=$5 rate=$6 floods=${7:-1} domain=${8:-90}
cells=$source/definitions/layup
work=$(mktemp -d)
trap 'kill "$slave" 2>/dev/null; rm -rf "$work"' EXIT
slave_security= run_security= flood_security=
if [ "${SECURE:-0}" = 1 ]; then
  "$source/tools/make-secure-cell" "$work/cell" slave run watcher:monitor >/dev/null || exit 1
  slave_security="--security $work/cell/slave" run_security="--security $work/cell/run"
  flood_security=$work/cell/watcher
fi
rss() { awk '/^VmRSS/ { printf "%.1f", $2 / 1024 }' "/proc/$1/status"; }
now_ms() { echo $(($(date +%s%N) / 1000000)); }
timed_run() {
  start=$(now_ms)
  (cd "$source/programs" && "$slp" run layup.slp --cycles 3 --devices dds --domain "$domain" $run_security >"$work/run.$1" 2>&1)
  status=$?
  echo "$1: status $status, $(($(now_ms) - start)) ms $(grep -m1 ': error:' "$work/run.$1")"
}
"$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
  --domain "$domain" $slave_security 2>"$work/slave.err" &
slave=$!
sleep 1
timed_run "run before"
echo "slave before the flood: $(rss $slave) MiB"
for flood in $(seq 1 "$floods"); do
  "$intruder" --flood "$kind" "$count" "$rate" "$domain" cell $flood_security >"$work/flood" 2>&1 &
  flooder=$!
  timed_run "run during flood $flood"
  wait $flooder
  echo "flood $flood: $(tr '\n' ' ' <"$work/flood"); the slave then: $(rss $slave) MiB"
done
timed_run "run after"
echo "slave at the end: $(rss $slave) MiB"
