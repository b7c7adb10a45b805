#pragma once
// `slp config` (cli.md): the system configuration in a stable layout meant for people.

#include <iosfwd>

#include "language/definition_files.hpp"

namespace slp {

// Returns the exit status: 0, 1 when a definition file has errors, 2 when one cannot be read or
// none is given.
int run_config(const DefinitionPaths& paths, std::ostream& out, std::ostream& err);

}  // namespace slp
