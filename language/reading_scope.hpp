#pragma once
// The readings of one statement (language.md, *Expressions*): within one statement every
// `attribute OF sensor` of one sensor comes from one reading. The first use of a sensor in the
// scope reads it (one request to its slave, every attribute in the reply); later uses in the same
// scope take their attribute from that reply, so attributes of one sensor are consistent with one
// another (one draw of the simulated cell's noise). The evaluator starts a new scope at every
// statement, before every evaluation of a WHILE's test and at every check of a guarded motion.

#include <cstddef>
#include <vector>

#include "runtime/device.hpp"
#include "runtime/sensor.hpp"

namespace slp {

class ReadingScope {
 public:
  // Room for `sensors` sensors (the installed task's): no allocation after construction.
  explicit ReadingScope(std::size_t sensors) { entries_.reserve(sensors); }

  // The reading of `sensor` in this scope: the one kept, else `read(reply)`'s, kept for the rest
  // of the scope. A `read` that throws keeps nothing (the next use reads again).
  template <class Read>
  const SensorReply& reading(const Sensor& sensor, Read&& read) {
    for (const Entry& entry : entries_) {
      if (entry.sensor == &sensor) return entry.reply;
    }
    Entry& entry = entries_.emplace_back();
    entry.sensor = &sensor;
    try {
      read(entry.reply);
    } catch (...) {
      entries_.pop_back();
      throw;
    }
    return entry.reply;
  }

  // Makes `reply` the reading of `sensor` in this scope, unless it already has one: a reading made
  // for the statement outside the evaluator (a SEARCH's point) serves its expressions too.
  void seed(const Sensor& sensor, const SensorReply& reply) {
    for (const Entry& entry : entries_) {
      if (entry.sensor == &sensor) return;
    }
    Entry& entry = entries_.emplace_back();
    entry.sensor = &sensor;
    entry.reply = reply;
  }

  // A new scope: the next use of every sensor reads it again.
  void clear() { entries_.clear(); }
  // How many sensors have been read in this scope.
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    const Sensor* sensor = nullptr;
    SensorReply reply;
  };
  std::vector<Entry> entries_;  // a few: the sensors one statement names
};

}  // namespace slp
