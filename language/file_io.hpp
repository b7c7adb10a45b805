#pragma once
// The files a command names: reading programs, definition files and standard input (bounded, regular
// files only: runtime/file_system.hpp), writing the trace, refusing an output that would destroy an
// input, and checking standard output at the end. docs/commands.md, *Files*.

#include <ios>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/file_system.hpp"

namespace slp {

// Reads `path` whole; `-` reads standard input. Both at most max_input_bytes.
FileText read_file_text(const std::string& path);

// std::getline with a bound: false at the end of `in`; a line longer than `limit` is cut at
// limit + 1 characters (its size tells), the rest of it left unread.
bool read_line(std::istream& in, std::string& line, std::size_t limit);

// A file a run reads or writes, named for messages: "the program", "the installed task file",
// "--trace", "--learned".
struct RunFile {
  std::string role;
  std::string path;
};

// The first output that is one of the inputs or another output (the same file through symlinks,
// hard links or any spelling), as a message `path: error: ...`; none when every output is a file
// of its own. An output may be an input only when `allowed` says so (the model of --resume).
std::optional<std::string> output_clash(const std::vector<RunFile>& inputs,
                                        const std::vector<RunFile>& outputs,
                                        const std::vector<std::pair<std::string, std::string>>& allowed = {});

// A file written in place as a run goes (--trace). A regular file is created or emptied (through a
// symlink, with its mode kept); a character device or a pipe (/dev/stdout, /dev/null, a pipe with a
// reader) is written as it is; a folder, a socket or a block device is refused, and so is a pipe that
// nobody reads (instead of waiting for a reader). A failed write is remembered, not thrown: close()
// reports the first.
class OutputFile {
 public:
  OutputFile();
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Empty when `path` is open for writing, else why not (in words).
  std::string open(const std::string& path);
  // Writes to the open descriptor `fd`, which close() flushes but leaves open.
  void attach(int fd);
  std::ostream& stream();
  // Flushes and closes; empty, or the reason the first failed write or the close failed.
  std::string close();

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

// Standard output through a buffer of this program's for as long as it lives (`slp check`, `run`,
// `config`; not the REPL, whose line editor writes to C's stdout): a write that fails (a full
// disk, /dev/full) is remembered with its reason. A terminal gets every output at once.
class StandardOutput {
 public:
  explicit StandardOutput(std::ostream& out);  // std::cout, on descriptor 1
  ~StandardOutput();                           // flushes, and gives `out` its own buffer back
  StandardOutput(const StandardOutput&) = delete;
  StandardOutput& operator=(const StandardOutput&) = delete;

  // Flushes; false after printing `<command>: error: cannot write the standard output: reason` to
  // `err` when a write failed.
  bool finish(std::ostream& err, const std::string& command);

 private:
  std::ostream& out_;
  OutputFile file_;
  std::streambuf* previous_;
  std::ios::fmtflags flags_;
};

}  // namespace slp
