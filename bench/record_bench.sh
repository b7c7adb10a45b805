#!/bin/sh
# What writing the record costs (docs/performance.md, "Recording a run"; issue 26): PROGRAM (of
# programs/) run for CYCLES cycles on the simulated cell, ROUNDS times without and with
# `--record FILE` in turn (a pair a round, so that a machine whose speed drifts moves both), each
# run's CPU seconds (user + system) and wall seconds taken by /usr/bin/time. Prints the medians
# and the median of the rounds' ratios, and the record's size.
#   bench/record_bench.sh SLP SOURCE_DIR [PROGRAM [CYCLES [ROUNDS]]]
set -u
slp=$(realpath "$1") source=$(realpath "$2") program=${3:-layup.slp} cycles=${4:-5000} rounds=${5:-15}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source/programs" || exit 2
timed() {  # timed OUT ARGS...: appends "cpu wall" of one run to OUT
  out=$1
  shift
  /usr/bin/time -f '%U %S %e' -o "$work/t" "$slp" run "$program" --cycles "$cycles" "$@" >/dev/null 2>&1
  awk '{ printf "%.3f %.3f\n", $1 + $2, $3 }' "$work/t" >>"$out"
}
timed "$work/warm"  # the caches warm
for round in $(seq 1 "$rounds"); do
  timed "$work/plain"
  timed "$work/recorded" --record "$work/run.rec"
done
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
paste -d' ' "$work/plain" "$work/recorded" >"$work/pairs"
echo "$program, $cycles cycles, $rounds rounds; record $(wc -c <"$work/run.rec") bytes"
echo "cpu s:  plain $(cut -d' ' -f1 "$work/plain" | median), recorded $(cut -d' ' -f1 "$work/recorded" | median), ratio $(awk '{ print $3 / $1 }' "$work/pairs" | median)"
echo "wall s: plain $(cut -d' ' -f2 "$work/plain" | median), recorded $(cut -d' ' -f2 "$work/recorded" | median), ratio $(awk '{ print $4 / $2 }' "$work/pairs" | median)"
