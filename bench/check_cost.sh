#!/usr/bin/env bash
# `slp check` of the 1 MB program, two builds side by side (docs/performance.md, "slp check of 1 MB:
# start-up, the cell checks and a smaller tree"): instructions (callgrind, which a loaded machine
# does not disturb) of `slp --version`, of the check of a one-line program and of the 1 MB
# program; then RUNS runs of each check alternating, the medians of CPU time (perf stat's
# task-clock: user and system, to the microsecond) and of peak memory (GNU time's maximum RSS).
#   bench/check_cost.sh SLP_BEFORE SLP_AFTER [RUNS]   (default 20; needs valgrind, perf, GNU time)
set -euo pipefail
cd "$(dirname "$0")/.."
before=$(realpath "$1")
after=$(realpath "$2")
runs=${3:-20}
build=build/bench

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSLP_BUILD_BENCH=ON -DSLP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j 2 --target generate_program >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/generate_program" slp 1000000 "$PWD/definitions" >"$work/program.slp"
printf 'LET x = 1\n' >"$work/small.slp"
wc -c "$work/program.slp"

instructions() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
    sed -n 's/.*refs: *//p' | tr -d ,
}
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

for slp in "$before" "$after"; do
  echo "$slp: instructions: --version $(instructions "$slp" --version)," \
    "check of one line $(instructions "$slp" check "$work/small.slp")," \
    "check of 1 MB $(instructions "$slp" check "$work/program.slp")"
done
for program in small program; do
  : >"$work/before.$program"
  : >"$work/after.$program"
  for _ in $(seq "$runs"); do
    for side in before after; do
      slp=$before
      [[ $side == after ]] && slp=$after
      perf stat -x, -e task-clock -o "$work/perf" "$slp" check "$work/$program.slp" >/dev/null 2>&1 || true
      /usr/bin/time -o "$work/time" -f '%M' "$slp" check "$work/$program.slp" >/dev/null 2>&1 || true
      echo "$(awk -F, '/task-clock/ {print $1}' "$work/perf") $(cat "$work/time")" >>"$work/$side.$program"
    done
  done
  for side in before after; do
    cpu=$(awk '{printf "%.2f\n", $1}' "$work/$side.$program" | median)
    peak=$(awk '{printf "%.1f\n", $2 / 1024}' "$work/$side.$program" | median)
    echo "$side, check of $program.slp, $runs runs: CPU median ${cpu} ms, peak memory median ${peak} MiB"
  done
done
