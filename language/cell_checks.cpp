#include "language/cell_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "names/names.hpp"
#include "runtime/confidence.hpp"
#include "runtime/fusion.hpp"
#include "runtime/kalman_pair.hpp"
#include "runtime/noise.hpp"
#include "runtime/vector6.hpp"
#include "runtime/world_correction.hpp"

namespace slp {

// A sensor servoing an actuator needs their relationship (files.md, *Installed task file*).
void CellChecks::servo_pair(const Actuator& a, const Sensor& s, const Name& sensor_name) {
  if (task_->can_servo(a.name(), s.name())) return;
  if (s.is_static()) {
    error(sensor_name.range,
          fmt::format("static sensor `{}` has no `world {}` relationship, so it cannot servo `{}`", s.name(),
                      s.name(), a.name()));
  } else {
    error(
        sensor_name.range,
        fmt::format("sensor `{}` cannot servo actuator `{}`: the installed task has no `{} {}` relationship "
                    "(the pair is not applicable)",
                    s.name(), a.name(), a.name(), s.name()));
  }
}

// InstalledTask::can_servo, asked once per pair: the cell does not change during a check.
bool CellChecks::can_servo(const Actuator& a, const Sensor& s) {
  const auto [it, inserted] = can_servo_.try_emplace({&a, &s}, false);
  if (inserted) it->second = task_->can_servo(a.name(), s.name());
  return it->second;
}

// Two translating attributes (no turn) of one FEED-FORWARD correct along their directions `p`
// wherever the sensor is: when those are not orthogonal the cycle cannot tell the two errors
// apart (language.md, *FEED-FORWARD*). Turning attributes depend on the pose: the runtime checks.
void CellChecks::independent_attributes(const Sensor& s,
                                        const std::vector<FeedForwardComponent>& components) {
  const auto translating = [&](const FeedForwardComponent& c) -> const Attribute* {
    if (c.sensor.key != components.front().sensor.key) return nullptr;
    const auto index = attribute_index(s, c.attribute.key);
    if (!index) return nullptr;
    const Attribute& a = s.attribute(*index);
    return a.correction.q.isZero(0.0) && !a.correction.p.isZero(0.0) ? &a : nullptr;
  };
  for (auto c = components.begin(); c != components.end(); ++c) {
    const Attribute* later = translating(*c);
    if (!later) continue;
    for (auto before = components.begin(); before != c; ++before) {
      const Attribute* earlier = translating(*before);
      if (!earlier || earlier == later) continue;
      const Eigen::Vector3d& p = earlier->correction.p;
      const Eigen::Vector3d& q = later->correction.p;
      if (std::abs(p.dot(q)) <= 1e-9 * p.norm() * q.norm()) continue;
      Diagnostic d = make_error(
          c->range, fmt::format("`{}` and `{}` of sensor `{}` correct along directions that are not "
                                "independent, so one cycle cannot tell their errors apart; feed them "
                                "forward in two statements",
                                earlier->name, later->name, s.name()));
      d.notes.push_back(make_note(before->range, "the other attribute is here"));
      diagnostics_.push_back(std::move(d));
      break;
    }
  }
}

// The actuator a sensor is placed in the world through: the first it can servo.
const Actuator* CellChecks::carrier(const Sensor& s) {
  for (const Actuator& a : task_->actuators()) {
    if (can_servo(a, s)) return &a;
  }
  return nullptr;
}

// model.md §8, the check: a new (state, sensor) pair whose first gain is below 0.01 in a component
// the sensor measures would ignore the sensor there. The frames are taken at the state's taught
// pose, where the servo will read. Once per pair and component.
void CellChecks::pair_gain(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                           const SourceRange& where) {
  // The gains depend on the four alone: a pair checked before has given all its warnings.
  if (!gain_checked_.emplace(&a, &st, &s, attribute).second) return;
  const auto X_world_sensor = task_->sensor_to_world(a.name(), s.name(), st.taught().transform());
  if (!X_world_sensor) return;
  const std::size_t attributes[] = {attribute};
  const Vector6 H = measurement_matrix(s, attributes, *X_world_sensor, st.taught().translation());
  const Vector6 v = initial_measurement_noise(X_world_sensor->rotation(), s.noise(),
                                              s.is_static() ? Vector6::Zero() : a.initial_noise());
  for (const int i : ignored_components(st.system_noise(), v, H)) {
    const std::string key = fmt::format("{}/{}/{}", fold_case(st.name()), fold_case(s.name()), i);
    if (!warned_pairs_.insert(key).second) continue;
    const Vector6 K = initial_gain(st.system_noise(), v, H);
    diagnostics_.push_back(make_warning(
        where,
        fmt::format("the pair ({}, {}) starts with gain {:.3g} in component {} ({}), so the servo would "
                    "ignore the sensor there: the state's system noise in {} is {:.3g}; give it a "
                    "non-zero system noise",
                    st.name(), s.name(), K[i], component_names[static_cast<std::size_t>(i)],
                    correction_component_words[static_cast<std::size_t>(i)],
                    component_names[static_cast<std::size_t>(i)], st.system_noise()[i])));
  }
}

const ConditionPromise* CellChecks::pair_promise(const Actuator& a, const State& st, const Sensor& s,
                                                 std::size_t attribute) {
  const auto [it, inserted] = promises_.try_emplace({&a, &st, &s, attribute});
  if (inserted) {
    const auto X_world_sensor = task_->sensor_to_world(a.name(), s.name(), st.taught().transform());
    if (X_world_sensor) {
      it->second =
          condition_promise(s, attribute, a, *X_world_sensor, st.taught().translation(), st.tolerance());
    }
  }
  return it->second ? &*it->second : nullptr;
}

void CellChecks::masked_away(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                             const SourceRange& where) {
  const Attribute& attr = s.attribute(attribute);
  if (!attr.mask) return;
  const auto X_world_sensor = task_->sensor_to_world(a.name(), s.name(), st.taught().transform());
  if (!X_world_sensor) return;
  const Vector6 unit =
      world_correction(attr.correction, 1.0, *X_world_sensor, st.taught().translation()).vector();
  if (!slp::masked_away(attr, unit)) return;
  std::string along, kept;
  for (int i = 0; i < 6; ++i) {
    const std::string_view name = component_names[static_cast<std::size_t>(i)];
    if (std::abs(unit[i]) > 1e-9) along += fmt::format("{}{}", along.empty() ? "" : " ", name);
    if ((*attr.mask)[i] != 0.0) kept += fmt::format("{}{}", kept.empty() ? "" : " ", name);
  }
  error(where, fmt::format("the mask of `{} OF {}` leaves it nothing to correct at {}: there it corrects "
                           "in {}, and its mask keeps only {}",
                           attr.name, s.name(), st.name(), along, kept));
}

void CellChecks::shared_direction(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                                  const SourceRange& where, const void* statement) {
  const ConditionPromise* promise = pair_promise(a, st, s, attribute);
  if (!promise) return;
  const ConditionPromise& p = *promise;
  std::vector<Servoed>& servoed = servoed_[&st];
  for (const Servoed& before : servoed) {
    if (before.sensor == &s || before.translating != p.translating) continue;
    if (before.statement == statement) continue;  // one statement: fused
    if (!parallel_corrections(before.unit, p.unit)) continue;
    Diagnostic d = make_warning(
        where,
        fmt::format("`{}` of sensor `{}` measures the same direction of {} as `{}` of sensor `{}` in an "
                    "earlier statement: two statements learn the state's one estimate twice; put "
                    "both conditions in one ACHIEVING to fuse them",
                    s.attribute(attribute).name, s.name(), st.name(),
                    before.sensor->attribute(before.attribute).name, before.sensor->name()));
    d.notes.push_back(make_note(before.where, "the earlier condition is here"));
    diagnostics_.push_back(std::move(d));
    return;
  }
  // Kept: the first condition on (a, s, attribute), and the first of another statement than its.
  const Servoed* first = nullptr;
  for (const Servoed& before : servoed) {
    if (before.actuator != &a || before.sensor != &s || before.attribute != attribute) continue;
    if (first && before.statement != first->statement) return;  // both kept already
    if (!first) first = &before;
  }
  if (first && first->statement == statement) return;
  servoed.push_back({&a, &s, attribute, p.unit, p.translating, where, statement});
}

void CellChecks::promise(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                         const SourceRange& where, bool moves, double confidence,
                         std::span<const StatementCondition> statement) {
  const ConditionPromise* promise = pair_promise(a, st, s, attribute);
  if (!promise) return;
  const ConditionPromise& p = *promise;
  // The statement's other conditions on the same direction fuse with this one.
  std::vector<ConditionPromise> group{p};
  std::vector<int> sources{0};
  std::vector<const Sensor*> sensors{&s};
  std::string fused_with;
  for (const StatementCondition& other : statement) {
    if (!other.sensor || (other.sensor == &s && other.attribute == attribute)) continue;
    if (!can_servo(a, *other.sensor)) continue;
    const ConditionPromise* other_promise = pair_promise(a, st, *other.sensor, other.attribute);
    if (!other_promise) continue;
    const ConditionPromise& q = *other_promise;
    if (q.translating != p.translating || !parallel_corrections(q.unit, p.unit)) continue;
    const auto known = std::find(sensors.begin(), sensors.end(), other.sensor);
    sources.push_back(static_cast<int>(known - sensors.begin()));
    if (known == sensors.end()) sensors.push_back(other.sensor);
    group.push_back(q);
    fused_with +=
        fmt::format("{}`{}`", fused_with.empty() ? "" : ", ", other.sensor->attribute(other.attribute).name);
  }
  const double reading_variance = fused_reading_variance(group, sources, 0);
  if (!promise_checked_.emplace(&a, &st, &s, attribute * 2 + (moves ? 1 : 0), confidence, reading_variance)
           .second)
    return;
  if (!(p.tolerance > 0.0) || std::isinf(p.tolerance)) return;
  const double readings = fixed_sample_readings(reading_variance, p.tolerance, confidence);
  const int limit = iteration_limit_;
  const std::string pair = fmt::format("({}, {})", st.name(), s.name());
  const std::string attribute_name = s.attribute(attribute).name;
  if (readings > limit + 1) {
    const std::string noise =
        fused_with.empty()
            ? fmt::format("one reading's noise is {:.3g} (standard deviation)", std::sqrt(reading_variance))
            : fmt::format(
                  "one iteration's readings, fused with {}, have a noise of {:.3g} (standard deviation)",
                  fused_with, std::sqrt(reading_variance));
    diagnostics_.push_back(make_warning(
        where, fmt::format("the pair {} cannot confirm `{}` within {}'s tolerance {:.3g} with {:g} % "
                           "confidence in the {} readings the iteration limit allows: {}, so it would "
                           "take about {:.0f} (the servo will stop at the limit with a confidence alarm)",
                           pair, attribute_name, st.name(), p.tolerance, 100 * confidence, limit + 1, noise,
                           std::ceil(readings))));
  }
  const double landed = within_probability(0.0, std::sqrt(p.landing_variance), p.tolerance);
  if (moves && landed < confidence) {
    diagnostics_.push_back(make_warning(
        where, fmt::format("the pair {} cannot hold `{}` within {}'s tolerance {:.3g} with {:g} % "
                           "confidence: actuator `{}` lands with a standard deviation of {:.3g} along it "
                           "(its repeatability and resolution), so at best {:.0f} % of its moves end "
                           "within; the servo confirms by reading and moves again where it must, and "
                           "may stop at the limit with a confidence alarm",
                           pair, attribute_name, st.name(), p.tolerance, 100 * confidence, a.name(),
                           std::sqrt(p.landing_variance), std::floor(100 * landed))));
  }
}

}  // namespace slp
