#!/bin/sh
# Every program of programs/ and programs/studies/ across processes (docs/devices.md): for each,
# an `slp slave` serving the program's own cell (its USE lines) on loopback and a domain of its
# own, and the program run in process and with `--devices dds` for a few cycles and seeds: the
# output, the report and the trace must be byte-identical.
#   every_program_test.sh SLP SOURCE_DIR DOMAIN
set -u
slp=$(realpath "$1") source=$(realpath "$2") domain=$3
work=$(mktemp -d)
slave_pid=
cleanup() {
  [ -n "$slave_pid" ] && kill "$slave_pid" 2>/dev/null && wait "$slave_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# The file a program's `USE KIND "path"` line names, from the program's folder.
used() { sed -n "s/^USE $2 \"\(.*\)\".*/\1/p" "$1" | head -n 1; }

programs=0
for program in "$source"/programs/*.slp "$source"/programs/studies/*.slp; do
  folder=$(dirname "$program") name=$(basename "$program")
  task=$(used "$program" TASK) states=$(used "$program" STATES) positions=$(used "$program" POSITIONS)
  [ -n "$task" ] && [ -n "$states" ] && [ -n "$positions" ] || fail "$name names no cell"
  cd "$folder" || fail "no folder $folder"
  # A program with mistakes (programs/typo.slp, the README's checker example) does not run.
  "$slp" check "$name" >/dev/null 2>&1 || { echo "skipped (check fails, as meant): $name"; continue; }
  "$slp" slave --task "$task" --states "$states" --positions "$positions" --domain "$domain" \
    2>"$work/slave.err" &
  slave_pid=$!
  for seed in 1 2; do
    "$slp" run "$name" --cycles 3 --seed "$seed" --trace "$work/in.csv" >"$work/in.out" 2>&1
    in_status=$?
    "$slp" run "$name" --cycles 3 --seed "$seed" --trace "$work/bus.csv" --devices dds --domain "$domain" \
      >"$work/bus.out" 2>&1
    bus_status=$?
    [ $in_status -eq $bus_status ] || fail "$name, seed $seed: status $in_status in process, $bus_status across: $(cat "$work/bus.out"); the slave said: $(cat "$work/slave.err")"
    cmp -s "$work/in.out" "$work/bus.out" || { diff "$work/in.out" "$work/bus.out"; fail "$name, seed $seed: output differs"; }
    cmp -s "$work/in.csv" "$work/bus.csv" || fail "$name, seed $seed: trace differs"
  done
  kill "$slave_pid" 2>/dev/null
  wait "$slave_pid" 2>/dev/null
  slave_pid=
  programs=$((programs + 1))
  echo "ok: $name"
done
[ $programs -ge 10 ] || fail "only $programs programs ran"
echo "ok: $programs programs"
