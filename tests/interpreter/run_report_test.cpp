// What a run tells its user (run_report.hpp): the alarms as warnings and in the report.

#include "interpreter/run_report.hpp"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>

namespace slp {

namespace {

Alarm alarm_of(Alarm::Kind kind, const std::string& name, int component, int cycle, double value) {
  Alarm a;
  a.kind = kind;
  a.name = name;
  a.component = component;
  a.program_cycle = cycle;
  a.value = value;
  a.initial = 0.2;
  return a;
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE(
    "an alarm is printed the first time a noise crosses its level, and the report counts every crossing",
    "[run][alarms]") {
  std::ostringstream warnings;
  TraceWriter writer(nullptr, 1, warnings);
  std::vector<std::pair<std::uint64_t, Alarm>> alarms;
  const auto raise = [&](const Alarm& a) {
    writer.alarm(a);
    alarms.emplace_back(1, a);
  };
  // The force sensor's o estimate hovers about 5 x 0.2 and crosses it in cycles 2, 4 and 6; the
  // camera's x crosses once.
  raise(alarm_of(Alarm::Kind::sensor, "force", 3, 2, 1.31));
  raise(alarm_of(Alarm::Kind::sensor, "force", 3, 4, 1.05));
  raise(alarm_of(Alarm::Kind::sensor, "camera", 0, 5, 2.5));
  raise(alarm_of(Alarm::Kind::sensor, "force", 3, 6, 1.2));
  const std::string told = warnings.str();
  CHECK(count_of(told, "warning") == 2);
  CHECK(told.find(
            "slp run: warning: cycle 2: estimated noise of sensor `force` in o is 1.31, more than 5 times "
            "its initial value 0.2 (told once; the report counts every crossing)\n") == 0);
  CHECK(told.find("cycle 5: estimated noise of sensor `camera` in x") != std::string::npos);

  CHECK(alarm_report(alarms, false) ==
        "  4 alarms:\n"
        "    sensor `force` in o: 3 times, first in cycle 2\n"
        "    sensor `camera` in x: 1 time, first in cycle 5\n");
  alarms[0].first = alarms[1].first = 4;  // a study names the seed of the first crossing
  CHECK(alarm_report(alarms, true).find("sensor `force` in o: 3 times, first in cycle 2 of seed 4\n") !=
        std::string::npos);
  CHECK(alarm_report({}, false).empty());
}

}  // namespace slp
