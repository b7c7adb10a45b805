#!/bin/sh
# `--mcap FILE` (docs/commands.md, *Files other tools open*): every program of programs/ run with a
# trace and an MCAP file; the file read back by a reader of the test's own (mcap_dump, which checks
# its structure and CRCs): a topic per pair, one message per trace row in the same order, with the
# row's cycle and every quantity equal as numbers (empty where the trace's is), and log times that
# never go back; and the topic `/events`, a message per line of --events with its seed, kind and
# cycle.
#   mcap_test.sh SLP SOURCE_DIR MCAP_DUMP
set -u
slp=$(realpath "$1") source=$(realpath "$2") dump=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
programs=0 total=0
cd "$source/programs" || fail "no programs/"
for program in *.slp; do
  "$slp" check "$program" >/dev/null 2>&1 || continue
  "$slp" run "$program" --cycles 3 --trace "$work/trace.csv" --mcap "$work/run.mcap" \
    --events "$work/events.jsonl" >"$work/out" 2>&1
  "$dump" "$work/run.mcap" >"$work/all" 2>"$work/problem" || fail "$program: $(cat "$work/problem")"
  cut -d, -f2 "$work/all" | sort -n -c 2>/dev/null || fail "$program: a log time goes back"
  grep '^/events,' "$work/all" | cut -d, -f3-5 >"$work/events"
  sed 's/^{"seed":\([0-9]*\),"kind":\("[a-z_]*"\),"cycle":\([0-9]*\),.*/\1,\2,\3/' "$work/events.jsonl" |
    cmp -s - "$work/events" || fail "$program: the topic /events differs from --events"
  [ -s "$work/events" ] || fail "$program: no events"
  grep '^/pair/' "$work/all" >"$work/messages"
  [ "$(wc -l <"$work/messages")" -eq $(($(wc -l <"$work/trace.csv") - 1)) ] ||
    fail "$program: $(wc -l <"$work/messages") messages, $(($(wc -l <"$work/trace.csv") - 1)) trace rows"
  tail -n +2 "$work/trace.csv" | paste -d, - "$work/messages" | awk -F, -v program="$program" '
    {
      # The trace: seed, cycle, state, sensor, then its quantities; the message: topic, log time,
      # cycle, time_s, then the same quantities.
      if (NF % 2 != 0) { print "row " NR ": " NF " fields"; exit 1 }
      t = NF / 2
      topic = $(t + 1); want = "/pair/" $3 "/" $4
      if (topic != want) { print "row " NR ": topic " topic ", the trace " want; exit 1 }
      if ($(t + 3) != $2) { print "row " NR ": cycle " $(t + 3) ", the trace " $2; exit 1 }
      if ($(t + 2) + 0 < last + 0) { print "row " NR ": log time goes back"; exit 1 }
      last = $(t + 2)
      for (i = 5; i <= t; i++) {
        m = $(i + t)
        if (($i == "") != (m == "") || ($i != "" && $i + 0 != m + 0)) { print "row " NR ", field " i ": " $i " against " m; exit 1 }
      }
    }' >"$work/problem" || fail "$program: $(cat "$work/problem")"
  total=$((total + $(wc -l <"$work/messages")))
  programs=$((programs + 1))
  echo "ok: $program ($(wc -l <"$work/messages") messages on $(cut -d, -f1 "$work/messages" | sort -u | wc -l) topics, $(wc -l <"$work/events") events)"
done
[ $programs -ge 8 ] && [ $total -ge 100 ] || fail "only $programs programs, $total messages"
# A run with no servo is a valid, empty file; the outputs' rules hold.
printf 'PRINT "nothing"\n' >"$work/empty.slp"
"$slp" run "$work/empty.slp" --mcap "$work/empty.mcap" >/dev/null 2>&1 || fail "an empty run"
"$dump" "$work/empty.mcap" >"$work/messages" 2>"$work/problem" || fail "the empty file: $(cat "$work/problem")"
[ -s "$work/messages" ] && fail "messages in the empty file"
"$slp" run layup.slp --mcap /dev/full >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^/dev/full: error: --mcap: cannot write: No space left on device' "$work/out" || fail "/dev/full: $(cat "$work/out")"
"$slp" run layup.slp --mcap layup.slp >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^layup.slp: error: --mcap is the program' "$work/out" || fail "the program: $(cat "$work/out")"
"$slp" run layup.slp --seeds 1-2 --mcap "$work/s.mcap" >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^slp run: error: --mcap cannot be combined with --seeds' "$work/out" || fail "--seeds: $(cat "$work/out")"
echo "ok: $programs programs, $total messages"
