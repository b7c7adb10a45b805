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

# Compound sensors (docs/definitions.md, *Compound sensors*): each ```slp block of language.md,
# definitions.md and model.md whose first line is `# layup compound cell` checks clean with
# definitions/layup/layup_compound.itask, and each line of definitions.md's ```itask blocks is a line
# of that file.
layup="$source/definitions/layup"
compound=0
for page in language definitions model; do
  rm -f "$work"/compound*.slp
  awk -v dir="$work" '
    /^```slp$/ { inside = 1; n += 1; file = sprintf("%s/compound%02d.slp", dir, n); first = 1; next }
    /^```$/ && inside { inside = 0; close(file); next }
    inside { if (first && $0 != "# layup compound cell") { inside = 0; next } first = 0; print > file }
  ' "$source/docs/$page.md"
  for example in "$work"/compound*.slp; do
    [ -e "$example" ] || continue
    compound=$((compound + 1))
    if ! "$slp" check --task "$layup/layup_compound.itask" --states "$layup/layup.states" \
        --positions "$layup/layup.pos" "$example"; then
      echo "docs/$page.md: a compound-sensor example does not check clean:" >&2
      cat "$example" >&2
      exit 1
    fi
  done
done
if [ "$compound" -lt 3 ]; then
  echo "docs: expected a compound-sensor example in each of language.md, definitions.md, model.md, found $compound" >&2
  exit 1
fi
awk '/^```itask$/ { inside = 1; next } /^```$/ && inside { inside = 0; next } inside { print }' \
  "$source/docs/definitions.md" > "$work/itask_lines"
if [ ! -s "$work/itask_lines" ]; then
  echo "docs/definitions.md: no itask example" >&2
  exit 1
fi
while IFS= read -r line; do
  if ! grep -qxF -- "$line" "$layup/layup_compound.itask"; then
    echo "docs/definitions.md: the itask line \`$line\` is not in definitions/layup/layup_compound.itask" >&2
    exit 1
  fi
done < "$work/itask_lines"
echo "$compound compound-sensor examples check clean"
