#!/bin/sh
# The report page in a real browser (issue 26): headless Chromium loads the page of
# `programs/layup.slp --cycles 30` and of a `--seeds` study (of programs/layup_fused.slp, whose fused
# pairs' shares it draws); each must log no console message, ask
# for nothing outside the file, draw its plots (a screenshot that differs from a blank page's in
# enough pixels) and hold the drawn elements in its DOM. The detector of console messages is checked
# on a page that logs one on purpose. Skipped (status 77) only where chromium is not installed or
# cannot start, unless SLP_REQUIRE_BROWSER=1 (CI's .ci/run): then that is a failure.
# Usage: browser_test.sh SLP SOURCE_DIR PNG_DIFF [SCREENSHOT_OUT]
#   SCREENSHOT_OUT: where to copy the screenshot of the lay-up page (tools/report_screenshot).
set -eu
slp=$1
source_dir=$2
png_diff=$3
screenshot_out=${4:-}
skip() {
  if [ "${SLP_REQUIRE_BROWSER:-0}" = 1 ]; then
    echo "browser_test: FAIL: $1 (SLP_REQUIRE_BROWSER=1: tools/bootstrap installs chromium)" >&2
    exit 1
  fi
  echo "browser_test: skipped: $1 (tools/bootstrap installs chromium)" >&2
  exit 77
}
fail() {
  echo "browser_test: FAIL: $1" >&2
  exit 1
}
browser=$(command -v chromium || true)
[ -n "$browser" ] || skip "chromium is not installed"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# One launch per page: the DOM after loading on standard output, a screenshot of the first
# 1200 x 1400 pixels, every console message in the log. No profile of the user's, nothing fetched.
load() {  # load PAGE.html NAME
  "$browser" --headless --disable-gpu --no-sandbox --no-first-run --disable-extensions \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$scratch/profile" --host-resolver-rules="MAP * ~NOTFOUND" \
    --enable-logging=stderr --v=0 --hide-scrollbars --window-size=1200,1400 \
    --screenshot="$scratch/$2.png" --dump-dom "file://$1" >"$scratch/$2.dom" 2>"$scratch/$2.log" || true
}
console_messages() { grep -c 'CONSOLE' "$scratch/$1.log" || true; }

# The blank page logs a message on purpose: the detector must see it (else a page's silence
# proves nothing), and its screenshot is what a page that draws nothing looks like.
printf '<!DOCTYPE html>\n<html><head><link rel="icon" href="data:,"></head><body><script>console.error("browser_test: on purpose")</script></body></html>\n' >"$scratch/blank.html"
load "$scratch/blank.html" blank
[ -s "$scratch/blank.png" ] || skip "chromium cannot run here: $(grep -v dbus "$scratch/blank.log" | tail -3)"
[ "$(console_messages blank)" -ge 1 ] || fail "the console message of the blank page was not seen in chromium's log"

cd "$source_dir"
"$slp" run programs/layup.slp --cycles 30 --report "$scratch/layup.html" --events "$scratch/layup.jsonl" \
  >"$scratch/layup.out" 2>&1 || fail "slp run --report failed: $(tail -3 "$scratch/layup.out")"
"$slp" run programs/layup_fused.slp --seeds 1-4 --jobs 2 --cycles 4 --report "$scratch/study.html" \
  >"$scratch/study.out" 2>&1 || fail "slp run --seeds --report failed: $(tail -3 "$scratch/study.out")"

for page in layup study; do
  html=$scratch/$page.html
  # Everything inline: no script, no file or address fetched (the one link is the empty icon).
  if grep -Eq '<script|<img|<iframe|src=|url\(|@import' "$html"; then fail "$page.html refers to something outside it"; fi
  [ "$(grep -c '<link' "$html")" -eq 1 ] && grep -q '<link rel="icon" href="data:,">' "$html" ||
    fail "$page.html links to something outside it"
  load "$html" "$page"
  [ -s "$scratch/$page.png" ] || fail "no screenshot of $page.html: $(tail -3 "$scratch/$page.log")"
  [ "$(console_messages "$page")" -eq 0 ] || fail "$page.html logged: $(grep CONSOLE "$scratch/$page.log")"
  # Drawn: at least 3 % of the pixels differ from the blank page's.
  set -- $("$png_diff" "$scratch/blank.png" "$scratch/$page.png")
  [ $(($1 * 100)) -ge $(($2 * 3)) ] || fail "$page.html's screenshot differs from a blank page in $1 of $2 pixels only"
  echo "browser_test: $page.html: $1 of $2 pixels drawn, no console message"
  dom=$scratch/$page.dom
  count() { grep -o "$1" "$dom" | wc -l; }
  [ "$(count '<svg class="plot"')" -ge 8 ] || fail "$page.html's DOM has $(count '<svg class="plot"') plots"
  [ "$(count 'class="band"')" -ge 4 ] || fail "$page.html's DOM has no bands"
  [ "$(count 'class="series"')" -ge 8 ] || fail "$page.html's DOM has too few series"
  grep -q 'weighting adaptive, feedback default' "$dom" || fail "$page.html's title lacks the weighting"
  grep -q '>program cycle<' "$dom" || fail "$page.html's plots lack the x axis label"
  grep -q '>x (mm)<' "$dom" || fail "$page.html's plots lack the y axis label with its unit"
done
dom=$scratch/layup.dom
grep -q 'programs/layup.slp: seed 1, weighting adaptive, feedback default, 30 cycles' "$dom" ||
  fail "the lay-up page's title is not the run's"
grep -q '>tolerance ±<' "$dom" || fail "the lay-up page has no tolerance band in its legend"
grep -q '(END, force): readings and moves per servo' "$dom" || fail "the lay-up page lacks the readings per servo"
grep -q 'seeds 1 to 4' "$scratch/study.dom" || fail "the study's title lacks its seeds"
grep -q '>min to max<' "$scratch/study.dom" || fail "the study's page shows no spread over the seeds"
# The fused pairs' shares: a plot per pair and component, its median line drawn.
[ "$(grep -o '<svg[^>]*aria-label="([A-Z]*, [a-z]*): share of the fused estimate in x over the seeds"' \
  "$scratch/study.dom" | wc -l)" -eq 2 ] || fail "the fused study's page does not draw the shares of (START, camera) and (START, edge)"
if [ -n "$screenshot_out" ]; then cp "$scratch/layup.png" "$screenshot_out"; fi
echo "browser_test: passed"
