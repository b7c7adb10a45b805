#include "interpreter/file_io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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

std::optional<MappedText> map_file_text(const std::string& path) {
  constexpr off_t smallest = off_t(64) << 10;  // below this a read is as cheap
  if (path == "-") return std::nullopt;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  void* mapped = MAP_FAILED;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= smallest) {
    mapped = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
  }
  ::close(fd);  // the mapping keeps the file
  if (mapped == MAP_FAILED) return std::nullopt;
  const auto size = static_cast<std::size_t>(st.st_size);
  std::shared_ptr<const void> keeper(mapped, [size](const void* p) { ::munmap(const_cast<void*>(p), size); });
  return MappedText{std::string_view(static_cast<const char*>(mapped), size), std::move(keeper)};
}

}  // namespace slp
