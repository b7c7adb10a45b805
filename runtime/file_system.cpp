#include "runtime/file_system.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace slp {

namespace fs = std::filesystem;

namespace {

fs::file_type file_type_of(mode_t mode) {
  if (S_ISREG(mode)) return fs::file_type::regular;
  if (S_ISDIR(mode)) return fs::file_type::directory;
  if (S_ISCHR(mode)) return fs::file_type::character;
  if (S_ISBLK(mode)) return fs::file_type::block;
  if (S_ISFIFO(mode)) return fs::file_type::fifo;
  if (S_ISSOCK(mode)) return fs::file_type::socket;
  return fs::file_type::unknown;
}

std::string not_regular(mode_t mode) {
  if (S_ISDIR(mode)) return "it is a folder, not a file";
  return fmt::format("it is {}, not a regular file", describe_file_type(fs::file_status(file_type_of(mode))));
}

std::string too_large(std::uintmax_t size, std::size_t limit) {
  return fmt::format("it is {} bytes, over the limit of {} MiB ({} bytes) for a file slp reads", size,
                     limit >> 20, limit);
}

}  // namespace

std::string describe_file_type(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::regular:
      return "a regular file";
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a pipe (FIFO)";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::symlink:
      return "a symbolic link";
    default:
      return "a special file";
  }
}

FileText read_descriptor(int fd, std::size_t expected, std::size_t limit, const std::string& what) {
  // One buffer of the expected size plus a byte, so that the end is seen in one more read; grown
  // (up to one byte over the limit, which tells "too large") only if the file grew.
  std::string text;
  text.resize(expected > 0 ? std::min(expected, limit) + 1 : std::min<std::size_t>(limit + 1, 64 << 10));
  std::size_t size = 0;
  for (;;) {
    if (size == text.size()) {
      if (size > limit) {
        return {std::nullopt,
                fmt::format("{} holds more than the limit of {} MiB ({} bytes)", what, limit >> 20, limit)};
      }
      text.resize(std::min(text.size() * 2, limit + 1));
    }
    const ssize_t n = ::read(fd, text.data() + size, text.size() - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {  // a descriptor left non-blocking: wait for it
        pollfd p{fd, POLLIN, 0};
        ::poll(&p, 1, -1);
        continue;
      }
      return {std::nullopt, std::strerror(errno)};
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  text.resize(size);
  return {std::move(text), {}};
}

FileText read_input_file(const fs::path& path, std::size_t limit) {
  // Looked at before it is opened (opening a device can do things), and again once open (it may
  // have been replaced in between). O_NONBLOCK: opening a pipe does not wait for a writer.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {std::nullopt, std::strerror(errno)};
  if (!S_ISREG(st.st_mode)) return {std::nullopt, not_regular(st.st_mode)};
  if (static_cast<std::uintmax_t>(st.st_size) > limit) return {std::nullopt, too_large(st.st_size, limit)};
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return {std::nullopt, std::strerror(errno)};
  FileText result;
  if (::fstat(fd, &st) != 0) {
    result = {std::nullopt, std::strerror(errno)};
  } else if (!S_ISREG(st.st_mode)) {
    result = {std::nullopt, not_regular(st.st_mode)};
  } else if (static_cast<std::uintmax_t>(st.st_size) > limit) {
    result = {std::nullopt, too_large(st.st_size, limit)};
  } else {
    result = read_descriptor(fd, static_cast<std::size_t>(st.st_size), limit, "the file");
  }
  ::close(fd);
  return result;
}

fs::path resolve_symlinks(const fs::path& path) {
  std::error_code ec;
  const fs::path given = fs::absolute(path, ec).lexically_normal();
  fs::path p = fs::absolute(path, ec);
  for (int links = 0; links <= 40; ++links) {
    // weakly_canonical follows every link of the part that exists; it stops at a last component
    // that is a dangling link, which is followed here.
    const fs::path resolved = fs::weakly_canonical(p, ec);
    if (ec) return given;
    if (!fs::is_symlink(fs::symlink_status(resolved, ec))) return resolved;
    const fs::path target = fs::read_symlink(resolved, ec);
    if (ec) return resolved;
    p = target.is_absolute() ? target : resolved.parent_path() / target;
  }
  return given;
}

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  return resolve_symlinks(a) == resolve_symlinks(b);
}

void write_file_atomically(const fs::path& path, std::string_view text) {
  const fs::path target = resolve_symlinks(path);
  fs::path temporary = target;
  temporary += fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  const auto fail = [&](std::string_view what) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw AtomicWriteError(fmt::format("{} failed: {}", what, reason));
  };
  // The replaced file's mode is kept (a new one gets 0666 less the umask, as any new file).
  struct stat old {};
  const bool replacing = ::stat(target.c_str(), &old) == 0;
  if (replacing && !S_ISREG(old.st_mode)) {
    throw AtomicWriteError(
        fmt::format("`{}` is {}, not a regular file (it is written by renaming a new file "
                    "over it)",
                    target.string(), describe_file_type(fs::file_status(file_type_of(old.st_mode)))));
  }
  if (!replacing) {
    struct stat folder {};
    if (::stat(target.parent_path().c_str(), &folder) != 0 || !S_ISDIR(folder.st_mode)) {
      throw AtomicWriteError(fmt::format("the folder `{}` does not exist", target.parent_path().string()));
    }
  }
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) fail(fmt::format("creating `{}`", temporary.string()));
  if (replacing && ::fchmod(fd, old.st_mode & 07777) != 0) {
    ::close(fd);
    fail("keeping the file's mode");
  }
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("writing");
    }
    written += static_cast<std::size_t>(n);
  }
  // The data must be on disk before the rename makes it the file, or a crash could leave a
  // renamed but empty file.
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0) fail("closing");
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail("renaming");
  // And the rename itself must reach the disk (the folder's entry). A folder that cannot be
  // synced at all (EINVAL) has nothing to sync.
  const int dir = ::open(target.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    const bool synced = ::fsync(dir) == 0 || errno == EINVAL;
    const std::string reason = synced ? std::string() : std::strerror(errno);
    ::close(dir);
    if (!synced) throw AtomicWriteError(fmt::format("fsync of its folder failed: {}", reason));
  }
}

}  // namespace slp
