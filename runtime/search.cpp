// SEARCH: looking for a lost part by a pattern of points around a state (language.md, *SEARCH*;
// the points: search_pattern.hpp). Every point is an ordinary motion and every look an ordinary
// reading, so a search works on any cell the engine drives, the simulated one or the bus.

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "runtime/engine_impl.hpp"

namespace slp {

namespace {

// Whether every attribute the search reads of `sensor` is in its range in `reply`.
bool in_range(const SearchRequest& request, const Sensor& sensor, const SensorReply& reply) {
  for (const SearchReading& a : request.attributes) {
    if (a.sensor != &sensor) continue;
    const Attribute& attribute = a.sensor->attribute(a.attribute);
    const double value = reply.values[a.attribute];
    if (attribute.range && !(value >= attribute.range->low && value <= attribute.range->high)) return false;
  }
  return true;
}

// Where a find leaves the part: within the reach of the attributes' ranges (half the range's
// move), uniformly, so a variance of reach² / 3 (mm²); without ranges, within half a step.
double found_variance(const SearchRequest& request) {
  double reach = 0.0;
  for (const SearchReading& a : request.attributes) {
    const Attribute& attribute = a.sensor->attribute(a.attribute);
    if (!attribute.range) continue;
    const double half = 0.5 * (attribute.range->high - attribute.range->low);
    reach = std::max(reach, std::abs(a.sensor->size(a.attribute, half)));
  }
  if (!(reach > 0.0)) reach = 0.5 * request.step_mm;
  return reach * reach / 3.0;
}

// The fault of a search that visited every point without a find; `at` where the actuator stopped.
ServoError not_found(const Actuator& actuator, const State& state, const SearchRequest& request, int visited,
                     const Vector6& at) {
  return ServoError(
      ServoError::Kind::search_not_found,
      fmt::format("search of `{}` around `{}` in a {} within {:.6g} mm in steps of {:.6g} mm did "
                  "not find {} at any of its {} points; it stopped at ({:.6g}, {:.6g}, {:.6g}, "
                  "{:.6g}, {:.6g}, {:.6g})",
                  actuator.name(), state.name(), search_pattern_name(request.pattern), request.radius_mm,
                  request.step_mm, request.looked_for, visited, at[0], at[1], at[2], at[3], at[4], at[5]));
}

}  // namespace

SearchOutcome Engine::search(const Actuator& actuator, State& state, const SearchRequest& request) {
  return impl_->guarded(true, [&] {
    Impl& impl = *impl_;
    if (const auto problem = search_bounds_problem(request.radius_mm, request.step_mm)) {
      throw ServoError(ServoError::Kind::invalid_request, *problem);
    }
    std::vector<Eigen::Vector2d> points = search_points(request.pattern, request.radius_mm, request.step_mm);
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    Impl::StateSlot& state_slot = impl.state_slot(state);
    // The sensors to read at each point, each once (its attributes come from one reply).
    std::vector<const Impl::SensorSlot*> sensors;
    for (const SearchReading& a : request.attributes) {
      const Impl::SensorSlot* s = &impl.sensor_slot(*a.sensor);
      if (std::find(sensors.begin(), sensors.end(), s) == sensors.end()) sensors.push_back(s);
    }

    // The transfer to the state (its working copy while indexing), as MOVE TO does; watched by the
    // safety levels when there are some.
    const Pose X_state = state.current();
    const Eigen::Vector2d centre = X_state.translation().head<2>();
    if (request.remembering) {
      const std::vector<Eigen::Vector2d> finds(state_slot.search_finds.begin(),
                                               state_slot.search_finds.end());
      points = remembered_order(std::move(points), centre, finds, request.step_mm);
    }
    if (request.safety) {
      impl.tell(SimulationCall::working_at(actuator.name(), state.name()));
      GuardOutcome transfer;
      impl.guarded_transfer(slot, state_slot, X_state, *request.safety, transfer);
      impl.tell(SimulationCall::new_cycle(state.name()));
    } else {
      impl.transfer(slot, state_slot, X_state);
      impl.tell(SimulationCall::arrived(actuator.name(), state.name()));
    }

    // Whether the part is where the actuator stands: every attribute in range, then the UNTIL test
    // on the same replies.
    std::vector<SensorReply> replies(sensors.size());
    std::vector<SearchPointReading> point_readings(sensors.size());
    for (std::size_t i = 0; i < sensors.size(); ++i)
      point_readings[i] = {sensors[i]->definition, &replies[i]};
    const auto found_here = [&] {
      for (std::size_t i = 0; i < sensors.size(); ++i) {
        const Impl::SensorSlot* s = sensors[i];
        SensorReply& reply = replies[i];
        try {
          impl.read_checked(*s, reply);
        } catch (const DeviceError& e) {
          // A compound's part out of its range: the part is not in view here either.
          if (s->definition->is_compound() && e.fault().kind == DeviceFault::Kind::range) return false;
          throw;
        }
        if (!in_range(request, *s->definition, reply)) return false;
      }
      if (!request.until) return true;
      try {
        return request.until(point_readings);
      } catch (const DeviceError& e) {
        if (e.fault().kind == DeviceFault::Kind::range) return false;  // lost there too
        throw;
      }
    };

    const double variance = found_variance(request);

    int visited = 0;
    // Looks at the point the actuator stands at; found, the state is there (SHIFT by its offset).
    const auto look = [&](const Correction& offset) {
      if (request.safety) request.safety->stop();
      ++visited;
      if (!found_here()) return false;
      // Every search of the state remembers where it found the part, REMEMBERING or not.
      state_slot.search_finds.push_back(centre + offset.translation.head<2>());
      if (state_slot.search_finds.size() > search_memory_finds) state_slot.search_finds.pop_front();
      state.current() = finite_estimate(state, X_state + offset,
                                        fmt::format("the search's find at ({:.6g}, {:.6g}) mm from it",
                                                    offset.translation.x(), offset.translation.y()));
      slot.last_state = &state;
      slot.at_state = true;
      // The part is somewhere within the sensors' reach of this point: the state's levels start
      // again here, as uncertain as that (docs/model.md, "A wrong prior is found out").
      if (!offset.translation.isZero(0.0)) impl.restart_levels(state_slot, slot, variance);
      return true;
    };
    // The state itself is the first point of every search (the spiral's first, the raster's middle).
    if (look(Correction())) return SearchOutcome{visited, Correction()};
    for (const Eigen::Vector2d& point : points) {
      if (point.isZero(0.0)) continue;  // read on arrival
      const Correction offset(Eigen::Vector3d(point.x(), point.y(), 0.0), Eigen::Vector3d::Zero());
      const Pose X_point = X_state + offset;
      impl.command(slot, ActuatorRequest::move_to(slot.identity.address, {}, X_point,
                                                  ActuatorCommand::move_to_state_line));
      slot.X_world_actuator = X_point.transform();
      slot.at_state = false;
      if (look(offset)) return SearchOutcome{visited, offset};
    }
    throw not_found(actuator, state, request, visited, Pose::from_transform(slot.X_world_actuator).vector());
  });
}

}  // namespace slp
