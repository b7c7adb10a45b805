#include "language/signal_stop.hpp"

#include <fmt/format.h>

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>

namespace slp {

namespace {

constexpr std::array<int, 3> stop_signals = {SIGINT, SIGTERM, SIGHUP};

// What the handler records: the only state a signal handler may touch (lock-free atomics are
// async-signal-safe). Process-wide because a signal is; worker threads of `--seeds` read it too.
std::atomic<int> first_signal{0};
std::atomic<int> signals_received{0};
static_assert(std::atomic<int>::is_always_lock_free);

// The handlers that were there before SignalStop installed its own.
std::array<struct sigaction, stop_signals.size()> previous_actions;

extern "C" void record_stop_signal(int signal) { SignalStop::record(signal); }

sigset_t stop_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : stop_signals) sigaddset(&set, s);
  return set;
}

}  // namespace

SignalStop::SignalStop() {
  clear();
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  action.sa_mask = stop_signal_set();  // one handler at a time
  action.sa_flags = 0;                 // no SA_RESTART: a blocking read returns EINTR
  for (std::size_t i = 0; i < stop_signals.size(); ++i) {
    sigaction(stop_signals[i], &action, &previous_actions[i]);
  }
}

SignalStop::~SignalStop() {
  for (std::size_t i = 0; i < stop_signals.size(); ++i) {
    sigaction(stop_signals[i], &previous_actions[i], nullptr);
  }
}

int SignalStop::requested() const noexcept { return first_signal.load(std::memory_order_relaxed); }

bool SignalStop::emergency() const noexcept { return signals_received.load(std::memory_order_relaxed) >= 2; }

std::string SignalStop::reason() const { return fmt::format("interrupted by {}", signal_name(requested())); }

void SignalStop::clear() noexcept {
  first_signal.store(0);
  signals_received.store(0);
}

void SignalStop::record(int signal) noexcept {
  int none = 0;
  first_signal.compare_exchange_strong(none, signal);  // the first names the stop and its status
  signals_received.fetch_add(1);
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return fmt::format("signal {}", signal);
  }
}

LineRead read_line_until_stop(int fd, std::string& line) {
  line.clear();
  const sigset_t stops = stop_signal_set();
  sigset_t caller;
  pthread_sigmask(SIG_BLOCK, &stops, &caller);
  sigset_t waiting = caller;  // the mask while waiting: the caller's, with the stop signals let in
  for (const int s : stop_signals) sigdelset(&waiting, s);
  LineRead result = LineRead::end;
  for (;;) {
    // Checked with the signals blocked: one that comes after this interrupts ppoll.
    if (first_signal.load() != 0) {
      result = LineRead::stopped;
      break;
    }
    pollfd wanted{fd, POLLIN, 0};
    if (ppoll(&wanted, 1, nullptr, &waiting) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    char c = 0;
    const ssize_t got = read(fd, &c, 1);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      break;
    }
    if (got == 0) {
      if (!line.empty()) result = LineRead::line;
      break;
    }
    if (c == '\n') {
      result = LineRead::line;
      break;
    }
    line += c;
  }
  pthread_sigmask(SIG_SETMASK, &caller, nullptr);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return result;
}

}  // namespace slp
