#pragma once
// What the language's tests share: a program file run with --verbose (every command and request
// the engine sends is printed in `out`) and no report.

#include <sstream>
#include <string>

#include "language/session.hpp"

namespace slp::test {

struct VerboseRun {
  int status = 0;
  std::string out, err;
};

inline VerboseRun run_verbose(const std::string& file) {
  RunOptions options;
  options.verbose = true;
  options.report = false;
  std::ostringstream out, err;
  std::istringstream in;
  Session session(options, out, err, in);
  VerboseRun run;
  run.status = session.run_file(file);
  run.out = out.str();
  run.err = err.str();
  return run;
}

}  // namespace slp::test
