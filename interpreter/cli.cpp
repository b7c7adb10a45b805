#include "interpreter/cli.hpp"

#include <CLI/CLI.hpp>

#include "interpreter/version.hpp"

namespace slp {

int run_cli(int argc, char** argv) {
  CLI::App app{"SLP: sensor-level robot programming. A program says where an actuator goes and\n"
               "which sensor readings must hold when it arrives; the runtime infers the motion."};
  app.name("slp");
  app.set_version_flag("--version", std::string("slp ") + version);
  app.require_subcommand(0, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 exits 0 for --help/--version and 105+ for usage errors; spec/cli.md wants 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  if (argc == 1) {
    std::cout << app.help();
    return 0;
  }
  return 0;
}

}  // namespace slp
