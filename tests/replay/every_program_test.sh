#!/bin/sh
# Record and replay (docs/commands.md, *Record and replay*): every program of programs/ and
# programs/studies/ run with --record for a few cycles and seeds, then replayed from its record
# with --replay: the output, the report, the summary and the trace must be byte-identical, and the
# record written again by the replay (--record) the same record, byte for byte.
#   every_program_test.sh SLP SOURCE_DIR
set -u
slp=$(realpath "$1") source=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

programs=0
for program in "$source"/programs/*.slp "$source"/programs/studies/*.slp; do
  folder=$(dirname "$program") name=$(basename "$program")
  cd "$folder" || fail "no folder $folder"
  # A program with mistakes (programs/typo.slp, the README's checker example) does not run.
  "$slp" check "$name" >/dev/null 2>&1 || { echo "skipped (check fails, as meant): $name"; continue; }
  for seed in 1 2; do
    "$slp" run "$name" --cycles 3 --seed "$seed" --trace "$work/run.csv" --record "$work/run.rec" \
      >"$work/run.out" 2>&1
    run_status=$?
    # The replay takes the record's seed: none is given.
    "$slp" run "$name" --cycles 3 --trace "$work/replay.csv" --replay "$work/run.rec" \
      --record "$work/replay.rec" >"$work/replay.out" 2>&1
    replay_status=$?
    [ $run_status -eq $replay_status ] || fail "$name, seed $seed: status $run_status run, $replay_status replayed: $(cat "$work/replay.out")"
    cmp -s "$work/run.out" "$work/replay.out" || { diff "$work/run.out" "$work/replay.out"; fail "$name, seed $seed: output differs"; }
    cmp -s "$work/run.csv" "$work/replay.csv" || fail "$name, seed $seed: trace differs"
    cmp -s "$work/run.rec" "$work/replay.rec" || fail "$name, seed $seed: the replay's record differs"
    # The summary too (its wall time aside).
    "$slp" run "$name" --cycles 3 --seed "$seed" --summary json --record "$work/json.rec" 2>/dev/null |
      sed 's/"wall_time_s": [^,}]*//' >"$work/run.json"
    "$slp" run "$name" --cycles 3 --summary json --replay "$work/json.rec" 2>/dev/null |
      sed 's/"wall_time_s": [^,}]*//' >"$work/replay.json"
    grep -q '"pairs"' "$work/run.json" || fail "$name, seed $seed: no summary"
    cmp -s "$work/run.json" "$work/replay.json" || { diff "$work/run.json" "$work/replay.json"; fail "$name, seed $seed: summary differs"; }
  done
  programs=$((programs + 1))
  echo "ok: $name"
done
[ $programs -ge 10 ] || fail "only $programs programs ran"
echo "ok: $programs programs"
