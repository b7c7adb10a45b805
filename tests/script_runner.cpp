// Runs one `.slp` script test (clox style): the expectations are written in the script itself.
//
//   # args: check {file} --format json   the slp command line ({file}: the script's file name,
//                                        {dir}: its folder); default `run {file}`
//   # expect: text                       the next line of standard output (all of stdout must match)
//   # error: text                        a line that must appear on standard error, in this order;
//                                        every `error:` diagnostic printed must be listed
//   # stdin: text                        a line fed to standard input
//   # exit: N                            the exit status (default 1 with `# error:` lines, else 0)
//
// slp runs in the script's folder with the file name alone, so diagnostics read `name.slp:3:5: ...`.
//
// Usage: script_runner SLP_EXECUTABLE SCRIPT.slp

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Expectations {
  std::string args = "run {file}";
  std::vector<std::string> stdout_lines;
  std::vector<std::string> stderr_lines;
  std::vector<std::string> stdin_lines;
  std::optional<int> exit_status;
};

std::string trim_right(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.pop_back();
  return s;
}

// The text after `# key:` anywhere on the line, or nothing.
std::optional<std::string> directive(const std::string& line, const std::string& key) {
  const std::string marker = "# " + key + ":";
  const auto at = line.find(marker);
  if (at == std::string::npos) return std::nullopt;
  std::string rest = line.substr(at + marker.size());
  if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  return trim_right(rest);
}

Expectations read_expectations(const std::filesystem::path& script) {
  Expectations e;
  std::ifstream in(script);
  std::string line;
  while (std::getline(in, line)) {
    if (auto v = directive(line, "args")) e.args = *v;
    if (auto v = directive(line, "expect")) e.stdout_lines.push_back(*v);
    if (auto v = directive(line, "error")) e.stderr_lines.push_back(*v);
    if (auto v = directive(line, "stdin")) e.stdin_lines.push_back(*v);
    if (auto v = directive(line, "exit")) e.exit_status = std::stoi(*v);
  }
  return e;
}

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) lines.push_back(trim_right(line));
  return lines;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

bool is_error_diagnostic(const std::string& line) { return line.find(": error: ") != std::string::npos; }

void print_lines(const char* title, const std::vector<std::string>& lines) {
  std::cerr << title << " (" << lines.size() << " lines):\n";
  for (const auto& l : lines) std::cerr << "  | " << l << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: script_runner SLP_EXECUTABLE SCRIPT.slp\n";
    return 2;
  }
  const std::filesystem::path slp = std::filesystem::absolute(argv[1]);
  const std::filesystem::path script = std::filesystem::absolute(argv[2]);
  const Expectations e = read_expectations(script);

  char scratch_template[] = "/tmp/slp-script-XXXXXX";
  const char* scratch_dir = mkdtemp(scratch_template);
  if (!scratch_dir) {
    std::cerr << "cannot create a scratch folder\n";
    return 2;
  }
  const std::filesystem::path scratch = scratch_dir;
  {
    std::ofstream in(scratch / "stdin");
    for (const auto& l : e.stdin_lines) in << l << '\n';
  }
  std::string args = replace_all(e.args, "{file}", script.filename().string());
  args = replace_all(args, "{dir}", script.parent_path().string());
  args = replace_all(args, "{scratch}", scratch.string());
  const std::string command = "cd '" + script.parent_path().string() + "' && '" + slp.string() + "' " + args +
                              " < '" + (scratch / "stdin").string() + "' > '" +
                              (scratch / "stdout").string() + "' 2> '" + (scratch / "stderr").string() + "'";
  const int raw = std::system(command.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  const auto out = read_lines(scratch / "stdout");
  const auto err = read_lines(scratch / "stderr");
  std::filesystem::remove_all(scratch);

  bool ok = true;
  const int want_status = e.exit_status.value_or(e.stderr_lines.empty() ? 0 : 1);
  if (status != want_status) {
    std::cerr << "exit status " << status << ", expected " << want_status << '\n';
    ok = false;
  }
  if (out != e.stdout_lines) {
    std::cerr << "standard output differs\n";
    ok = false;
  }
  // Every expected stderr line in order, and no error diagnostic that was not expected.
  std::size_t next = 0;
  for (const auto& line : err) {
    if (next < e.stderr_lines.size() && line == e.stderr_lines[next]) {
      ++next;
    } else if (is_error_diagnostic(line)) {
      std::cerr << "unexpected error: " << line << '\n';
      ok = false;
    }
  }
  if (next < e.stderr_lines.size()) {
    std::cerr << "missing on standard error: " << e.stderr_lines[next] << '\n';
    ok = false;
  }
  if (!ok) {
    std::cerr << "command: " << command << '\n';
    print_lines("expected stdout", e.stdout_lines);
    print_lines("actual stdout", out);
    print_lines("expected stderr", e.stderr_lines);
    print_lines("actual stderr", err);
    return 1;
  }
  return 0;
}
