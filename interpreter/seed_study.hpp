#pragma once
// `slp run --seeds A-B` (cli.md): the same program once per seed, in one process, with the summary
// aggregated over the seeds and the trace rows tagged with their seed.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "language/session.hpp"

namespace slp {

struct SeedRange {
  std::uint64_t first = 1;
  std::uint64_t last = 1;
};

// The most seeds one study runs (a million runs of a program is days of work already; beyond it a
// range such as 0-18446744073709551615 would not even be countable).
inline constexpr std::uint64_t max_study_seeds = 1'000'000;

// "A-B" with A <= B, or a single seed "A"; none when malformed.
std::optional<SeedRange> parse_seed_range(std::string_view text);

// Runs `path` once per seed of `seeds` (options.seed is ignored). Per pair the summary gives the
// iterations (mean and max over every cycle of every seed), the servo time, the final-error RMS
// and max per component over all cycles and seeds, the spread over seeds (the standard deviation
// of each seed's final-error RMS), and the mean over seeds of the final K, P, v, u. Seeds run on
// options.jobs threads at once, each on a session and a simulated cell of its own; the output is
// the same for any number of jobs. Returns the exit status; the lowest seed whose run fails ends the
// study (its errors are reported; only the first seed's PRINTs and warnings are shown).
int run_seed_study(const std::string& path, const RunOptions& options, SeedRange seeds, std::ostream& out,
                   std::ostream& err);

}  // namespace slp
