#!/usr/bin/env bash
# The language server's benchmark (docs/performance.md, "Diagnostics after a change"): a generated
# program of about 10,000 lines (bench/generate_program.cpp, the `slp check` benchmark's mix),
# opened in `slp lsp`'s server and changed 50 times (bench/lsp_bench.cpp); the time from each
# change to its diagnostics. Release, in build/bench.
#   bench/lsp_bench.sh [BYTES] [CHANGES]   (default 430000 bytes, about 10,000 lines; 50 changes)
set -euo pipefail
cd "$(dirname "$0")/.."
bytes=${1:-430000}
changes=${2:-50}
build=build/bench

tools/bootstrap
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSLP_BUILD_BENCH=ON -DSLP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target generate_program lsp_bench >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/generate_program" slp "$bytes" "$PWD/definitions" > "$work/program.slp"
"$build/bench/lsp_bench" "$work/program.slp" "$changes"
