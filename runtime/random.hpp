#pragma once
// The run's one seeded generator (simulation.md "Randomness"): the same seed gives the same numbers
// bit for bit on the same build, whatever the standard library.

#include <cstdint>
#include <random>

namespace slp {

// std::mt19937_64 is fixed by the C++ standard to the bit; the distributions of <random> are not
// (std::normal_distribution differs between libraries), so the variates are drawn here by hand.
class Random {
 public:
  static constexpr std::uint64_t default_seed = 1;  // cli.md `--seed`

  explicit Random(std::uint64_t seed = default_seed) : engine_(seed) {}

  // The engine's next 64 raw bits.
  std::uint64_t bits() { return engine_(); }
  // Uniform in [0, 1): the top 53 bits as a fraction, so every value is exact.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal (mean 0, variance 1), Marsaglia's polar method; the second variate of each
  // pair is kept for the next call.
  double normal();
  // Normal with the given mean and variance (0 variance gives the mean and draws nothing).
  double normal(double mean, double variance);

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace slp
