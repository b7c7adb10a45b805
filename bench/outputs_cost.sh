#!/usr/bin/env bash
# What writing the events, the report page and the record costs a run on the simulated cell
# (issue 26, docs/performance.md, *The events and the report page*). For `slp run
# programs/layup.slp --cycles CYCLES` and a `--seeds SEEDS` study of it (30 cycles, one job), each
# without outputs (plain) and with `--events`, `--report`, `--record` (not for a study: refused) and
# all of them:
#   - the instructions the whole process executes (valgrind's callgrind, one run each: the same
#     count every run, whatever the machine's load), and their ratio to the plain run's;
#   - the CPU (user + system) and wall seconds of RUNS runs of each, alternating with plain runs
#     (A B A B ...: a machine whose speed drifts moves both), by bash's `time` (the child's
#     getrusage, in milliseconds): the medians and the median of the pairs' ratios.
# The outputs go to OUT_DIR (default: a new folder under /tmp); OUT_DIR=/dev/shm/x leaves the
# disk out (no fsync or truncation waits). A benchmark, never a test: the machine is shared.
#   bench/outputs_cost.sh SLP SOURCE_DIR [CYCLES [RUNS [SEEDS]]]
set -eu
slp=$(realpath "$1") source=$(realpath "$2") cycles=${3:-30} runs=${4:-11} seeds=${5:-1-20}
work=$(mktemp -d)
out=${OUT_DIR:-$work/out}
mkdir -p "$out"
trap 'rm -rf "$work"' EXIT
cd "$source/programs"
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# The median of numbers, one a line, then their least and largest: `1.05 (0.91-1.40)`.
spread() {
  sort -g >"$work/sorted"
  printf '%.3f (%.3f-%.3f)' "$(median <"$work/sorted")" "$(head -1 "$work/sorted")" "$(tail -1 "$work/sorted")"
}
# instructions ARGS...: the instructions of one `slp run ARGS`, or "-" without valgrind.
instructions() {
  command -v valgrind >/dev/null || { echo -; return; }
  valgrind --tool=callgrind --callgrind-out-file="$work/cg" "$slp" run "$@" 2>&1 >/dev/null |
    sed -n 's/.*refs: *//p' | tr -d ,
}
# timed FILE ARGS...: appends "cpu wall" of one `slp run ARGS` to FILE.
timed() {
  file=$1
  shift
  local TIMEFORMAT='%3U %3S %3R'
  { time "$slp" run "$@" >/dev/null 2>&1; } 2>"$work/t"
  awk '{ printf "%.3f %.3f\n", $1 + $2, $3 }' "$work/t" >>"$file"
}
# measure NAME OUTPUTS -- ARGS...: one row, the outputs OUTPUTS (a word list) added to ARGS.
measure() {
  name=$1 outputs=$2
  shift 3
  plain_i=$(instructions "$@")
  with_i=$(instructions "$@" $outputs)
  : >"$work/a" && : >"$work/b"
  timed "$work/warm" "$@" $outputs
  for _ in $(seq 1 "$runs"); do
    timed "$work/a" "$@"
    timed "$work/b" "$@" $outputs
  done
  paste -d' ' "$work/a" "$work/b" >"$work/pairs"
  ratio_i=$(awk -v a="$plain_i" -v b="$with_i" 'BEGIN { if (a == "-") print "-"; else printf "%.3f", b / a }')
  printf '| %s | %s | %s | %s | %s / %s s, %s | %s / %s s, %s |\n' "$name" "$plain_i" "$with_i" "$ratio_i" \
    "$(cut -d' ' -f1 "$work/a" | median)" "$(cut -d' ' -f1 "$work/b" | median)" \
    "$(awk '{ print $3 / $1 }' "$work/pairs" | spread)" \
    "$(cut -d' ' -f2 "$work/a" | median)" "$(cut -d' ' -f2 "$work/b" | median)" \
    "$(awk '{ print $4 / $2 }' "$work/pairs" | spread)"
}
e="--events $out/e.jsonl" r="--report $out/r.html" c="--record $out/r.rec"
echo "slp run programs/layup.slp, outputs in $out; $runs runs each, alternating with plain runs"
echo "| outputs | instructions plain | with | ratio | CPU plain / with, ratio (least-largest) | wall plain / with, ratio (least-largest) |"
echo "| --- | --- | --- | --- | --- | --- |"
one=(layup.slp --cycles "$cycles")
measure "\`--cycles $cycles --events\`" "$e" -- "${one[@]}"
measure "\`--cycles $cycles --report\`" "$r" -- "${one[@]}"
measure "\`--cycles $cycles --record\`" "$c" -- "${one[@]}"
measure "\`--cycles $cycles\`, all three" "$e $r $c" -- "${one[@]}"
sizes() {
  printf '%s: events %s bytes (%s lines), page %s bytes\n' "$1" "$(wc -c <"$out/e.jsonl")" \
    "$(wc -l <"$out/e.jsonl")" "$(wc -c <"$out/r.html")"
}
sizes "--cycles $cycles"
echo "record $(wc -c <"$out/r.rec") bytes"
study=(layup.slp --seeds "$seeds" --cycles 30 --jobs 1)
measure "\`--seeds $seeds --events\`" "$e" -- "${study[@]}"
measure "\`--seeds $seeds --report\`" "$r" -- "${study[@]}"
measure "\`--seeds $seeds\`, both" "$e $r" -- "${study[@]}"
sizes "--seeds $seeds"
