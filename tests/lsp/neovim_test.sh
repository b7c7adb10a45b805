#!/bin/sh
# `slp lsp` with a real client (tests/lsp/neovim_client.lua): headless Neovim opens a copy of
# programs/typo.slp beside the lay-up cell's files and checks the diagnostic, the hover and the
# definition it gets. Skipped (status 77) only where nvim is missing; tools/bootstrap installs it.
# Usage: neovim_test.sh SLP SOURCE_DIR
set -eu
slp=$1
source_dir=$2
command -v nvim >/dev/null 2>&1 || { echo "neovim_test: nvim is not installed" >&2; exit 77; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp "$source_dir"/definitions/layup/layup.itask "$source_dir"/definitions/layup/layup.states \
   "$source_dir"/definitions/layup/layup.pos "$scratch"/
sed 's|\.\./definitions/layup/||' "$source_dir"/programs/typo.slp > "$scratch"/typo.slp
# The script's lines 3-6 become the program's first four: the USE lines and the MOVE.
sed -n '3,6p' "$scratch"/typo.slp > "$scratch"/program.slp
# No user configuration, plugins or shada; the state files in the scratch folder.
HOME=$scratch XDG_STATE_HOME=$scratch XDG_DATA_HOME=$scratch XDG_CONFIG_HOME=$scratch \
  SLP=$slp PROGRAM=$scratch/program.slp \
  nvim --headless --clean -n -c "luafile $source_dir/tests/lsp/neovim_client.lua"
