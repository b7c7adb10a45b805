// The files a command names (language/file_io.hpp): bounded lines, outputs that would destroy
// an input, the trace written in place with its failures remembered.

#include "language/file_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace slp {
namespace {

namespace fs = std::filesystem;

struct Folder {
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("slp_file_io_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  fs::path path;
};

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_CASE("a line is read up to its end or one character past the limit", "[file-io]") {
  std::istringstream in("short\n" + std::string(20, 'x') + "\nlast");
  std::string line;
  REQUIRE(read_line(in, line, 10));
  CHECK(line == "short");
  REQUIRE(read_line(in, line, 10));
  CHECK(line == std::string(11, 'x'));  // cut: longer than the limit
  REQUIRE(read_line(in, line, 10));
  CHECK(line == std::string(9, 'x'));  // the rest of the long line
  REQUIRE(read_line(in, line, 10));
  CHECK(line == "last");
  CHECK_FALSE(read_line(in, line, 10));
}

TEST_CASE("an output that is an input or another output is refused, by any name", "[file-io]") {
  const Folder folder("clash");
  std::ofstream(folder.path / "p.slp") << "LET x = 1\n";
  std::ofstream(folder.path / "layup.itask") << "";
  fs::create_symlink("p.slp", folder.path / "link.slp");
  const std::string program = (folder.path / "p.slp").string();
  const std::vector<RunFile> inputs{{"the program", program},
                                    {"a definition file", (folder.path / "layup.itask").string()}};

  CHECK(output_clash(inputs, {{"--learned", (folder.path / "link.slp").string()}}) ==
        program +
            ": error: --learned is the program, which this run reads: writing it would destroy it (give "
            "--learned a file of its own)");
  CHECK(output_clash(inputs, {{"--trace", (folder.path / "sub" / ".." / "layup.itask").string()}}) ==
        (folder.path / "layup.itask").string() +
            ": error: --trace is a definition file, which this run reads: writing it would destroy it (give "
            "--trace a file of its own)");
  const std::string model = (folder.path / "m.model").string();
  CHECK(
      output_clash(inputs, {{"--learned", model}, {"--trace", (folder.path / "." / "m.model").string()}}) ==
      (folder.path / "." / "m.model").string() +
          ": error: --learned and --trace are one file: each would overwrite the other (give each a file of "
          "its own)");
  CHECK_FALSE(output_clash(inputs, {{"--learned", model}, {"--trace", (folder.path / "t.csv").string()}}));
  // The model of --resume is read and rewritten: allowed when said so.
  const std::vector<RunFile> resumed{{"the program", program}, {"the learned model", model}};
  CHECK(output_clash(resumed, {{"--learned", model}}));
  CHECK_FALSE(output_clash(resumed, {{"--learned", model}}, {{"--learned", "the learned model"}}));
}

TEST_CASE("the trace is written in place: through a symlink, with its mode kept", "[file-io]") {
  const Folder folder("trace");
  std::ofstream(folder.path / "t.csv") << "old rows\n";
  fs::permissions(folder.path / "t.csv", fs::perms::owner_read | fs::perms::owner_write);  // 0600
  fs::create_symlink("t.csv", folder.path / "link.csv");
  OutputFile trace;
  REQUIRE(trace.open((folder.path / "link.csv").string()).empty());
  trace.stream() << "header\n";
  CHECK(trace.close().empty());
  CHECK(fs::is_symlink(fs::symlink_status(folder.path / "link.csv")));
  CHECK(contents(folder.path / "t.csv") == "header\n");
  CHECK((fs::status(folder.path / "t.csv").permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write));
}

TEST_CASE("a trace that cannot be written says why", "[file-io]") {
  const Folder folder("trace_fails");
  OutputFile trace;
  CHECK(trace.open(folder.path.string()) ==
        "it is a folder; slp writes a regular file, a character device or a "
        "pipe");
  CHECK(trace.open((folder.path / "none" / "t.csv").string()) == "No such file or directory");
  // A pipe nobody reads is refused at once (waiting for a reader would hang the run).
  REQUIRE(::mkfifo((folder.path / "fifo").c_str(), 0600) == 0);
  CHECK(trace.open((folder.path / "fifo").string()) == "it is a pipe that no process reads");
  // A full device: every write fails, and closing tells the first failure.
  REQUIRE(trace.open("/dev/full").empty());
  for (int i = 0; i < 10000; ++i) trace.stream() << "a row of the trace\n";
  CHECK(trace.close() == "No space left on device");
  REQUIRE(trace.open("/dev/null").empty());
  trace.stream() << "row\n";
  CHECK(trace.close().empty());
}

}  // namespace
}  // namespace slp
