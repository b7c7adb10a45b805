#!/bin/sh
# The session docs/repl.md shows (between its `repl transcript` markers) is what `slp repl` prints
# on a real terminal: the lines after `slp> ` and `...> ` are typed into a session in a private
# tmux server, started as the transcript's `$ slp repl` line says (from the repository's root),
# and the screen, banner and prompts included, must be the transcript line for line (issue 24: the
# numbers had drifted). The same input piped in must print the transcript's output lines (those
# that are neither the banner nor typed).
#
# Usage: transcript_test.sh SLP_EXECUTABLE SOURCE_DIR [--print]   (--print: show the screen only)
# Exit status: 0 passed, 1 failed, 77 skipped (no tmux: CTest SKIP_RETURN_CODE).

set -u
slp=$1
source_dir=$2

session=transcript what="slp repl"
. "$(dirname "$0")/../tmux_support.sh"

# Waits until the screen shows $1 prompts (`slp> ` or `...> `), the last one waiting for a line.
wait_for_prompts() {
  tries=0
  while [ "$tries" -lt 300 ]; do
    [ "$(screen | grep -c '^slp>\|^\.\.\.>')" -ge "$1" ] && return 0
    tries=$((tries + 1))
    sleep 0.1
  done
  fail "the screen never showed $1 prompts"
}

sed -n '/^<!-- repl transcript begins -->$/,/^<!-- repl transcript ends -->$/p' "$source_dir/docs/repl.md" |
  sed '1,2d;$d' | sed '$d' > "$scratch/documented"
[ -s "$scratch/documented" ] || fail "docs/repl.md has no transcript between its markers"

# The command: the `$ slp repl` line and the lines it continues onto (ending in a backslash).
awk 'NR == 1 { sub(/^\$ slp /, "") } { line = $0; more = sub(/\\$/, "", line); printf "%s ", line } !more { exit }' \
  "$scratch/documented" > "$scratch/arguments"
command_lines=$(awk '{ n++ } !/\\$/ { print n; exit }' "$scratch/documented")
sed "1,${command_lines}d" "$scratch/documented" > "$scratch/expected"
sed -n 's/^slp> //p; s/^\.\.\.> //p' "$scratch/expected" > "$scratch/input"
[ -s "$scratch/input" ] || fail "the transcript types nothing"

arguments=$(cat "$scratch/arguments")
new_session 120 60 \
  "cd '$source_dir' && env HOME='$scratch' SLP_HISTORY= LC_ALL=C.UTF-8 TERM=screen '$slp' $arguments; \
   echo \$? > '$scratch/status'; sleep 600"
wait_for "slp>"
prompts=1
while IFS= read -r line; do
  tmux_ send-keys -t "$session" -l "$line"
  tmux_ send-keys -t "$session" Enter
  prompts=$((prompts + 1))
  case "$line" in
    :quit) ;;
    *) wait_for_prompts "$prompts" ;;
  esac
done < "$scratch/input"
wait_for_exit
[ "$(cat "$scratch/status")" = 0 ] || fail "the session ended with status $(cat "$scratch/status")"
screen | sed 's/[[:space:]]*$//' | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}' > "$scratch/screen"
if [ "${3:-}" = "--print" ]; then
  cat "$scratch/screen"
  exit 0
fi
cmp -s "$scratch/screen" "$scratch/expected" || fail "docs/repl.md's transcript is not what a terminal shows:
$(diff "$scratch/expected" "$scratch/screen")"

# From a pipe: no banner, no prompts, no echo; the same output.
grep -v '^slp> \|^\.\.\.> \|^SLP .* :help lists the commands' "$scratch/expected" > "$scratch/expected.piped"
(cd "$source_dir" && eval "'$slp' $arguments" < "$scratch/input" > "$scratch/piped" 2>&1) ||
  fail "the piped session failed: $(cat "$scratch/piped")"
cmp -s "$scratch/piped" "$scratch/expected.piped" || fail "docs/repl.md's transcript is not what a pipe prints:
$(diff "$scratch/expected.piped" "$scratch/piped")"
echo "passed"
