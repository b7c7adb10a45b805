#include "language/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <istream>
#include <ostream>
#include <streambuf>

#include <fmt/format.h>

namespace slp {

FileText read_file_text(const std::string& path) {
  if (path == "-") return read_descriptor(STDIN_FILENO, 0, max_input_bytes, "standard input");
  return read_input_file(path);
}

bool read_line(std::istream& in, std::string& line, std::size_t limit) {
  line.clear();
  std::streambuf* input = in.rdbuf();
  for (;;) {
    const int c = input->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
    if (line.size() > limit) return true;
  }
}

std::optional<std::string> output_clash(const std::vector<RunFile>& inputs,
                                        const std::vector<RunFile>& outputs,
                                        const std::vector<std::pair<std::string, std::string>>& allowed) {
  const auto is_allowed = [&](const RunFile& output, const RunFile& input) {
    return std::find(allowed.begin(), allowed.end(), std::pair(output.role, input.role)) != allowed.end();
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const RunFile& output = outputs[i];
    for (const RunFile& input : inputs) {
      if (is_allowed(output, input) || !same_file(output.path, input.path)) continue;
      return fmt::format(
          "{}: error: {} is {}, which this run reads: writing it would destroy it (give {} a "
          "file of its own)",
          input.path, output.role, input.role, output.role);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!same_file(output.path, outputs[j].path)) continue;
      return fmt::format(
          "{}: error: {} and {} are one file: each would overwrite the other (give each a "
          "file of its own)",
          output.path, outputs[j].role, output.role);
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Writing through a descriptor, remembering the first failure

class OutputFile::Buffer final : public std::streambuf {
 public:
  Buffer(int fd, bool owned) : fd_(fd), owned_(owned) { setp(buffer_, buffer_ + sizeof buffer_); }
  ~Buffer() override {
    sync();
    if (fd_ >= 0 && owned_) ::close(fd_);
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  std::string close() {
    sync();
    if (fd_ >= 0 && owned_ && ::close(fd_) != 0 && error_.empty()) error_ = std::strerror(errno);
    fd_ = -1;
    return error_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (drain() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain(); }

 private:
  // Writes out what is buffered; after a failure everything is dropped (the stream goes bad).
  int drain() {
    const char* next = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_, buffer_ + sizeof buffer_);
    if (!error_.empty() || fd_ < 0) return left == 0 && error_.empty() ? 0 : -1;
    while (left > 0) {
      const ssize_t n = ::write(fd_, next, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = std::strerror(errno);
        return -1;
      }
      next += n;
      left -= static_cast<std::size_t>(n);
    }
    return 0;
  }

  int fd_;
  bool owned_;
  std::string error_;
  char buffer_[64 << 10];
};

OutputFile::OutputFile() = default;
OutputFile::~OutputFile() = default;

std::string OutputFile::open(const std::string& path) {
  close();
  int flags = O_WRONLY | O_CLOEXEC | O_NOCTTY;
  struct stat st {};
  bool fifo = false;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISREG(st.st_mode)) {
      flags |= O_TRUNC;
    } else if (S_ISFIFO(st.st_mode)) {
      fifo = true;
      flags |= O_NONBLOCK;  // fails (ENXIO) at once when nobody reads the pipe, instead of waiting
    } else if (!S_ISCHR(st.st_mode)) {
      return fmt::format("it is {}; slp writes a regular file, a character device or a pipe",
                         describe_file_type(std::filesystem::status(path)));
    }
  } else if (errno == ENOENT) {
    flags |= O_CREAT | O_TRUNC;  // through a dangling symlink too: its target is created
  } else {
    return std::strerror(errno);
  }
  const int fd = ::open(path.c_str(), flags, 0666);
  if (fd < 0) {
    // ENXIO: a pipe nobody reads, or a device that is not there (`/dev/tty` with no controlling
    // terminal; issue 24: that was called a pipe too).
    if (errno == ENXIO && fifo) return "it is a pipe that no process reads";
    if (errno == ENXIO) return "the device is not there (for /dev/tty: slp has no controlling terminal)";
    return std::strerror(errno);
  }
  if (::fstat(fd, &st) == 0 && S_ISFIFO(st.st_mode)) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  buffer_ = std::make_unique<Buffer>(fd, true);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
  return {};
}

void OutputFile::attach(int fd) {
  close();
  buffer_ = std::make_unique<Buffer>(fd, false);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

std::ostream& OutputFile::stream() { return *stream_; }

std::string OutputFile::close() {
  if (!buffer_) return {};
  stream_->flush();
  std::string error = buffer_->close();
  stream_.reset();
  buffer_.reset();
  return error;
}

StandardOutput::StandardOutput(std::ostream& out) : out_(out) {
  out_.flush();
  file_.attach(STDOUT_FILENO);
  previous_ = out_.rdbuf(file_.stream().rdbuf());
  flags_ = out_.flags();
  if (::isatty(STDOUT_FILENO) == 1) out_.setf(std::ios::unitbuf);  // a person is reading
}

StandardOutput::~StandardOutput() {
  out_.flush();
  out_.rdbuf(previous_);
  out_.flags(flags_);
  out_.clear();
}

bool StandardOutput::finish(std::ostream& err, const std::string& command) {
  out_.flush();
  const std::string error = file_.close();
  file_.attach(STDOUT_FILENO);  // anything written after this still goes out
  out_.rdbuf(file_.stream().rdbuf());
  if (error.empty()) return true;
  err << fmt::format("{}: error: cannot write the standard output: {}\n", command, error);
  err.flush();
  return false;
}

}  // namespace slp
