#pragma once
// What a run did, kept in memory for the report page (`slp run --report`, interpreter/
// report_page.hpp): every servo cycle's figures, every alarm and every event, in order. The run's
// outputs (run_outputs.hpp) make one when a page is asked for and let the engine and the
// evaluator tell it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "language/run_events.hpp"
#include "runtime/engine.hpp"

namespace slp {

// A pair of the history: its state (or the actuator of an (actuator, sensor) pair), its sensor and
// the state's tolerance (mm, deg; none for an actuator's pair).
struct HistoryPair {
  std::string state;
  std::string sensor;
  std::optional<Vector6> tolerance;
};

// Six figures as the page draws them: floats, a half of doubles' memory for runs of many servos.
using Figures = Eigen::Matrix<float, 6, 1>;

// One servo cycle of a pair (a row of the trace), what the page draws of it.
struct ServoRow {
  std::uint32_t pair = 0;  // RunHistory::pairs()[pair]
  int cycle = 0;           // the program cycle
  int pair_cycle = 0;      // 1 for the pair's first servo
  int iterations = 0;      // moves
  int readings = 0;
  double servo_time_s = 0.0;
  Figures gain = Figures::Zero();
  Figures measurement_noise = Figures::Zero();  // v (mm², deg²)
  Figures system_noise = Figures::Zero();       // u (mm², deg²)
  std::optional<Figures> error;                 // simulation: the true remaining error (mm, deg)
  std::optional<Figures> sd;  // the state filter's: its uncertainty (mm, deg), NaN unmeasured
  // A fused servo's: the pair's share of the fused estimate per component (0 to 1, the trace's
  // share_c), NaN where its group measures nothing.
  std::optional<Figures> share;
  std::optional<double> confidence;
  std::optional<double> time_s;  // simulated time at the servo's end; none on devices
  std::size_t site = 0;          // its statement: RunHistory::sites()[site] (empty when unknown)
};

class RunHistory final : public EngineObserver, public EventSink {
 public:
  // `events` false: the history keeps the rows and alarms but no event (a study's page draws the
  // first seed's events only).
  explicit RunHistory(std::uint64_t seed, bool events = true) : seed_(seed), keeps_events_(events) {}

  void servo_cycle(const ServoRecord& record) override { servo_cycle(record, std::nullopt, {}); }
  // The servo's row, ended at simulated time `time_s`, of the statement at `site` (`p.slp:4:1`).
  void servo_cycle(const ServoRecord& record, std::optional<double> time_s, const std::string& site);
  void alarm(const Alarm& alarm) override;
  // Every event but a servo's end, which its row holds (the page draws it from there).
  void event(const RunEvent& event) override;
  bool keeps_events() const override { return keeps_events_; }

  std::uint64_t seed() const { return seed_; }
  const std::vector<ServoRow>& rows() const { return rows_; }
  const std::vector<HistoryPair>& pairs() const { return pairs_; }
  const HistoryPair& pair(const ServoRow& row) const { return pairs_[row.pair]; }
  const std::vector<Alarm>& alarms() const { return alarms_; }
  const std::vector<RunEvent>& events() const { return events_; }
  // The statements of the rows, each once in a row of them (the first is none, empty).
  const std::vector<std::string>& sites() const { return sites_; }

 private:
  std::uint64_t seed_;
  bool keeps_events_;
  std::vector<ServoRow> rows_;
  std::vector<HistoryPair> pairs_;
  std::vector<Alarm> alarms_;
  std::vector<RunEvent> events_;
  std::vector<std::string> sites_{std::string()};
  std::uint32_t last_pair_ = 0;  // the pair of the last row (the next is mostly the same)
  std::string empty_;
};

}  // namespace slp
