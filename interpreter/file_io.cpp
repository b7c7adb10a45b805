#include "interpreter/file_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace slp {

FileText read_file_text(const std::string& path) {
  if (path == "-") {
    std::ostringstream text;
    text << std::cin.rdbuf();
    return {text.str(), {}};
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return {std::nullopt, "is a folder, not a file"};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {std::nullopt, std::strerror(errno)};
  // One read of the whole file (a 1 MB program is read in one go, not a character at a time).
  const std::streamoff size = in.tellg();
  std::string text;
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(text.data(), size);
  } else {
    text.assign(std::istreambuf_iterator<char>(in.seekg(0)), std::istreambuf_iterator<char>());
  }
  if (in.bad()) return {std::nullopt, std::strerror(errno)};
  return {std::move(text), {}};
}

}  // namespace slp
