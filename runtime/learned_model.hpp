#pragma once
// The learned model (model.md §13, files.md "Learned-model file"): everything a run has learned, as
// a human-readable, versioned text file written so that a crash at any moment leaves either the
// previous or the new model, never a torn one. The format is described in docs/model.md, "The
// servo engine".

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/installed_task.hpp"
#include "runtime/kalman_pair.hpp"
#include "runtime/long_term_feedback.hpp"
#include "runtime/pose.hpp"
#include "runtime/state.hpp"
#include "runtime/state_filter.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// The number on the file's first line, as written. Format 3 and 2 files are still read: they hold no
// state-filter channels (a resumed run starts its channels afresh from the saved noises), and
// format 2's pair lines end in the statistics of the history estimator (removed), which are
// checked and discarded. A file with another number is rejected.
inline constexpr int learned_model_format = 4;
inline constexpr int learned_model_previous_format = 2;  // and 3, the same without the channels

// What the reader accepts (docs/model.md, "The learned-model file"): every number finite and at
// most learned_model_limit in magnitude (far beyond any cell, and small enough that nothing derived
// from it overflows), the pairs' and states' cycle counts at most learned_model_max_cycles, the
// program cycles at most learned_model_max_program_cycles (a 64-bit count that cannot wrap).
inline constexpr double learned_model_limit = 1e15;
inline constexpr int learned_model_max_cycles = 1'000'000'000;
inline constexpr std::int64_t learned_model_max_program_cycles = 1'000'000'000'000'000'000;

// A model file that cannot be written, read or used; the message names the file and the reason.
class LearnedModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LearnedModel {
  struct StateEntry {
    std::string name;
    Pose estimate;
    Vector6 noise = Vector6::Zero();  // the state's system-noise estimate (model.md §9.5)
    LongTermFeedbackState feedback;
  };
  struct PairEntry {
    std::string state;     // empty for an (actuator, sensor) pair
    std::string actuator;  // the pair's actuator (for a state pair: the last one that servoed)
    std::string sensor;
    KalmanPairState filter;
    int cycles = 0;
    // The state filter's channels (the default weighting and oracle), with the settings they were
    // learned under: a run with other settings starts its channels afresh.
    struct Channels {
      StateFilterSettings settings;
      std::vector<ChannelSnapshot> channels;
    };
    std::optional<Channels> channels;
  };
  struct NoiseEntry {
    std::string name;
    Vector6 noise = Vector6::Zero();
  };

  std::uint64_t task_fingerprint = 0;    // fingerprint(InstalledTask)
  std::uint64_t states_fingerprint = 0;  // fingerprint(StateTable)
  std::int64_t program_cycles = 0;  // program cycles completed when written, over every run resumed from it
  std::vector<StateEntry> states;
  std::vector<PairEntry> pairs;
  std::vector<NoiseEntry> sensors;    // sensor frame
  std::vector<NoiseEntry> actuators;  // world frame
};

// FNV-1a (64 bits) of a canonical text of the definitions: for a task every sensor (name,
// mounting, address, activation, attributes with corrections, ranges and met-bands, noise), every
// actuator and every relationship; for a state set every state's name, departure, system noise
// and tolerance (not the taught values: the model holds the estimates). Size functions are code
// and are not part of it.
std::uint64_t fingerprint(const InstalledTask& task);
std::uint64_t fingerprint(const StateTable& states);

// The text of a model and back. parse throws LearnedModelError naming `source` and the line.
std::string format_learned_model(const LearnedModel& model);
LearnedModel parse_learned_model(std::string_view text, std::string_view source);

// Write to `TARGET.tmp-PID` beside the file `path` ends at (through symlinks: the link stays a link),
// with the mode of the file it replaces, fsync it, rename it over the target, fsync the folder.
// Throws LearnedModelError (the previous file is then untouched), also when the target exists and
// is not a regular file (a device is never renamed over). Callable outside a signal handler only.
void write_learned_model_file(const std::filesystem::path& path, const LearnedModel& model);

// A run's hold on the model file it writes, from before its first motion to its end (docs/commands.md,
// `--learned`): two runs writing one model would each replace the other's learning. Taking it checks
// what writing will need (the target, through symlinks, is a regular file or none yet; its folder
// exists and takes new files), locks `TARGET.lock` (flock; the file stays, empty, beside the model)
// without waiting, and then removes the temporaries of writers that were killed: `TARGET.tmp-PID`
// files whose process is gone, or older than ten minutes (a write takes milliseconds; under the
// lock nobody else is writing one).
class LearnedModelLock {
 public:
  // Throws LearnedModelError with the reason (not naming `path`) when another process holds the
  // lock or the checks fail; nothing has been changed then.
  explicit LearnedModelLock(const std::filesystem::path& path);
  ~LearnedModelLock();
  LearnedModelLock(const LearnedModelLock&) = delete;
  LearnedModelLock& operator=(const LearnedModelLock&) = delete;

  const std::filesystem::path& target() const { return target_; }  // absolute, symlinks followed
  int removed_temporaries() const { return removed_; }

 private:
  std::filesystem::path target_;
  int fd_ = -1;
  int removed_ = 0;
};
// Read and parse; throws LearnedModelError when the file cannot be read or does not parse.
LearnedModel read_learned_model_file(const std::filesystem::path& path);

// Throws LearnedModelError ("... was learned with another installed task ...") when the model's
// fingerprints differ from the given ones.
void check_learned_model_fits(const LearnedModel& model, std::uint64_t task_fingerprint,
                              std::uint64_t states_fingerprint, std::string_view source);

}  // namespace slp
