#pragma once
// Reading the files a command names: programs, definition files, standard input.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace slp {

struct FileText {
  std::optional<std::string> text;  // empty when the file could not be read
  std::string error;                // why not, in words ("No such file or directory")
};

// Reads `path` whole; `-` reads standard input.
FileText read_file_text(const std::string& path);

// A regular file's bytes mapped into memory, read-only, kept mapped by `keeper`.
struct MappedText {
  std::string_view text;
  std::shared_ptr<const void> keeper;
};

// A large program is mapped rather than read: no copy, no zero-filled buffer to fault in. Empty
// when `path` is not a regular file of at least 64 KiB or cannot be mapped: read_file_text it.
std::optional<MappedText> map_file_text(const std::string& path);

}  // namespace slp
