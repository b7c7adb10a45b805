#!/usr/bin/env bash
# What writing the events and the report page costs a run on the simulated cell (issue 26, docs/
# performance.md): `slp run programs/layup.slp --cycles CYCLES` without outputs (A) and with
# `--events FILE.jsonl --report FILE.html` (B), then a `--seeds` study the same way, alternating
# A B A B, RUNS times each; prints the median wall and CPU (user + system) seconds of each and the
# median of the pairs' ratios B / A. A benchmark, never a test: the machine is shared and noisy.
#   bench/outputs_cost.sh SLP SOURCE_DIR [CYCLES [RUNS [SEEDS]]]
# Times are bash's (getrusage of the child: milliseconds).
set -eu
slp=$1 source=$2 cycles=${3:-300} runs=${4:-11} seeds=${5:-1-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# One timed run: "wall cpu" in seconds (bash's time: real, user + sys).
timed() {
  local TIMEFORMAT='%3R %3U %3S'
  { time "$@" >/dev/null 2>&1; } 2>"$work/time"
  awk '{ printf "%s %.3f\n", $1, $2 + $3 }' "$work/time"
}
compare() {  # compare NAME ARGS...: A is `slp run ARGS`, B adds the outputs
  name=$1
  shift
  : >"$work/a" && : >"$work/b" && : >"$work/ratio"
  timed "$slp" run "$@" >/dev/null  # warm-up
  for i in $(seq 1 "$runs"); do
    a=$(timed "$slp" run "$@")
    b=$(timed "$slp" run "$@" --events "$work/e.jsonl" --report "$work/r.html")
    echo "$a" >>"$work/a"
    echo "$b" >>"$work/b"
    echo "$a $b" | awk '{ printf "%.4f %.4f\n", $3 / $1, $4 / $2 }' >>"$work/ratio"
  done
  printf '%s: without %s s wall, %s s CPU; with --events and --report %s s wall, %s s CPU; ratio %s wall, %s CPU (medians of %s)\n' \
    "$name" "$(cut -d' ' -f1 "$work/a" | median)" "$(cut -d' ' -f2 "$work/a" | median)" \
    "$(cut -d' ' -f1 "$work/b" | median)" "$(cut -d' ' -f2 "$work/b" | median)" \
    "$(cut -d' ' -f1 "$work/ratio" | median)" "$(cut -d' ' -f2 "$work/ratio" | median)" "$runs"
  printf '  events %s lines, %s bytes; page %s bytes\n' "$(wc -l <"$work/e.jsonl")" "$(wc -c <"$work/e.jsonl")" \
    "$(wc -c <"$work/r.html")"
}
cd "$source"
compare "layup.slp --cycles $cycles" programs/layup.slp --cycles "$cycles"
compare "layup.slp --seeds $seeds --cycles 30 --jobs 1" programs/layup.slp --seeds "$seeds" --cycles 30 --jobs 1
compare "pick_with_switch.slp --cycles 100" programs/pick_with_switch.slp --cycles 100
