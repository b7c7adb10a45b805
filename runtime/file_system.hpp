#pragma once
// What slp does with files besides parsing them: reads an input whole (a regular file only, never
// blocking on a pipe or a device, and never more than a bound), names the file a path ends at
// (through symlinks), and tells whether two paths name one file. docs/commands.md, *Files*.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace slp {

// The largest file slp reads (a program, a definition file, a learned model, standard input):
// a program of this size (some 340,000 statements) checks in half a second of CPU and 380 MiB
// (docs/performance.md); real programs are a few kilobytes.
inline constexpr std::size_t max_input_bytes = std::size_t(16) << 20;

struct FileText {
  std::optional<std::string> text;  // empty when the file could not be read
  std::string error;                // why not, in words ("No such file or directory")
};

// Reads the regular file `path` whole. A folder, a device, a pipe or a socket is refused without
// being read (a pipe is opened without waiting for a writer), and so is a file over `limit`
// bytes. The size the file has when it is read counts, not the one seen before: a file that
// shrinks or grows meanwhile is read as it then is (within `limit`).
FileText read_input_file(const std::filesystem::path& path, std::size_t limit = max_input_bytes);

// Reads the open descriptor `fd` to its end, at most `limit` bytes (more is an error naming
// `what`, e.g. "standard input"); `expected` is the size it is thought to have (0: unknown), a
// hint for the buffer only.
FileText read_descriptor(int fd, std::size_t expected, std::size_t limit, const std::string& what);

// "a character device", "a pipe (FIFO)", "a folder", ...: what a non-regular file is, for messages.
std::string describe_file_type(const std::filesystem::file_status& status);

// The file `path` ends at: every symlink followed (relative ones from their own folder), the
// result absolute and without `.` or `..`. The last target need not exist (a dangling symlink
// names the file writing it would create). More than 40 links in a row is a loop: `path`'s
// own absolute form is returned, and opening it reports the loop.
std::filesystem::path resolve_symlinks(const std::filesystem::path& path);

// Whether `a` and `b` name one file: the same device and inode when both exist (through
// symlinks and any spelling), else the same resolved path.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Why write_file_atomically() failed: "renaming failed: Permission denied", "`/a/b` is a folder, not a
// regular file"; the caller names the file and what it is.
class AtomicWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Replaces the file `path` ends at (through symlinks: the link stays a link) with `text` so that a
// reader sees the old file or the new one, never a part: writes `TARGET.tmp-PID` beside it, with the
// mode of the file it replaces (a new one: 0666 less the umask), fsyncs it, renames it over the
// target and fsyncs the folder. Throws AtomicWriteError, the previous file untouched, also when the
// target exists and is not a regular file (a device is never renamed over) or its folder is missing.
// The learned model (learned_model.hpp) and `slp define`'s files are written so.
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace slp
