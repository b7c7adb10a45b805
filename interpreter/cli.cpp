#include "interpreter/cli.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "interpreter/check_command.hpp"
#include "interpreter/config_command.hpp"
#include "interpreter/file_io.hpp"
#include "interpreter/interpreter.hpp"
#include "interpreter/repl.hpp"
#include "interpreter/seed_study.hpp"
#include "interpreter/signal_stop.hpp"
#include "interpreter/version.hpp"

namespace slp {

namespace {

void add_definition_options(CLI::App& command, DefinitionPaths& paths) {
  command.add_option("--task", paths.task, "Installed task file (overrides USE TASK)");
  command.add_option("--states", paths.states, "State parameter file (overrides USE STATES)");
  command.add_option("--positions", paths.positions, "Taught positions file (overrides USE POSITIONS)");
}

// The options of `slp run` (cli.md) that are not plain values.
struct RunArguments {
  std::string file;
  std::string weighting = "adaptive";
  std::string feedback;
  std::string estimator;
  std::string summary;
  std::string seeds;
};

void add_run_options(CLI::App& run, RunOptions& options, RunArguments& arguments) {
  run.add_option("file", arguments.file, "The program to run")->required();
  add_definition_options(run, options.definitions);
  run.add_option("--cycles", options.cycles, "Execute the whole program N times (default 1)")
      ->check(CLI::PositiveNumber);
  CLI::Option* seed = run.add_option("--seed", options.seed, "Simulation seed (default 1)");
  run.add_option("--seeds", arguments.seeds, "Run once per seed A..B (`A-B`) and summarise over them")
      ->excludes(seed);
  options.jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  run.add_option("--jobs", options.jobs, "With --seeds: seeds run at once (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  run.add_flag("--keep-going", options.keep_going,
               "With --seeds: a seed whose run fails is counted in the summary, and the study goes on");
  run.add_option("--weighting", arguments.weighting, "adaptive (default), thesis, unity or oracle")
      ->check(CLI::IsMember({"adaptive", "thesis", "unity", "oracle"}));
  run.add_option("--feedback", arguments.feedback,
                 "Long-term feedback: default, thesis or off (default: thesis with --weighting thesis, else "
                 "default)")
      ->check(CLI::IsMember({"default", "thesis", "off"}));
  run.add_option("--estimator", arguments.estimator,
                 "How adaptive weighting weights and re-estimates the noises: filter (default, the state "
                 "filter: docs/model.md), published (model.md §9) or history")
      ->check(CLI::IsMember({"history", "published", "filter"}));
  run.add_option("--iteration-limit", options.iteration_limit,
                 "Moves per servo, and rounds per WHILE (default 100)")
      ->check(CLI::NonNegativeNumber);
  run.add_option("--trace", options.trace, "Write one CSV row per servo cycle to FILE.csv");
  run.add_option("--summary", arguments.summary, "Print the run summary as one JSON object (`json`)")
      ->check(CLI::IsMember({"json"}));
  run.add_option("--learned", options.learned, "Write the learned model to FILE at the end of every cycle");
  run.add_flag("--resume", options.resume, "Start from the learned model of --learned");
  run.add_flag("--dry-run", options.dry_run,
               "Walk the program on a perfect simulated cell, printing each command");
  run.add_flag("--step", options.step, "Wait for Enter before each motion command");
  run.add_flag("--verbose", options.verbose, "Print every command and reply as it happens");
}

int run_subcommand(int argc, char** argv, StandardOutput& standard_output);

}  // namespace

int run_cli(int argc, char** argv) {
  // Every write to standard output is checked (a full disk, /dev/full): a failed one is an error
  // with its reason, and the status is not 0 (docs/commands.md).
  StandardOutput standard_output(std::cout);
  const int status = run_subcommand(argc, argv, standard_output);
  const std::string command = argc > 1 && argv[1][0] != '-' ? fmt::format("slp {}", argv[1]) : "slp";
  if (!standard_output.finish(std::cerr, command)) return status == 0 ? 2 : status;
  return status;
}

namespace {

int run_subcommand(int argc, char** argv, StandardOutput& standard_output) {
  CLI::App app{
      "SLP: sensor-level robot programming. A program says where an actuator goes and\n"
      "which sensor readings must hold when it arrives; the runtime infers the motion."};
  app.name("slp");
  app.set_version_flag("--version", std::string("slp ") + version);
  app.require_subcommand(0, 1);

  CheckOptions check;
  std::string check_format = "text";
  CLI::App* check_command =
      app.add_subcommand("check", "Parse programs and check them against their definitions; nothing moves");
  check_command->add_option("files", check.files, "Programs to check (`-` reads standard input)")->required();
  add_definition_options(*check_command, check.definitions);
  check_command->add_option("--format", check_format, "Diagnostics as text (default) or a JSON array")
      ->check(CLI::IsMember({"text", "json"}));
  check_command->add_flag("--verbose", check.verbose, "Print a one-line summary per file");

  RunOptions run;
  RunArguments run_arguments;
  CLI::App* run_command = app.add_subcommand("run", "Run a program on the simulated cell");
  add_run_options(*run_command, run, run_arguments);

  DefinitionPaths repl;
  CLI::App* repl_command = app.add_subcommand(
      "repl", "An interactive session on the simulated cell (reads a pipe to its end without prompts)");
  add_definition_options(*repl_command, repl);

  DefinitionPaths config;
  CLI::App* config_command = app.add_subcommand("config", "Print the system configuration");
  add_definition_options(*config_command, config);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 exits 0 for --help/--version and 105+ for usage errors; spec/cli.md wants 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  if (check_command->parsed()) {
    check.format = check_format == "json" ? DiagnosticFormat::json : DiagnosticFormat::text;
    // A compiler's trick: the trees of a large program are left to the operating system to
    // reclaim; freeing them node by node costs more than parsing (docs/performance.md).
    auto* results = new CheckResults;
    const int status = run_check(check, std::cout, std::cerr, *results);
    const bool written = standard_output.finish(std::cerr, "slp check");
    std::cerr.flush();
    std::_Exit(written || status != 0 ? status : 2);
  }
  if (run_command->parsed()) {
    run.weighting = *parse_weighting(run_arguments.weighting);
    if (!run_arguments.feedback.empty()) run.feedback = parse_feedback_mode(run_arguments.feedback);
    if (!run_arguments.estimator.empty()) {
      if (run.weighting != Weighting::adaptive) {
        std::cerr << "slp run: --estimator applies to --weighting adaptive only (thesis is the published "
                     "estimator; unity and oracle estimate nothing)\n";
        return 2;
      }
      run.estimator = *parse_estimator(run_arguments.estimator);
    }
    run.summary_json = run_arguments.summary == "json";
    if (run.resume && !run.learned) {
      std::cerr << "slp run: --resume needs --learned FILE (the model to start from)\n";
      return 2;
    }
    // From here a signal stops the run in order (docs/commands.md, *Signals*).
    const SignalStop signals;
    run.stop = &signals;
    if (!run_arguments.seeds.empty()) {
      const auto seeds = parse_seed_range(run_arguments.seeds);
      if (!seeds) {
        std::cerr << "slp run: --seeds takes A-B with A <= B (e.g. 1-200), not `" << run_arguments.seeds
                  << "`\n";
        return 2;
      }
      if (run.learned) {
        std::cerr
            << "slp run: --seeds cannot be combined with --learned (every seed would write the model)\n";
        return 2;
      }
      if (run.step) {
        std::cerr << "slp run: --seeds cannot be combined with --step (the seeds run at once, with no one to "
                     "confirm their motions)\n";
        return 2;
      }
      return run_seed_study(run_arguments.file, run, *seeds, std::cout, std::cerr);
    }
    Interpreter interpreter(run, std::cout, std::cerr, std::cin);
    return interpreter.run_file(run_arguments.file);
  }
  if (repl_command->parsed()) return run_repl(repl);
  if (config_command->parsed()) return run_config(config, std::cout, std::cerr);
  std::cout << app.help();
  return 0;
}

}  // namespace

}  // namespace slp
