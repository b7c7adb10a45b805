#pragma once
// A cell whose slaves answer on the bus (docs/devices.md): the runtime's Devices over DDS, and the
// simulator's side channel to a simulated cell served by `slp slave` in another process. Each
// call is one request and one reply, matched by address and `seq`, within the time limit of its
// command class; no reply in time is answered with device_code::no_reply, which the engine reports
// as a device fault (runtime/device.hpp). No call waits longer than its limit.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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

  // ---- SimulationControl (simulation_control.hpp): the call travels to the slave, whose cell
  // carries it out. A call the slave refuses (a name it does not know) throws std::invalid_argument
  // with its words; a call with no reply in time throws std::runtime_error naming the call, the
  // limit and the bus, except `time`, which then answers the time the slave last told (asked for
  // reports after a fault too).
  SimulationAnswer call(const SimulationCall& call) override;
  // The slave builds its simulated cell afresh with this seed (call before anything else), and
  // holds it for this run (docs/devices.md, "One run at a time") until the run releases it (this
  // cell's end) or loses liveliness. A cell another run holds refuses: std::invalid_argument with
  // the slave's words, which name the holder.
  void start(std::uint64_t seed);

  // The first contact (docs/devices.md, "Discovery"), before the first request: waits until the
  // readers and writers of the cell's slaves are discovered on one of the pairs a run begins with
  // (the actuators' when `actuators`, the sensors' when `sensors`, the side channel's when
  // `simulated`), at most `seconds`. When none is within half of it, this cell leaves the bus and
  // joins it afresh (a new participant), once, and waits the rest: a discovery lost under load is
  // not repeated by the participants that lost it.
  struct Discovery {
    bool rejoined = false;  // joined afresh once
    // Every pair, when none was discovered even afresh: "the actuators' commands", ...
    std::vector<std::string> undiscovered;
  };
  Discovery discover(double seconds, bool actuators, bool sensors, bool simulated);

  // Who holds the simulated cell, as its slave says (nothing held: `held` false).
  struct Hold {
    bool held = false;
    bool alive = false;  // the holder's writers alive: false for a hold gone stale
    double seconds = 0;  // how long it has been held
    std::string holder;  // the holder's own words: its host and process id (its sender's text)
  };
  // `slave`: a real cell's slave, by its words as it announces itself (DeviceEntry::slave, a hold
  // entry); empty: the simulated cell.
  Hold hold(const std::string& slave = {});
  // Breaks the hold, whoever holds it (an operator's `slp devices --break-hold`): what was held.
  Hold break_hold(const std::string& slave = {});
  // Takes the hold of a real cell's slave (its words as it announces itself) for this run, until the
  // run releases it (this cell's end) or loses liveliness, as `start` takes a simulated cell's. A
  // slave another run holds refuses: std::invalid_argument with the slave's words, naming the holder.
  void take_hold(const std::string& slave);

  // A streamed sensor's own maximum age, instead of the limits' max_age_s (any number of sensors).
  void set_max_age(int address, int activation, double seconds);
  // The installed task's sensors (address, activation): only their streamed samples are kept; a
  // sample of another sensor is counted and told once (on_refused_samples), never read. Without
  // this, every sensor streamed is kept.
  void expect_sensors(const std::vector<std::pair<int, int>>& sensors);

  // Streamed samples refused on arrival so far (devices.md, "Streamed sensors"): stamped in the
  // future beyond the clock tolerance, or before the run began by more than the maximum age.
  std::uint64_t refused_samples() const;
  // Called at the first refused sample of each sensor and kind, with the sensor's address and
  // activation and how the sample was stamped ("stamped 9.22e+09 s ahead of the run's clock ...").
  using RefusedSamples = std::function<void(int address, int activation, const std::string& how)>;
  void on_refused_samples(RefusedSamples alarm);

  // Replies dropped so far: late, duplicate, or not this client's (devices.md, `seq` matching).
  std::uint64_t dropped_replies() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slp
