// A participant that tries to command an actuator and read a sensor of a cell (tests/bus, the
// secured cell): an emergency stop to the actuator at address 80 and a reading of the sensor at
// address 83, activation 20. Prints what came back and exits 0 when both were answered, 3 when
// neither was, 1 otherwise.
//   bus_intruder DOMAIN PARTITION [SECURITY_FOLDER]
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "bus/dds_cell.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bus_intruder DOMAIN PARTITION [SECURITY_FOLDER]\n");
    return 2;
  }
  slp::BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(argv[1]));
  options.partition = argv[2];
  if (argc > 3) options.security = argv[3];
  options.limits.reading_s = 3.0;
  options.limits.command_s = 3.0;
  try {
    slp::DdsCell cell(options);
    const int code =
        cell.command(slp::ActuatorRequest::simple(80, slp::ActuatorCommand::emergency_stop)).code;
    const int terminator = cell.read(slp::SensorRequest{83, 20}).terminator;
    std::printf("emergency stop: %d (%s)\nreading: %d (%s)\n", code,
                std::string(slp::describe_device_code(code)).c_str(), terminator,
                std::string(slp::describe_device_code(terminator)).c_str());
    const bool stopped = code == slp::device_success, read = terminator == slp::device_success;
    return stopped && read ? 0 : !stopped && !read ? 3 : 1;
  } catch (const std::exception& e) {
    std::printf("bus_intruder: %s\n", e.what());
    return 1;
  }
}
