#pragma once
// Reading the files a command names: programs, definition files, standard input.

#include <optional>
#include <string>

namespace slp {

struct FileText {
  std::optional<std::string> text;  // empty when the file could not be read
  std::string error;                // why not, in words ("No such file or directory")
};

// Reads `path` whole; `-` reads standard input.
FileText read_file_text(const std::string& path);

}  // namespace slp
