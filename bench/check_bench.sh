#!/usr/bin/env bash
# The `slp check` benchmark (issue: front end speed): a generated 1 MB program with every
# statement kind and nested blocks, checked by `slp check` (parse, AST, name checks; Release),
# against `luac5.4 -p` on a 1 MB Lua file of the same shape, in the same run.
#   bench/check_bench.sh [BYTES]        (default 1000000; installs lua5.4 and hyperfine if missing)
set -euo pipefail
cd "$(dirname "$0")/.."
bytes=${1:-1000000}
build=build/bench

tools/bootstrap
for p in lua5.4 hyperfine time; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' ||
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "$p" >/dev/null
done
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSLP_BUILD_BENCH=ON -DSLP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target slp generate_program >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/generate_program" slp "$bytes" "$PWD/definitions" > "$work/program.slp"
"$build/bench/generate_program" lua "$bytes" > "$work/program.lua"
wc -c "$work/program.slp" "$work/program.lua"
"$build/slp" check "$work/program.slp"   # must be clean
luac5.4 -p "$work/program.lua"

hyperfine -N --warmup 3 --runs 20 "$build/slp check $work/program.slp" "luac5.4 -p $work/program.lua"
for cmd in "$build/slp check $work/program.slp" "luac5.4 -p $work/program.lua"; do
  /usr/bin/time -f "peak memory %M KiB: $cmd" $cmd
done
