#pragma once
// A cell whose slaves answer on the bus (docs/devices.md): the runtime's Devices over DDS, and the
// simulator's side channel to a simulated cell served by `slp slave` in another process. Each
// call is one request and one reply, matched by address and `seq`, within the time limit of its
// command class; no reply in time is answered with device_code::no_reply, which the engine reports
// as a device fault (runtime/device.hpp). No call waits longer than its limit.

#include <cstdint>
#include <memory>

#include "bus/bus_options.hpp"
#include "runtime/device.hpp"
#include "runtime/simulation_control.hpp"

namespace slp {

class DdsCell final : public Devices, public SimulationControl {
 public:
  // Joins the bus. Throws std::runtime_error when DDS refuses (a domain id out of range, say).
  explicit DdsCell(const BusOptions& options);
  ~DdsCell() override;
  DdsCell(const DdsCell&) = delete;
  DdsCell& operator=(const DdsCell&) = delete;

  // ---- Devices (device.hpp): allocation-free once connected.
  SensorReply read(const SensorRequest& request) override;
  ActuatorReply command(const ActuatorRequest& request) override;

  // ---- SimulationControl (simulation_control.hpp), to the slave's simulated cell. A call the
  // slave refuses (a name it does not know) throws std::invalid_argument with its words; a call
  // with no reply in time throws std::runtime_error naming the call, the limit and the bus.
  //
  // The slave builds its simulated cell afresh with this seed (call before anything else).
  void start(std::uint64_t seed);
  void working_at(std::string_view actuator, std::string_view state) override;
  void set_point(std::string_view sensor, std::string_view attribute, double value) override;
  void new_cycle(std::string_view state) override;
  void teach(std::string_view state, const Pose& X_taught) override;
  void index(std::string_view state, std::string_view index_state) override;
  void advance_working_copy(std::string_view state, std::string_view index_state) override;
  void end_indexing(std::string_view state) override;
  void simulate_measurement_noise(std::string_view sensor, const Vector6& variance) override;
  void simulate_system_noise(std::string_view state, const Vector6& variance, const Vector6& mean) override;
  void simulate_actuator_noise(std::string_view actuator, const Vector6& variance) override;
  void simulate_offset(std::string_view state, const Vector6& offset) override;
  void simulate_failure(std::string_view sensor, bool failed) override;
  Pose true_location(std::string_view state) const override;
  Pose true_pose(std::string_view actuator) const override;
  Vector6 true_error(std::string_view actuator, std::string_view state) const override;
  TrueNoise true_noise(std::string_view state, std::string_view sensor,
                       std::string_view actuator) const override;
  // Never throws: when the slave does not answer, the time it last told.
  double time_s() const override;
  void wait(double seconds) override;

  // Replies dropped so far: late, duplicate, or not this client's (devices.md, `seq` matching).
  std::uint64_t dropped_replies() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slp
