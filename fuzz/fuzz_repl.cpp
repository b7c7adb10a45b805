// Fuzz target: the REPL's input without a terminal (interpreter/repl.hpp): each line of the input
// goes to ReplSession::take_line, `:` commands included, on a fresh session of the in-process
// simulated lay-up cell; the end of the input is the end of the pipe.
//
// Bounds that keep an execution short and inside its sandbox:
// - each chunk may take at most `work_limit` statements, loop rounds and straight-line steps
//   (RunOptions::work_limit), and at most `max_lines` lines are read;
// - the session runs in a folder of its own (the working folder while an input runs) holding copies of the
// lay-up cell's files (so USE and
//   `:load` can name them), and a line that could name a file elsewhere (a `/` in a line with a
//   string or in a `:` command) is left out.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "interpreter/repl.hpp"

namespace {

constexpr std::uint64_t work_limit = 2000;
constexpr int max_lines = 200;

std::filesystem::path sandbox;

void remove_sandbox() {
  std::error_code ignored;
  std::filesystem::remove_all(sandbox, ignored);
}

bool may_name_a_file_elsewhere(std::string_view line) {
  if (line.find('/') == std::string_view::npos) return false;
  const std::size_t first = line.find_first_not_of(" \t");
  return line.find('"') != std::string_view::npos || (first != std::string_view::npos && line[first] == ':');
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  slp::fuzz::layup_cell();
  char folder[] = "/tmp/slp-fuzz-repl-XXXXXX";
  if (!::mkdtemp(folder)) {
    std::perror("fuzz_repl: mkdtemp");
    std::abort();
  }
  sandbox = folder;
  std::atexit(remove_sandbox);
  const fs::path source(SLP_SOURCE_DIR);
  for (const char* file :
       {"definitions/layup/layup.itask", "definitions/layup/layup.states", "definitions/layup/layup.pos",
        "definitions/layup/layup_exact.itask", "definitions/layup/layup_exact.states",
        "definitions/pegs/pegs.itask", "definitions/pegs/pegs.states", "definitions/pegs/pegs.pos",
        "tests/scripts/repl/loaded_by_repl.slp"}) {
    fs::copy_file(source / file, sandbox / fs::path(file).filename());
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slp;
  namespace fs = std::filesystem;
  std::string_view input(reinterpret_cast<const char*>(data), size);
  // In the sandbox only while the session runs: libFuzzer reads and writes its own relative paths
  // (corpus, dictionary) between inputs.
  const fs::path working_folder = fs::current_path();
  fs::current_path(sandbox);
  fuzz::NullStream out;
  fuzz::NullStream err;
  std::istringstream in;
  ReplSession session(fuzz::layup_paths(), "fuzz", out, err, in, work_limit);
  if (session.start() != 0) {
    std::fprintf(stderr, "fuzz_repl: the session does not start on the lay-up cell\n");
    std::abort();
  }
  int lines = 0;
  while (!input.empty() && lines < max_lines && !session.quit_requested()) {
    const std::size_t end = input.find('\n');
    const std::string_view line = input.substr(0, end);
    input.remove_prefix(end == std::string_view::npos ? input.size() : end + 1);
    ++lines;
    if (may_name_a_file_elsewhere(line)) continue;
    session.take_line(line);
  }
  if (!session.quit_requested()) session.end_of_input();
  (void)session.names();
  fs::current_path(working_folder);
  return 0;
}
