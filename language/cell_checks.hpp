#pragma once
// What the cell's physics says of a checked program (model.md): which sensor can servo which
// actuator, the actuator a sensor is placed in the world through, the first gain of each new
// (state, sensor) pair (a servo that would ignore the sensor), whether a condition's tolerance can
// be confirmed (the stop by confidence), and whether the attributes of one FEED-FORWARD can be
// told apart. The checks' walk (language/name_check.cpp) asks it where the
// program names a pair; its answers are cached for the check (the cell does not change during one).

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "language/name_resolver.hpp"
#include "runtime/confidence.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp {

class CellChecks {
 public:
  // `task` is the task in force (the checks ask only when there is one); diagnostics are appended
  // to `diagnostics`; attribute indices are the resolver's.
  CellChecks(const InstalledTask* task, std::vector<Diagnostic>& diagnostics, NameResolver& names)
      : task_(task), diagnostics_(diagnostics), names_(names) {}

  // InstalledTask::can_servo, asked once per pair.
  bool can_servo(const Actuator& a, const Sensor& s);
  // A sensor servoing an actuator needs their relationship (files.md, *Installed task file*): the
  // error at `sensor_name` when the task has none.
  void servo_pair(const Actuator& a, const Sensor& s, const Name& sensor_name);
  // The actuator a sensor is placed in the world through: the first it can servo; null if none.
  const Actuator* carrier(const Sensor& s);
  // model.md §8, the check: a new (state, sensor) pair whose first gain is below 0.01 in a
  // component the sensor measures would ignore the sensor there; a warning at `where`, once per
  // pair and component.
  void pair_gain(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                 const SourceRange& where);
  // Two translating attributes of one FEED-FORWARD along directions that are not orthogonal: an
  // error at the later one (language.md, *FEED-FORWARD*).
  void independent_attributes(const Sensor& s, const std::vector<FeedForwardComponent>& components);
  // docs/model.md, "Stopping by confidence": a condition whose tolerance the sensor's noise cannot
  // confirm within the iteration limit at the confidence asked, or, for a servo that moves the
  // actuator (`moves`), that the actuator's own landing leaves short of it: a warning at `where`,
  // once per pair and attribute.
  // `confidence` is the statement's (`WITH c % CONFIDENCE`), or the default. `statement`: the
  // statement's conditions (its own among them); those of other sensors or attributes that measure
  // the same direction are fused with it (docs/model.md, "Several sensors on one state"), so the
  // readings it needs are the group's.
  struct StatementCondition {
    const Sensor* sensor = nullptr;
    std::size_t attribute = 0;
  };
  void promise(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
               const SourceRange& where, bool moves, double confidence,
               std::span<const StatementCondition> statement = {});
  // docs/definitions.md, `mask`: a condition whose attribute's mask keeps nothing of what it
  // corrects at the state's taught pose has nothing to correct: an error at `where`.
  void masked_away(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                   const SourceRange& where);
  // docs/language.md, "Several sensors on one state": a servo condition at `st` along the same
  // direction as an earlier statement's condition of another sensor at that state learns the one
  // estimate a second time (fusing is within one statement): a warning at `where`, with a note at
  // the first. Once per pair of places.
  // `statement` tells the statements apart (the conditions of one are fused, not warned).
  void shared_direction(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                        const SourceRange& where, const void* statement);

 private:
  void error(const SourceRange& range, std::string message) {
    diagnostics_.push_back(make_error(range, std::move(message)));
  }
  std::optional<std::size_t> attribute_index(const Sensor& s, const std::string& key) {
    return names_.attribute_index(s, key);
  }
  // condition_promise at the state's taught pose, once per (actuator, state, sensor, attribute): a
  // large program names the same few pairs thousands of times. Null where the task cannot place
  // the sensor in the world.
  const ConditionPromise* pair_promise(const Actuator& a, const State& st, const Sensor& s,
                                       std::size_t attribute);

  static constexpr std::string_view correction_component_words[] = {
      "along x", "along y", "along z", "the turn about x", "the turn about y", "the turn about z"};

  const InstalledTask* task_;
  std::vector<Diagnostic>& diagnostics_;
  NameResolver& names_;
  std::map<std::pair<const Actuator*, const Sensor*>, bool> can_servo_;
  std::set<std::tuple<const Actuator*, const State*, const Sensor*, std::size_t>> gain_checked_;
  std::set<std::string> warned_pairs_;
  std::set<std::tuple<const Actuator*, const State*, const Sensor*, std::size_t, double, double>>
      promise_checked_;        // and the reading variance (fused: the group's)
  int iteration_limit_ = 100;  // slp check knows only the default
  std::map<std::tuple<const Actuator*, const State*, const Sensor*, std::size_t>,
           std::optional<ConditionPromise>>
      promises_;
  struct Servoed {  // a condition of a statement before, for shared_direction
    const Actuator* actuator;
    const Sensor* sensor;
    std::size_t attribute;
    Vector6 unit;
    bool translating;
    SourceRange where;
    const void* statement;
  };
  // Per state, in the order the statements name them. Of the conditions on one (actuator, sensor,
  // attribute), which all measure one direction, only the first and the first of another
  // statement than its can be the earlier condition shared_direction names (it skips those of
  // the statement it checks), so no more are kept: the list stays short however long the program.
  std::map<const State*, std::vector<Servoed>> servoed_;
};

}  // namespace slp
