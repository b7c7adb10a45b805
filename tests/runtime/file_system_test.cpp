// Reading inputs and naming files (runtime/file_system.hpp): regular files only, bounded, never
// blocking on a pipe; files that change size while read; symlinks and spellings of one file.

#include "runtime/file_system.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

namespace slp {
namespace {

namespace fs = std::filesystem;

// A fresh folder of its own for each test, removed at the end.
struct Folder {
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("slp_file_system_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  fs::path path;
};

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST_CASE("a regular file is read whole", "[file-system]") {
  const Folder folder("read");
  write(folder.path / "p.slp", "LET x = 1\n");
  const FileText file = read_input_file(folder.path / "p.slp");
  REQUIRE(file.text);
  CHECK(*file.text == "LET x = 1\n");
  write(folder.path / "empty.slp", "");
  CHECK(read_input_file(folder.path / "empty.slp").text == std::string());
  const FileText missing = read_input_file(folder.path / "none.slp");
  CHECK_FALSE(missing.text);
  CHECK(missing.error == "No such file or directory");
}

TEST_CASE("a folder, a device and a pipe are refused without being read", "[file-system]") {
  const Folder folder("special");
  CHECK(read_input_file(folder.path).error == "it is a folder, not a file");
  CHECK(read_input_file("/dev/zero").error == "it is a character device, not a regular file");
  // A pipe with no writer: opening it for reading would wait for one for ever.
  REQUIRE(::mkfifo((folder.path / "fifo").c_str(), 0600) == 0);
  CHECK(read_input_file(folder.path / "fifo").error == "it is a pipe (FIFO), not a regular file");
}

TEST_CASE("a file over the limit is refused before it is read", "[file-system]") {
  const Folder folder("limit");
  write(folder.path / "big.slp", std::string(1000, 'x'));
  CHECK(read_input_file(folder.path / "big.slp", 1000).text->size() == 1000);
  const FileText big = read_input_file(folder.path / "big.slp", 999);
  CHECK_FALSE(big.text);
  CHECK(big.error == "it is 1000 bytes, over the limit of 0 MiB (999 bytes) for a file slp reads");
  CHECK(max_input_bytes == std::size_t(16) << 20);
}

TEST_CASE("a file that shrinks or grows between its size and its reading is read as it then is",
          "[file-system]") {
  // What truncating a mapped file did (SIGBUS), made deterministic: the size is taken, then the
  // file changes, then it is read with the size taken before.
  const Folder folder("changes");
  const fs::path path = folder.path / "p.slp";
  write(path, std::string(100000, 'a'));
  const int fd = ::open(path.c_str(), O_RDONLY);
  REQUIRE(fd >= 0);
  struct stat st {};
  REQUIRE(::fstat(fd, &st) == 0);
  REQUIRE(::truncate(path.c_str(), 10) == 0);
  const FileText shrunk = read_descriptor(fd, static_cast<std::size_t>(st.st_size), 1 << 20, "the file");
  REQUIRE(shrunk.text);
  CHECK(*shrunk.text == std::string(10, 'a'));

  write(path, std::string(300000, 'b'));  // now larger than the size first seen
  REQUIRE(::lseek(fd, 0, SEEK_SET) == 0);
  const FileText grown = read_descriptor(fd, 10, 1 << 20, "the file");
  REQUIRE(grown.text);
  CHECK(grown.text->size() == 300000);

  REQUIRE(::lseek(fd, 0, SEEK_SET) == 0);
  const FileText over = read_descriptor(fd, 10, 200000, "the file");  // grew past the limit
  CHECK_FALSE(over.text);
  CHECK(over.error == "the file holds more than the limit of 0 MiB (200000 bytes)");
  ::close(fd);
}

TEST_CASE("standard input is read to its end within the limit", "[file-system]") {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  const std::string text(5000, 'c');
  REQUIRE(::write(pipe_fds[1], text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  ::close(pipe_fds[1]);
  const FileText read = read_descriptor(pipe_fds[0], 0, 5000, "standard input");
  ::close(pipe_fds[0]);
  REQUIRE(read.text);
  CHECK(*read.text == text);

  REQUIRE(::pipe(pipe_fds) == 0);
  REQUIRE(::write(pipe_fds[1], text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  ::close(pipe_fds[1]);
  const FileText over = read_descriptor(pipe_fds[0], 0, 4999, "standard input");
  ::close(pipe_fds[0]);
  CHECK(over.error == "standard input holds more than the limit of 0 MiB (4999 bytes)");
}

TEST_CASE("symlinks are followed to the file they end at, dangling ones too", "[file-system]") {
  const Folder folder("links");
  const fs::path real = fs::canonical(folder.path);
  write(real / "model", "m");
  fs::create_symlink("model", real / "link");         // relative, from its own folder
  fs::create_symlink(real / "link", real / "chain");  // a link to a link
  fs::create_directories(real / "sub");
  fs::create_symlink("../none", real / "sub" / "dangling");
  CHECK(resolve_symlinks(real / "chain") == real / "model");
  CHECK(resolve_symlinks(real / "sub" / ".." / "link") == real / "model");
  CHECK(resolve_symlinks(real / "sub" / "dangling") == real / "none");
  CHECK(resolve_symlinks(real / "new") == real / "new");
  fs::create_symlink("loop", real / "loop");
  CHECK(resolve_symlinks(real / "loop") == real / "loop");
}

TEST_CASE("one file is recognised through symlinks, hard links and any spelling", "[file-system]") {
  const Folder folder("same");
  write(folder.path / "p.slp", "p");
  write(folder.path / "q.slp", "q");
  fs::create_symlink("p.slp", folder.path / "link.slp");
  fs::create_hard_link(folder.path / "p.slp", folder.path / "hard.slp");
  CHECK(same_file(folder.path / "p.slp", folder.path / "link.slp"));
  CHECK(same_file(folder.path / "p.slp", folder.path / "hard.slp"));
  CHECK(same_file(folder.path / "p.slp", folder.path / "." / "p.slp"));
  CHECK_FALSE(same_file(folder.path / "p.slp", folder.path / "q.slp"));
  // Files that do not exist yet: the same when they resolve to one path.
  fs::create_symlink("new.model", folder.path / "to-new");
  CHECK(same_file(folder.path / "to-new", folder.path / "new.model"));
  CHECK_FALSE(same_file(folder.path / "a.model", folder.path / "b.model"));
}

}  // namespace
TEST_CASE("a file is replaced atomically, keeping its mode and its symlink", "[file-system]") {
  const Folder folder("atomic");
  const fs::path file = folder.path / "puma.act";
  write_file_atomically(file, "puma, 80\n");
  CHECK(read_input_file(file).text == "puma, 80\n");
  ::chmod(file.c_str(), 0640);
  const fs::path link = folder.path / "link.act";
  fs::create_symlink(file, link);
  write_file_atomically(link, "puma, 81\n");
  CHECK(fs::is_symlink(link));
  CHECK(read_input_file(file).text == "puma, 81\n");
  struct stat st {};
  REQUIRE(::stat(file.c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0640);
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder.path)) ++entries;
  CHECK(entries == 2);  // no temporary left
}

TEST_CASE("a folder, a device or a missing folder is not written", "[file-system]") {
  const Folder folder("atomic-refused");
  CHECK_THROWS_WITH(write_file_atomically(folder.path, "x"),
                    "`" + fs::canonical(folder.path).string() +
                        "` is a folder, not a regular file (it is written by renaming a new file over it)");
  CHECK_THROWS_WITH(
      write_file_atomically("/dev/null", "x"),
      "`/dev/null` is a character device, not a regular file (it is written by renaming a new file over it)");
  CHECK_THROWS_WITH(write_file_atomically(folder.path / "none" / "f", "x"),
                    "the folder `" + (fs::canonical(folder.path) / "none").string() + "` does not exist");
}

}  // namespace slp
