#!/bin/sh
# `--trace-format wide` (docs/commands.md, *The trace*): every program of programs/ run with a long
# and a wide trace; the wide one read back: `time_s` first and strictly increasing, every other
# column `STATE/sensor/quantity`, numbers or empty; and each pair's cycles, in order, the long
# trace's rows value for value.
#   wide_trace_test.sh SLP SOURCE_DIR
set -u
slp=$(realpath "$1") source=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
programs=0
for program in "$source"/programs/*.slp; do
  name=$(basename "$program")
  cd "$source/programs" || fail "no programs/"
  "$slp" check "$name" >/dev/null 2>&1 || continue
  "$slp" run "$name" --cycles 3 --trace "$work/long.csv" >/dev/null 2>&1
  long_status=$?
  "$slp" run "$name" --cycles 3 --trace "$work/wide.csv" --trace-format wide >"$work/out" 2>&1
  [ $? -eq $long_status ] || fail "$name: status differs: $(cat "$work/out")"
  # The long trace: one line a row, `pair <tab> n <tab> values` (n: the pair's row count so far).
  awk -F, 'NR > 1 { key = $3 "/" $4; n[key]++; v = $5; for (i = 6; i <= NF; i++) v = v "," $i;
                    print key "\t" n[key] "\t" v }' "$work/long.csv" | sort >"$work/long.rows"
  # The wide trace, read as a plotting tool does: the header's columns, then per row and pair block.
  awk -F, -v name="$name" '
    NR == 1 {
      if ($1 != "time_s") { print "the first column is " $1; exit 1 }
      for (i = 2; i <= NF; i++) header[i] = $i
      if ($2 != "cycle") { print "the second column is " $2; exit 1 }
      columns = NF; quantities = 0
      for (i = 3; i <= NF; i++) {
        split($i, part, "/")
        if (part[3] == "") { print "column " i " is " $i ", not STATE/sensor/quantity"; exit 1 }
        if (i == 3) first = part[1] "/" part[2]
        if (part[1] "/" part[2] == first) quantities++
      }
      next
    }
    {
      if (NF != columns) { print "row " NR " has " NF " cells, the header " columns; exit 1 }
      if (NR > 2 && !($1 + 0 > last + 0)) { print "time_s " $1 " after " last ": not increasing"; exit 1 }
      last = $1
      for (i = 1; i <= NF; i++) if ($i != "" && $i !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) { print "row " NR ": " $i " is no number"; exit 1 }
      for (b = 3; b <= NF; b += quantities) {
        if ($b == "") continue
        split(header[b], part, "/")
        key = part[1] "/" part[2]; n[key]++
        v = $b; for (i = b + 1; i < b + quantities; i++) v = v "," $i
        print key "\t" n[key] "\t" v > "/dev/stderr"
        rows++
      }
    }
    END { if (rows == 0 && NR > 1) { print "no values"; exit 1 } }' "$work/wide.csv" 2>"$work/wide.unsorted" >"$work/problem" ||
    fail "$name: the wide trace: $(cat "$work/problem")"
  sort "$work/wide.unsorted" >"$work/wide.rows"
  cmp -s "$work/long.rows" "$work/wide.rows" || { diff "$work/long.rows" "$work/wide.rows" | head -5; fail "$name: the wide trace is not the long one"; }
  total=$((${total:-0} + $(wc -l <"$work/long.rows")))
  programs=$((programs + 1))
  echo "ok: $name ($(wc -l <"$work/long.rows") pair cycles)"
done
[ $programs -ge 8 ] || fail "only $programs programs"
[ "$total" -ge 100 ] || fail "only $total pair cycles"
# The usage: only with --trace, and not with --seeds.
"$slp" run "$source/programs/layup.slp" --trace-format wide >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^slp run: error: --trace-format applies to --trace only' "$work/out" || fail "without --trace: $(cat "$work/out")"
"$slp" run "$source/programs/layup.slp" --seeds 1-2 --trace "$work/s.csv" --trace-format wide >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^slp run: error: --trace-format wide cannot be combined with --seeds' "$work/out" || fail "with --seeds: $(cat "$work/out")"
"$slp" run "$source/programs/layup.slp" --trace /dev/full --trace-format wide >"$work/out" 2>&1
[ $? -eq 2 ] && grep -q '^/dev/full: error: --trace: cannot write: No space left on device' "$work/out" || fail "/dev/full: $(cat "$work/out")"
echo "ok: $programs programs"
