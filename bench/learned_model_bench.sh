#!/usr/bin/env bash
# The learned model's cost (docs/model.md, "The learned-model file"): the lay-up for CYCLES program
# cycles with `--learned` (the model written, fsync'd and renamed after every cycle), with the
# state filter's channels in it (the default) and without (`--estimator published`), and without
# `--learned`; CPU seconds (user + system) and wall seconds of each, the model's size at the end.
#   bench/learned_model_bench.sh [CYCLES] [SLP]     (default 1100 cycles, build/release/slp)
set -euo pipefail
cd "$(dirname "$0")/.."
cycles=${1:-1100}
slp=$(realpath "${2:-build/release/slp}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd programs
measure() {
  local name=$1
  shift
  local start end
  start=$(date +%s.%N)
  /usr/bin/env time -f "%U %S" -o "$work/time" "$slp" run layup.slp --cycles "$cycles" "$@" >/dev/null
  end=$(date +%s.%N)
  read -r user system <"$work/time"
  printf '%-32s CPU %6.2f s  wall %6.2f s' "$name" "$(echo "$user + $system" | bc)" "$(echo "$end - $start" | bc)"
  [ -f "$work/$name.model" ] && printf '  model %d bytes' "$(stat -c %s "$work/$name.model")"
  echo
}
measure "no-model"
measure "channels" --learned "$work/channels.model"
measure "published" --learned "$work/published.model" --estimator published
