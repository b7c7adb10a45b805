#!/bin/sh
# `slp define` with its answers piped in, one per line: defines the lay-up cell from nothing (two
# actuators, two sensors, the installed task, the states of programs/layup.slp and their taught
# positions) in a scratch folder,
# checks that every file written is byte for byte the one in tests/define/expected, that
# `slp check` of the program against them is clean, and that the transcript is the one
# docs/definitions.md shows. Then a few hostile inputs: the answers ending mid-dialogue, a huge
# answer, /dev/null, each writing nothing.
#
# Usage: pipe_test.sh SLP_EXECUTABLE SOURCE_DIR [--print]   (--print: show the transcript only)

set -u
slp=$1
source_dir=$2
scratch=$(mktemp -d "${TMPDIR:-/tmp}/slp-define-pipe-XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cd "$scratch" || exit 1
cp "$source_dir/programs/layup.slp" layup.slp

fail() {
  echo "FAILED: $1"
  exit 1
}

# Runs `slp define ARGS` with the answers $1 (printf format), adding to the transcript.
define() {
  answers=$1
  shift
  echo "\$ slp define $*" >> transcript
  # shellcheck disable=SC2059
  printf "$answers" | "$slp" define "$@" >> transcript 2>&1 || fail "slp define $* failed: $(cat transcript)"
}

define 'puma\n80\n.2\n.01\n.1\n.005\n' actuator
define 'table\n82\n0\n.1\n0\n.01\n' actuator
define 'camera\n83\n10\n2\nbtow\nwtob\nt\n1 0 0\nt\n-1 0 0\n0.1 0 0 0 0 0\ny\nerror / 10\n\n1 to 255\n\n\n\n1 to 255\n\n\n' sensor
define 'force\n83\n20\n\nangle\nr\n1 0 0\n0 0 0 1 0 0\ny\nerror * 0.5\n\n0 to 60\n\n\n' sensor
define 'camera.sen\n\nforce.sen\n\n\npuma.act\ntable.act\n\nt\n0 0 0\n0 180 180\n\nm\n-1 0 0 0\n0 0 -1 0\n0 -1 0 -15\n\n\n\n\n' task
define '0 0 20 0 0 0\n1 1 1 1 0 0\n0.1 1 1 1 1 1\n450 0 150 0 0 0\n-5 0 10 0 0 0\n1 1 1 1 0 0\n0.1 1 1 1 1 1\n950 0 150 0 0 0\n0 0 50 0 0 0\n0 0 0 0 0 0\n1 1 1 1 1 1\n500 -300 100 0 0 0\n\n0 0 0 0 0 0\n1 1 1 1 1 1\n\n' \
  states layup.slp --task itask --states layup.states --positions layup.pos
# `safe` was left without a position: `slp define positions` asks for it.
define '400 0 400 0 0 0\n' positions layup.slp --task itask --states layup.states --positions layup.pos
if [ "${3:-}" = "--print" ]; then
  cat transcript
  exit 0
fi

for file in puma.act table.act camera.sen force.sen itask layup.states layup.pos; do
  cmp -s "$file" "$source_dir/tests/define/expected/$file" || fail "$file differs from tests/define/expected/$file:
$(diff "$file" "$source_dir/tests/define/expected/$file")"
done
"$slp" check --task itask --states layup.states --positions layup.pos layup.slp > check.out 2>&1 ||
  fail "slp check of layup.slp failed: $(cat check.out)"
[ -s check.out ] && fail "slp check of layup.slp said something: $(cat check.out)"

# The installed task holds the values of the shipped layup.itask: `slp config` prints both alike.
"$slp" config --task itask | sed 1d > config.defined || fail "slp config --task itask failed"
"$slp" config --task "$source_dir/definitions/layup/layup.itask" | sed 1d > config.shipped
cmp -s config.defined config.shipped || fail "itask is not layup.itask value for value:
$(diff config.defined config.shipped)"

# The positions are the shipped ones, value for value: a run of the program prints the same (the
# states spelled as the program spells them, `start` for the shipped `START`).
"$slp" run layup.slp --task itask --states layup.states --positions layup.pos --cycles 2 2>&1 |
  tr '[:upper:]' '[:lower:]' > run.defined
(cd "$source_dir/programs" && "$slp" run layup.slp --cycles 2) 2>&1 | tr '[:upper:]' '[:lower:]' > run.shipped
[ -s run.defined ] || fail "slp run of layup.slp against the defined cell printed nothing"
cmp -s run.defined run.shipped || fail "the defined cell runs layup.slp differently:
$(diff run.defined run.shipped)"

# The transcript in docs/definitions.md, between its markers, is this one.
sed -n '/^<!-- transcript begins -->$/,/^<!-- transcript ends -->$/p' "$source_dir/docs/definitions.md" |
  sed '1,2d;$d' | sed '$d' > documented
cmp -s transcript documented || fail "the transcript in docs/definitions.md is not the one slp prints:
$(diff documented transcript)"

# Hostile: the answers end mid-dialogue, a huge answer, no answers at all; nothing is written.
mkdir hostile && cd hostile || exit 1
printf 'arm\n80\n.2\n' | "$slp" define actuator > out 2> err && fail "an unfinished dialogue succeeded"
grep -q '^<stdin>:4: error: the answers end before the definition is complete' err || fail "unfinished: $(cat err)"
head -c 100000 /dev/zero | tr '\0' 'a' | "$slp" define actuator > out 2> err && fail "a huge answer succeeded"
grep -q '^<stdin>:1:1: error: the answer is longer than the limit of 4096 bytes' err || fail "huge: $(cat err)"
"$slp" define sensor < /dev/null > out 2> err && fail "no answers succeeded"
grep -q '^<stdin>:1: error: the answers end before' err || fail "/dev/null: $(cat err)"
printf 'arm\n80\n.2\n.01\n.1\n' > answers
"$slp" define actuator --answers answers > out 2> err && fail "an unfinished answers file succeeded"
grep -q '^answers:6: error: the answers end before' err || fail "--answers: $(cat err)"
[ -z "$(ls | grep -v '^out$\|^err$\|^answers$')" ] || fail "files were written: $(ls)"
echo "passed"
