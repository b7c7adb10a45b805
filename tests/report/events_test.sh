#!/bin/sh
# Every program of programs/ (and the TRY, RETRY and RAISE scripts) run with --events as its
# `# args:` line says, each record checked against what the run wrote besides (tests/report/
# events_check.pl: the summary's counts, the trace, the --verbose output commands, the program's
# lines) and against the counts the program's own behaviour gives (issue 26).
# Usage: events_test.sh SLP SOURCE_DIR
set -eu
slp=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
source_dir=$(cd "$2" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=0
check() {  # check PROGRAM [KIND=N ...]
  program=$source_dir/$1
  shift
  args=$(sed -n 's/^# args: run {file}//p' "$program" | head -1)
  status=0
  # shellcheck disable=SC2086
  (cd "$(dirname "$program")" && "$slp" run "$program" $args --events "$scratch/e.jsonl" --trace "$scratch/t.csv" \
    --summary json --verbose >"$scratch/summary.json" 2>"$scratch/verbose.txt") || status=$?
  perl "$source_dir/tests/report/events_check.pl" "$program" "$scratch/e.jsonl" "$scratch/t.csv" \
    "$scratch/summary.json" "$scratch/verbose.txt" "$status" "$@" || failed=1
}
for program in "$source_dir"/programs/*.slp; do
  grep -q '^# args: run' "$program" || continue
  case $(basename "$program") in
    pick_with_switch.slp) check programs/pick_with_switch.slp io_set=6 guard_stop=2 fault=1 handler=1 io_wait=5 ;;
    peg_search.slp) check programs/peg_search.slp search=1 fault=1 handler=1 ;;
    layup.slp) check programs/layup.slp feed_forward=6 servo_begin=12 servo_end=39 ;;
    pegs.slp) check programs/pegs.slp ;;
    *) check "programs/$(basename "$program")" ;;
  esac
done
check tests/scripts/run/try_retry.slp
check tests/scripts/run/raise.slp
check tests/scripts/run/search_not_found.slp
check tests/scripts/run/wait_time.slp
exit $failed
