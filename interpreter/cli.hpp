#pragma once
// The `slp` command line: subcommands and options of spec/cli.md, parsed with CLI11.

namespace slp {

// Runs the command and returns the process exit status (0 ok, 1 errors reported, 2 bad usage).
int run_cli(int argc, char** argv);

}  // namespace slp
