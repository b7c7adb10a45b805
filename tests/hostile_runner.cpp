// Runs one table of hostile-input cases (tests/hostile/*.cases): each case's command under a CPU
// limit, its peak memory measured, its exit status and messages checked.
//
//   == name                  a case starts; `#` lines are comments
//   setup: bash command      run before, in the case's fresh empty folder, without limits (any number)
//   run: bash command        run under the limits (one)
//   after: bash command      run afterwards; must exit 0 (any number)
//   exit: N                  the expected exit status (a death by signal N counts as 128 + N)
//   stderr: text             a substring standard error must contain, after the previous one
//   stdout: text             the same for standard output
//   no-stderr: text          a substring standard error must not contain (no-stdout: likewise)
//   errors: N                how many lines of standard error contain `: error: `
//   cpu: S                   the CPU-second limit of the run (RLIMIT_CPU)
//   memory: M                the largest resident size, in MiB, of the run and its children
//   sanitize: skip           the case is left out of the sanitizer build
//
// Commands see $SLP, $SOURCE, $DEFINITIONS, $PROGRAMS (and $RUNNER, this program). The limits are guards
// against hangs and exhaustion with a wide margin, not timings: a sanitizer build scales them (--scale). A
// run still going after max(60 s, 10 x cpu) of wall time is a hang: it is killed and the case fails.
//
// Usage: hostile_runner --slp SLP --source DIR [--sanitized] TABLE.cases

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name;
  int line = 0;
  std::vector<std::string> setup;
  std::string run;
  std::vector<std::string> after;
  std::optional<int> exit_status;
  std::vector<std::string> stderr_has, stdout_has, stderr_lacks, stdout_lacks;
  std::optional<int> errors;
  double cpu_seconds = 10;
  double memory_mib = 512;
  bool skip_sanitized = false;
};

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && (s[start] == ' ' || s[start] == '\t')) ++start;
  return s.substr(start);
}

// The table's cases; a malformed line is reported with its number and ends the run.
std::vector<Case> read_table(const fs::path& table) {
  std::vector<Case> cases;
  std::ifstream in(table);
  if (!in) throw std::runtime_error("cannot read " + table.string());
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    if (text.rfind("==", 0) == 0) {
      Case c;
      c.name = trim(text.substr(2));
      c.line = number;
      cases.push_back(std::move(c));
      continue;
    }
    const auto colon = text.find(':');
    if (cases.empty() || colon == std::string::npos) {
      throw std::runtime_error(table.string() + ":" + std::to_string(number) +
                               ": expected `== name` or `key: value`");
    }
    Case& c = cases.back();
    const std::string key = text.substr(0, colon);
    const std::string value = trim(text.substr(colon + 1));
    const auto bad = [&] {
      return std::runtime_error(table.string() + ":" + std::to_string(number) + ": bad `" + key + "` line");
    };
    try {
      if (key == "setup")
        c.setup.push_back(value);
      else if (key == "run")
        c.run = value;
      else if (key == "after")
        c.after.push_back(value);
      else if (key == "exit")
        c.exit_status = std::stoi(value);
      else if (key == "stderr")
        c.stderr_has.push_back(value);
      else if (key == "stdout")
        c.stdout_has.push_back(value);
      else if (key == "no-stderr")
        c.stderr_lacks.push_back(value);
      else if (key == "no-stdout")
        c.stdout_lacks.push_back(value);
      else if (key == "errors")
        c.errors = std::stoi(value);
      else if (key == "cpu")
        c.cpu_seconds = std::stod(value);
      else if (key == "memory")
        c.memory_mib = std::stod(value);
      else if (key == "sanitize")
        c.skip_sanitized = value == "skip";
      else
        throw bad();
    } catch (const std::invalid_argument&) {
      throw bad();
    } catch (const std::out_of_range&) {
      throw bad();
    }
  }
  return cases;
}

struct Outcome {
  int status = -1;  // the exit status, or 128 + the signal
  bool hung = false;
  double cpu_seconds = 0;
  double peak_mib = 0;
};

// Runs `bash -c command` in `folder`, its output to the two files, under the CPU limit; measures
// the peak resident size of it and its children.
Outcome run_limited(const std::string& command, const fs::path& folder, const fs::path& out,
                    const fs::path& err, double cpu_limit) {
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    setpgid(0, 0);
    if (chdir(folder.c_str()) != 0) _exit(125);
    const int in_fd = open("/dev/null", O_RDONLY);
    const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) _exit(125);
    dup2(in_fd, 0);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    if (cpu_limit > 0) {
      const auto seconds = static_cast<rlim_t>(cpu_limit + 0.999);
      const rlimit limit{seconds, seconds + 1};
      setrlimit(RLIMIT_CPU, &limit);
    }
    execl("/bin/bash", "bash", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(126);
  }
  setpgid(child, child);
  const auto wall_limit = std::chrono::duration<double>(std::max(60.0, 10 * cpu_limit));
  const auto start = std::chrono::steady_clock::now();
  Outcome outcome;
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(child, &status, WNOHANG, &usage);
    if (done == child) break;
    if (std::chrono::steady_clock::now() - start > wall_limit) {
      kill(-child, SIGKILL);
      wait4(child, &status, 0, &usage);
      outcome.hung = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-child, SIGKILL);  // whatever the command left running in the background
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // wait4's usage covers the child and every descendant it waited for (the largest of their
  // resident sizes, the sum of their CPU times), as GNU time reports it.
  outcome.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  outcome.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                        static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
  return outcome;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Each expected substring found after the previous one; the first missing one is a failure.
void expect_in_order(const std::vector<std::string>& wanted, const std::string& text, const char* stream,
                     std::vector<std::string>& failures) {
  std::size_t from = 0;
  for (const std::string& w : wanted) {
    const auto at = text.find(w, from);
    if (at == std::string::npos) {
      failures.push_back(std::string(stream) + " lacks (in order): " + w);
      return;
    }
    from = at + w.size();
  }
}

int count_errors(const std::string& text) {
  int count = 0;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find(": error: ") != std::string::npos) ++count;
  }
  return count;
}

std::string excerpt(const std::string& text) {
  constexpr std::size_t shown = 1500;
  return text.size() <= shown ? text
                              : text.substr(0, shown) + "\n... (" + std::to_string(text.size()) + " bytes)";
}

// Runs a case; returns its failures (none: it passed).
std::vector<std::string> run_case(const Case& c, const fs::path& folder, double scale) {
  std::vector<std::string> failures;
  const fs::path out = folder / ".stdout", err = folder / ".stderr";
  for (const std::string& command : c.setup) {
    const Outcome o = run_limited(command, folder, out, err, 0);
    if (o.status != 0 || o.hung) {
      failures.push_back("setup failed (" + std::to_string(o.status) + "): " + command + "\n" +
                         excerpt(read_file(err)));
      return failures;
    }
  }
  const double cpu_limit = c.cpu_seconds * scale;
  const Outcome o = run_limited(c.run, folder, out, err, cpu_limit);
  const std::string stdout_text = read_file(out), stderr_text = read_file(err);
  std::cout << "  status " << o.status << ", cpu " << o.cpu_seconds << " s, peak " << o.peak_mib << " MiB\n";
  if (o.hung) failures.push_back("hung: killed after the wall-clock guard");
  if (o.status == 128 + SIGXCPU || (o.status == 128 + SIGKILL && o.cpu_seconds >= cpu_limit)) {
    failures.push_back("exceeded the CPU limit of " + std::to_string(cpu_limit) + " s");
  }
  if (c.exit_status && o.status != *c.exit_status) {
    failures.push_back("exit status " + std::to_string(o.status) + ", expected " +
                       std::to_string(*c.exit_status));
  }
  if (o.peak_mib > c.memory_mib * scale) {
    failures.push_back("peak memory " + std::to_string(o.peak_mib) + " MiB over the limit of " +
                       std::to_string(c.memory_mib * scale) + " MiB");
  }
  expect_in_order(c.stderr_has, stderr_text, "stderr", failures);
  expect_in_order(c.stdout_has, stdout_text, "stdout", failures);
  for (const std::string& w : c.stderr_lacks) {
    if (stderr_text.find(w) != std::string::npos) failures.push_back("stderr contains: " + w);
  }
  for (const std::string& w : c.stdout_lacks) {
    if (stdout_text.find(w) != std::string::npos) failures.push_back("stdout contains: " + w);
  }
  if (c.errors && count_errors(stderr_text) != *c.errors) {
    failures.push_back(std::to_string(count_errors(stderr_text)) + " error lines, expected " +
                       std::to_string(*c.errors));
  }
  for (const std::string& command : c.after) {
    const Outcome a = run_limited(command, folder, folder / ".after-out", folder / ".after-err", 0);
    if (a.status != 0) {
      failures.push_back("after failed (" + std::to_string(a.status) + "): " + command + "\n" +
                         excerpt(read_file(folder / ".after-out") + read_file(folder / ".after-err")));
    }
  }
  if (!failures.empty()) {
    failures.push_back("stdout:\n" + excerpt(stdout_text));
    failures.push_back("stderr:\n" + excerpt(stderr_text));
  }
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  std::string slp, source, table;
  bool sanitized = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--slp" && i + 1 < argc)
      slp = argv[++i];
    else if (arg == "--source" && i + 1 < argc)
      source = argv[++i];
    else if (arg == "--sanitized")
      sanitized = true;
    else
      table = arg;
  }
  if (slp.empty() || source.empty() || table.empty()) {
    std::cerr << "usage: hostile_runner --slp SLP --source DIR [--sanitized] TABLE.cases\n";
    return 2;
  }
  // Sanitizers multiply time (about 2-5x) and resident memory (shadow, quarantine).
  const double scale = sanitized ? 6.0 : 1.0;
  setenv("SLP", fs::absolute(slp).c_str(), 1);
  setenv("SOURCE", fs::absolute(source).c_str(), 1);
  setenv("DEFINITIONS", (fs::absolute(source) / "definitions").c_str(), 1);
  setenv("PROGRAMS", (fs::absolute(source) / "programs").c_str(), 1);
  setenv("RUNNER", fs::absolute(argv[0]).c_str(), 1);  // the runner's own test runs it on a table
  try {
    const std::vector<Case> cases = read_table(table);
    int failed = 0, skipped = 0;
    for (const Case& c : cases) {
      if (c.run.empty())
        throw std::runtime_error(table + ":" + std::to_string(c.line) + ": case without `run:`");
      if (sanitized && c.skip_sanitized) {
        std::cout << "skip (sanitizer build): " << c.name << "\n";
        ++skipped;
        continue;
      }
      char pattern[] = "/tmp/slp-hostile-XXXXXX";
      if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a temporary folder");
      const fs::path folder = pattern;
      std::cout << "case: " << c.name << "\n";
      const std::vector<std::string> failures = run_case(c, folder, scale);
      for (const std::string& f : failures) std::cout << "  FAIL " << f << "\n";
      if (!failures.empty()) ++failed;
      std::error_code ignored;
      fs::permissions(folder, fs::perms::owner_all, fs::perm_options::add, ignored);
      fs::remove_all(folder, ignored);
    }
    std::cout << cases.size() - skipped << " cases run, " << failed << " failed, " << skipped << " skipped\n";
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "hostile_runner: " << e.what() << "\n";
    return 2;
  }
}
