#pragma once
// The bus options of `slp run --devices dds`, `slp repl --devices dds`, `slp devices` and `slp
// slave` (docs/devices.md): a devices file (grammar/devices_file.hpp) and the options that override
// it, read as text and checked here so that a wrong one is told in slp's words.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bus/bus_options.hpp"

namespace CLI {
class App;
}

namespace slp {

struct BusArguments {
  std::string domain;
  std::string partition;
  std::string time_limit;
  std::string devices_file;
  std::string security;  // a participant's folder from tools/make-secure-cell (DDS Security)
  std::string max_age;   // seconds a streamed sensor's latest sample may be old
  bool network = false;
};

// Adds --devices-file, --domain, --partition, --time-limit, --network, --security and --max-age to
// `command`.
void add_bus_options(CLI::App& command, BusArguments& arguments);

// For `slp run` and `slp repl` without `--devices dds`: the error when a bus option is given
// anyway ("--domain is an option of the bus: ..."), which would otherwise be ignored while the run
// stays in process; empty when none is given. `who` is "the run" or "the session".
std::string bus_options_without_bus(const BusArguments& arguments, std::string_view who);

// What reading the options gave.
enum class BusArgumentsRead {
  ok,
  usage_error,  // `error` says which option takes what
  file_errors,  // the devices file has errors, printed on `err` (status 1)
  unreadable,   // the devices file cannot be read, printed on `err` (status 2)
};

// The bus as the devices file and then the options (which win) say, into `bus` (whose values are
// the defaults before). `--time-limit S` sets every class: a reading and a non-motion command S, a
// motion 5 S.
BusArgumentsRead read_bus_arguments(const BusArguments& arguments, BusOptions& bus, std::string& error,
                                    std::ostream& err);

// The files the bus options make a command read, as (what it is, path): the devices file, and the
// five files of the --security folder (which no output may overwrite: issue 23, item 8).
std::vector<std::pair<std::string, std::string>> bus_input_files(const BusArguments& arguments);

// The status a command returns for what read_bus_arguments gave (ok: 0).
int bus_arguments_status(BusArgumentsRead read);

}  // namespace slp
