#!/bin/sh
# docs/language.md's examples for the peg-transfer cell (each ```slp block whose first line is
# `# pegs cell`) are checked clean with that cell's definitions, as the page says they were.
# Usage: docs_examples.sh SLP SOURCE_DIR
slp=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk -v dir="$work" '
  /^```slp$/ { inside = 1; n += 1; file = sprintf("%s/example%02d.slp", dir, n); first = 1; next }
  /^```$/ && inside { inside = 0; close(file); next }
  inside { if (first && $0 != "# pegs cell") { inside = 0; next } first = 0; print > file }
' "$source/docs/language.md"
count=0
for example in "$work"/example*.slp; do
  [ -e "$example" ] || continue
  count=$((count + 1))
  if ! "$slp" check --task "$source/definitions/pegs/pegs.itask" --states "$source/definitions/pegs/pegs.states" \
      --positions "$source/definitions/pegs/pegs.pos" "$example"; then
    echo "docs/language.md: a pegs-cell example does not check clean:" >&2
    cat "$example" >&2
    exit 1
  fi
done
if [ "$count" -lt 5 ]; then
  echo "docs/language.md: expected at least 5 pegs-cell examples, found $count" >&2
  exit 1
fi
echo "$count pegs-cell examples check clean"
