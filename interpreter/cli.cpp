#include "interpreter/cli.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include "interpreter/bus_arguments.hpp"
#include "interpreter/bus_cell.hpp"
#include "interpreter/check_command.hpp"
#include "interpreter/config_command.hpp"
#include "interpreter/define_command.hpp"
#include "interpreter/devices_command.hpp"
#include "interpreter/repl.hpp"
#include "interpreter/report_page.hpp"
#include "interpreter/run_report.hpp"
#include "interpreter/seed_study.hpp"
#include "interpreter/slave_command.hpp"
#include "interpreter/version.hpp"
#include "language/cell_record.hpp"
#include "language/file_io.hpp"
#include "language/session.hpp"
#include "language/signal_stop.hpp"
#include "lsp/server.hpp"
#include "names/names.hpp"
#include "runtime/confidence.hpp"

namespace slp {

namespace {

void add_definition_options(CLI::App& command, DefinitionPaths& paths) {
  command.add_option("--task", paths.task, "Installed task file (overrides USE TASK)");
  command.add_option("--states", paths.states, "State parameter file (overrides USE STATES)");
  command.add_option("--positions", paths.positions, "Taught positions file (overrides USE POSITIONS)");
}

// The options of `slp run` as written: every value is read as text and checked here, so that a
// wrong one is told in slp's words (`--cycles takes a whole number of at least 1, not `0``), not
// CLI11's.
struct RunArguments {
  std::string file;
  std::string cycles;
  std::string seed;
  std::string seeds;
  std::string jobs;
  std::string weighting = "adaptive";
  std::string feedback;
  std::string estimator;
  std::string iteration_limit;
  std::string confidence;
  std::string summary;
  std::string devices = "simulated";
  std::string replay;
  std::string replay_match;
  std::string trace_format;
  BusArguments bus;
  CLI::Option* jobs_option = nullptr;
  CLI::Option* keep_going_option = nullptr;
};

void add_run_options(CLI::App& run, RunOptions& options, RunArguments& arguments) {
  run.add_option("file", arguments.file, "The program to run (`-` reads standard input)")->required();
  add_definition_options(run, options.definitions);
  run.add_option("--cycles", arguments.cycles, "Execute the whole program N times (default 1)");
  run.add_option("--seed", arguments.seed, "Simulation seed, 0 to 18446744073709551615 (default 1)");
  run.add_option("--seeds", arguments.seeds, "Run once per seed A..B (`A-B`) and summarise over them");
  arguments.jobs_option = run.add_option(
      "--jobs", arguments.jobs, "With --seeds: seeds run at once, 1 to 256 (default: the number of cores)");
  arguments.keep_going_option =
      run.add_flag("--keep-going", options.keep_going,
                   "With --seeds: a seed whose run fails is counted in the summary, and the study goes on");
  run.add_option("--weighting", arguments.weighting, "adaptive (default), thesis, unity or oracle");
  run.add_option("--feedback", arguments.feedback,
                 "Long-term feedback: default, thesis or off (default: thesis with --weighting thesis, else "
                 "default)");
  run.add_option("--estimator", arguments.estimator,
                 "How adaptive weighting weights and re-estimates the noises: filter (default, the state "
                 "filter: docs/model.md) or published (model.md §9)");
  run.add_option("--iteration-limit", arguments.iteration_limit,
                 "Moves per servo, and rounds per WHILE (default 100)");
  run.add_option("--confidence", arguments.confidence,
                 "Percent: a servo stops when the remaining error is within tolerance with this confidence "
                 "(default 95; the state filter's weightings)");
  run.add_option("--trace", options.trace, "Write one CSV row per servo cycle to FILE.csv");
  run.add_option("--events", options.events, "Write one JSON line per event of the run to FILE.jsonl");
  run.add_option("--report", options.report_page,
                 "Write the run's report page to FILE.html at its end (plots; one file, nothing fetched)");
  run.add_option(
      "--trace-format", arguments.trace_format,
      "With --trace: long (default: a row per servo cycle) or wide (a row per moment, a column per pair "
      "and quantity, for plotting tools)");
  run.add_option("--mcap", options.mcap,
                 "Write the servo cycles to FILE.mcap, a topic per pair (Foxglove, PlotJuggler)");
  run.add_option("--record", options.record,
                 "Write every request the run sends its cell and every reply to FILE (for --replay)");
  run.add_option("--replay", arguments.replay,
                 "Answer the run from the record FILE of --record instead of a cell");
  run.add_option("--replay-match", arguments.replay_match,
                 "With --replay: exact (default: every request as recorded) or readings (the readings only)");
  run.add_option(
      "--summary", arguments.summary,
      "Print the run summary as one JSON object (`json`); the program's PRINTs go to standard error");
  run.add_option("--learned", options.learned, "Write the learned model to FILE at the end of every cycle");
  run.add_flag("--resume", options.resume, "Start from the learned model of --learned");
  run.add_flag(
      "--dry-run", options.dry_run,
      "Walk the program on the simulated cell without its SIMULATE statements, printing each command");
  run.add_flag("--step", options.step, "Wait for Enter before each motion command");
  run.add_flag("--verbose", options.verbose, "Print every command and reply as it happens");
  run.add_option("--devices", arguments.devices,
                 "simulated (default: the cell in this process) or dds (the slaves on the bus, `slp slave`)");
  add_bus_options(run, arguments.bus);
}

// A usage error of `command` (`slp run`): told on standard error; the exit status is 2.
int usage_error(std::string_view command, const std::string& message) {
  std::cerr << fmt::format("{}: error: {}\n", command, message);
  return 2;
}

// A whole number from `minimum` to `maximum` written as `text`, or none.
template <class Number>
std::optional<Number> whole_number(const std::string& text, Number minimum, Number maximum) {
  Number value{};
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end || value < minimum || value > maximum) {
    return std::nullopt;
  }
  return value;
}

// The value of a numeric option, or the usage error that says what it takes.
template <class Number>
bool read_number(const std::string& text, std::string_view option, Number minimum, Number maximum,
                 Number& value, std::string& error) {
  if (text.empty()) return true;  // not given: the default
  if (const auto number = whole_number<Number>(text, minimum, maximum)) {
    value = *number;
    return true;
  }
  error =
      std::is_same_v<Number, int> && maximum == std::numeric_limits<Number>::max()
          ? fmt::format("{} takes a whole number of at least {}, not `{}`", option, minimum, text)
          : fmt::format("{} takes a whole number from {} to {}, not `{}`", option, minimum, maximum, text);
  return false;
}

// A confidence in percent, more than 0 and less than 100, as a probability; or the usage error.
bool read_confidence(const std::string& text, std::string_view option, double& value, std::string& error) {
  if (text.empty()) return true;  // not given: the default
  char* end = nullptr;
  const double percent = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0' && askable_confidence_percent(percent)) {
    value = percent / 100.0;
    return true;
  }
  error =
      fmt::format("{} takes a percentage more than 0 and less than 100 (95: 95 %), not `{}`", option, text);
  return false;
}

// One of `choices`, or the usage error that lists them.
bool read_choice(const std::string& text, std::string_view option, const std::vector<std::string>& choices,
                 std::string& error) {
  if (std::find(choices.begin(), choices.end(), text) != choices.end()) return true;
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  }
  error = fmt::format("{} takes {}, not `{}`", option, list, text);
  return false;
}

// CLI11's message for a command line it refused, in slp's words (docs/commands.md): the usage
// error, with what the command's `--help` would have said.
std::string usage_message(const CLI::ParseError& e, const CLI::App& command) {
  const std::string what = e.what();
  const std::string help = fmt::format("`{} --help` lists the options",
                                       command.get_parent() ? "slp " + command.get_name() : "slp");
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // "The following argument(s) was/were not expected: c b a", in reverse order.
    const auto colon = what.find(": ");
    std::vector<std::string> extras;
    std::istringstream words(colon == std::string::npos ? what : what.substr(colon + 2));
    for (std::string word; words >> word;) extras.insert(extras.begin(), word);
    const auto option = std::find_if(extras.begin(), extras.end(),
                                     [](const std::string& w) { return w.size() > 1 && w[0] == '-'; });
    if (option != extras.end()) {
      const std::string given = option->substr(0, option->find('='));
      std::vector<std::string> names;
      for (const CLI::Option* o : command.get_options()) {
        for (const std::string& name : o->get_lnames()) names.push_back("--" + name);
      }
      const auto nearest = nearest_name(given, names);
      // `slp run`'s cycles are a command of the session (docs/repl.md).
      const std::string_view instead =
          command.get_name() == "repl" && given == "--cycles"
              ? "; in a session `:run N` runs the program `:load` loaded N cycles more"
              : "";
      return fmt::format("unknown option `{}`{}{}; {}", given,
                         nearest ? fmt::format(" (did you mean `{}`?)", *nearest) : "", instead, help);
    }
    std::string list;
    for (const std::string& word : extras) list += (list.empty() ? "" : " ") + word;
    return fmt::format("unexpected argument{} `{}`; {}", extras.size() == 1 ? "" : "s", list, help);
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    if (what.rfind("files ", 0) == 0)
      return "no program to check: `slp check FILE...` (`-` reads standard input)";
    if (what.rfind("file ", 0) == 0) return "no program to run: `slp run FILE` (`-` reads standard input)";
    if (what.rfind("kind ", 0) == 0)
      return "nothing to define: `slp define actuator|sensor|task|states PROGRAM|positions PROGRAM`";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) &&
      what.find("disallowed flag override") != std::string::npos) {
    // "verbose was given a disallowed flag override": `--verbose=3` (docs/commands.md).
    const std::string flag = what.substr(0, what.find(' '));
    return fmt::format("{}{} takes no value (a flag is on when it is given); {}",
                       flag.size() > 1 ? "--" : "-", flag, help);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    // "--cycles: 1 required TEXT missing"
    const std::string option = what.substr(0, what.find(':'));
    return fmt::format("{} needs a value; {}", option, help);
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e) &&
      what.find("too many inputs for a flag") != std::string::npos) {
    return fmt::format("{} takes no value; {}", what.substr(0, what.find(':')), help);
  }
  std::string message = what;
  if (!message.empty()) message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
  return fmt::format("{}; {}", message, help);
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

// --- The commands: each its options as written, the function that adds it to the command line
// and the one that runs it once the command line is read (as interpreter/define_command.hpp's).

struct CheckCommand {
  CheckOptions options;
  std::string format = "text";
};

CLI::App* add_check_command(CLI::App& app, CheckCommand& check) {
  CLI::App* command =
      app.add_subcommand("check", "Parse programs and check them against their definitions; nothing moves");
  command->add_option("files", check.options.files, "Programs to check (`-` reads standard input)")
      ->required();
  add_definition_options(*command, check.options.definitions);
  command->add_option("--format", check.format, "Diagnostics as text (default) or a JSON array");
  command->add_flag("--verbose", check.options.verbose, "Print a one-line summary per file");
  return command;
}

int run_check_command(CheckCommand& check, StandardOutput& standard_output) {
  std::string error;
  if (!read_choice(check.format, "--format", {"text", "json"}, error)) return usage_error("slp check", error);
  check.options.format = check.format == "json" ? DiagnosticFormat::json : DiagnosticFormat::text;
  // A compiler's trick: the trees of a large program are left to the operating system to
  // reclaim; freeing them node by node costs more than parsing (docs/performance.md).
  auto* results = new CheckResults;
  const int status = run_check(check.options, std::cout, std::cerr, *results);
  const bool written = standard_output.finish(std::cerr, "slp check");
  std::cerr.flush();
  std::_Exit(written || status != 0 ? status : 2);
}

struct RunCommand {
  RunOptions options;
  RunArguments arguments;
};

CLI::App* add_run_command(CLI::App& app, RunCommand& run) {
  run.options.reporter = print_run_report;
  CLI::App* command = app.add_subcommand("run", "Run a program on the simulated cell");
  add_run_options(*command, run.options, run.arguments);
  return command;
}

// --record, --replay and --replay-match (docs/commands.md, *Record and replay*): 0, or the status
// after the usage error is told. The record itself is read later, once the usage is known good.
int read_record_arguments(const RunArguments& a, RunOptions& run) {
  const std::string_view command = "slp run";
  std::string error;
  if (!a.replay_match.empty() && !read_choice(a.replay_match, "--replay-match", {"exact", "readings"}, error))
    return usage_error(command, error);
  if (!a.replay_match.empty() && a.replay.empty())
    return usage_error(command,
                       "--replay-match applies to --replay only (how the record's requests are matched)");
  run.replay_match = a.replay_match == "readings" ? ReplayMatch::readings : ReplayMatch::exact;
  if (!a.trace_format.empty()) {
    if (!read_choice(a.trace_format, "--trace-format", {"long", "wide"}, error))
      return usage_error(command, error);
    if (!run.trace)
      return usage_error(command, "--trace-format applies to --trace only (the trace's layout)");
    if (a.trace_format == "wide" && !a.seeds.empty()) {
      return usage_error(
          command,
          "--trace-format wide cannot be combined with --seeds (its time axis is one run's: give "
          "each seed's run --seed N)");
    }
    run.trace_format = a.trace_format == "wide" ? TraceFormat::wide : TraceFormat::long_rows;
  }
  if (!a.replay.empty()) {
    if (a.devices == "dds")
      return usage_error(command,
                         "--replay cannot be combined with --devices dds (the record answers as the cell)");
    if (!a.seeds.empty())
      return usage_error(command, "--replay cannot be combined with --seeds (a record holds one seed's run)");
    if (run.dry_run)
      return usage_error(
          command,
          "--replay cannot be combined with --dry-run (a dry run walks a simulated cell of its own)");
  }
  if (run.mcap && !a.seeds.empty()) {
    return usage_error(
        command,
        "--mcap cannot be combined with --seeds (its time axis is one run's: give each seed's run "
        "--seed N)");
  }
  if (run.record && !a.seeds.empty()) {
    return usage_error(
        command,
        "--record cannot be combined with --seeds (a record holds one run's exchanges: record a "
        "seed with --seed N)");
  }
  return 0;
}

// The options of `slp run` read into `run` (numbers, choices, the bus), and those that cannot
// go together refused: 0, or the exit status after the usage error is told.
int read_run_arguments(const RunArguments& a, RunOptions& run) {
  const std::string_view command = "slp run";
  std::string error;
  int jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  if (!read_number<int>(a.cycles, "--cycles", 1, INT_MAX, run.cycles, error) ||
      !read_number<std::uint64_t>(a.seed, "--seed", 0, UINT64_MAX, run.seed, error) ||
      !read_number<int>(a.jobs, "--jobs", 1, 256, jobs, error) ||
      !read_number<int>(a.iteration_limit, "--iteration-limit", 0, INT_MAX, run.iteration_limit, error) ||
      !read_confidence(a.confidence, "--confidence", run.confidence, error) ||
      !read_choice(a.weighting, "--weighting", {"adaptive", "thesis", "unity", "oracle"}, error) ||
      (!a.feedback.empty() && !read_choice(a.feedback, "--feedback", {"default", "thesis", "off"}, error)) ||
      (!a.estimator.empty() && !read_choice(a.estimator, "--estimator", {"filter", "published"}, error)) ||
      (!a.summary.empty() && !read_choice(a.summary, "--summary", {"json"}, error)) ||
      !read_choice(a.devices, "--devices", {"simulated", "dds"}, error)) {
    return usage_error(command, error);
  }
  if (a.devices != "dds") error = bus_options_without_bus(a.bus, "the run");
  if (!error.empty()) return usage_error(command, error);
  BusOptions bus;
  if (const BusArgumentsRead read = read_bus_arguments(a.bus, bus, error, std::cerr);
      read != BusArgumentsRead::ok) {
    return read == BusArgumentsRead::usage_error ? usage_error(command, error) : bus_arguments_status(read);
  }
  if (a.devices == "dds") {
    if (!a.seeds.empty()) {
      return usage_error(command,
                         "--seeds cannot be combined with --devices dds (the seeds would share one slave)");
    }
    run.remote = bus_remote_cell(bus);
    run.remote->files = bus_input_files(a.bus);
  }
  run.jobs = jobs;
  run.weighting = *parse_weighting(a.weighting);
  if (!a.feedback.empty()) run.feedback = parse_feedback_mode(a.feedback);
  if (!a.estimator.empty()) {
    if (run.weighting != Weighting::adaptive) {
      return usage_error(command,
                         "--estimator applies to --weighting adaptive only (thesis is the published "
                         "estimator; unity and oracle estimate nothing)");
    }
    run.estimator = *parse_estimator(a.estimator);
  }
  run.summary_json = a.summary == "json";
  if (const int status = read_record_arguments(a, run); status != 0) return status;
  if (run.step && a.file == "-") {
    return usage_error(command,
                       "--step cannot be combined with `-`: standard input is the program, so it cannot "
                       "also answer the --step prompt (give the program as a file)");
  }
  if (run.resume && !run.learned)
    return usage_error(command, "--resume needs --learned FILE (the model to start from)");
  if (a.seeds.empty()) {
    if (a.jobs_option->count() > 0) {
      return usage_error(command, "--jobs applies to --seeds only (a single run is one seed on one thread)");
    }
    if (a.keep_going_option->count() > 0) {
      return usage_error(
          command,
          "--keep-going applies to --seeds only (a single run that fails has nothing to go on with)");
    }
  }
  return 0;
}

// `--seeds A-B`: the study's own refusals, then the study.
int run_seeds(const RunArguments& a, const RunOptions& run) {
  const std::string_view command = "slp run";
  const auto seeds = parse_seed_range(a.seeds);
  if (!seeds) {
    return usage_error(command, fmt::format("--seeds takes A-B with A <= B (e.g. 1-200), not `{}`", a.seeds));
  }
  if (!a.seed.empty()) {
    return usage_error(command, "--seeds cannot be combined with --seed (each run of the study has its own)");
  }
  if (run.learned) {
    return usage_error(command,
                       "--seeds cannot be combined with --learned (every seed would write the model)");
  }
  if (run.step) {
    return usage_error(command,
                       "--seeds cannot be combined with --step (the seeds run at once, with no one to "
                       "confirm their motions)");
  }
  return run_seed_study(a.file, run, *seeds, std::cout, std::cerr);
}

int run_run_command(RunCommand& command) {
  RunOptions& run = command.options;
  const RunArguments& a = command.arguments;
  if (const int status = read_run_arguments(a, run); status != 0) return status;
  // From here a signal stops the run in order (docs/commands.md, *Signals*).
  const SignalStop signals;
  run.stop = &signals;
  if (!a.seeds.empty()) return run_seeds(a, run);
  run.slp_version = version;
  if (!a.replay.empty()) {
    // Read before anything moves; a replay without --seed replays the record's seed.
    run.replay = read_cell_record_file(a.replay, std::cerr);
    if (!run.replay) return 2;
    run.replay_path = a.replay;
    if (a.seed.empty()) run.seed = run.replay->header.seed;
  }
  // docs/commands.md, `slp define`: a person is offered to define the states the program lacks.
  if (isatty(0) == 1 && a.file != "-") offer_missing_states_on_terminal(a.file, run.definitions);
  Session session(run, std::cout, std::cerr, std::cin);
  const int status = session.run_file(a.file);
  if (!run.report_page) return status;
  const std::unique_ptr<RunHistory> history = session.take_history();
  if (!history) return status;  // refused before the run started
  const int page_status =
      write_run_page(a.file, run, session.cycles_completed(), status, *history, std::cerr);
  return status == 0 ? page_status : status;
}

struct ReplCommand {
  RunOptions options;
  std::string weighting = "adaptive";
  std::string seed, iteration_limit, confidence;  // read as text, checked as `slp run` does
  std::string devices = "simulated";
  BusArguments bus;
};

CLI::App* add_repl_command(CLI::App& app, ReplCommand& repl) {
  CLI::App* command = app.add_subcommand(
      "repl", "An interactive session on the simulated cell (reads a pipe to its end without prompts)");
  add_definition_options(*command, repl.options.definitions);
  // The options of `slp run` that make sense in a session (docs/repl.md).
  command->add_option("--seed", repl.seed, "Simulation seed, 0 to 18446744073709551615 (default 1)");
  command->add_option("--iteration-limit", repl.iteration_limit,
                      "Moves per servo, and rounds per WHILE (default 100)");
  command->add_option("--confidence", repl.confidence,
                      "Percent: a servo stops when the remaining error is within tolerance with this "
                      "confidence (default 95)");
  command->add_option("--weighting", repl.weighting, "adaptive (default), thesis, unity or oracle");
  command->add_flag("--verbose", repl.options.verbose, "Print every command and reply as it happens");
  command->add_option("--devices", repl.devices,
                      "simulated (default: the cell in this process) or dds (the slaves on the bus)");
  add_bus_options(*command, repl.bus);
  return command;
}

int run_repl_command(ReplCommand& command) {
  RunOptions& repl = command.options;
  std::string error;
  if (!read_number<std::uint64_t>(command.seed, "--seed", 0, UINT64_MAX, repl.seed, error) ||
      !read_number<int>(command.iteration_limit, "--iteration-limit", 0, INT_MAX, repl.iteration_limit,
                        error) ||
      !read_confidence(command.confidence, "--confidence", repl.confidence, error) ||
      !read_choice(command.weighting, "--weighting", {"adaptive", "thesis", "unity", "oracle"}, error) ||
      !read_choice(command.devices, "--devices", {"simulated", "dds"}, error)) {
    return usage_error("slp repl", error);
  }
  if (command.devices != "dds") error = bus_options_without_bus(command.bus, "the session");
  if (!error.empty()) return usage_error("slp repl", error);
  BusOptions bus;
  if (const BusArgumentsRead read = read_bus_arguments(command.bus, bus, error, std::cerr);
      read != BusArgumentsRead::ok) {
    return read == BusArgumentsRead::usage_error ? usage_error("slp repl", error)
                                                 : bus_arguments_status(read);
  }
  if (command.devices == "dds") repl.remote = bus_remote_cell(bus);
  repl.weighting = *parse_weighting(command.weighting);
  return run_repl(repl);
}

struct SlaveCommand {
  SlaveOptions options;
  BusArguments bus;
  SlaveArguments arguments;
};

CLI::App* add_slave_command(CLI::App& app, SlaveCommand& slave) {
  CLI::App* command = app.add_subcommand(
      "slave", "Serve the simulated cell of the definitions over the bus (DDS) until stopped");
  add_definition_options(*command, slave.options.definitions);
  add_bus_options(*command, slave.bus);
  add_slave_options(*command, slave.arguments);
  return command;
}

int run_slave_command(SlaveCommand& command) {
  SlaveOptions& slave = command.options;
  std::string error;
  if (!read_slave_arguments(command.arguments, slave, error)) return usage_error("slp slave", error);
  if (const BusArgumentsRead read = read_bus_arguments(command.bus, slave.bus, error, std::cerr);
      read != BusArgumentsRead::ok) {
    return read == BusArgumentsRead::usage_error ? usage_error("slp slave", error)
                                                 : bus_arguments_status(read);
  }
  return run_slave(slave, std::cerr);
}

CLI::App* add_devices_command(CLI::App& app, BusArguments& bus, bool& break_hold) {
  CLI::App* command = app.add_subcommand(
      "devices",
      "List what answers on the bus (DDS): actuators, sensors, simulated cells, who holds each cell");
  add_bus_options(*command, bus);
  command->add_flag("--break-hold", break_hold,
                    "Break the hold of the run that holds each simulated cell (a run hung, or gone unseen)");
  return command;
}

int run_devices_command(const BusArguments& arguments, bool break_hold) {
  std::string error;
  BusOptions bus;
  if (const BusArgumentsRead read = read_bus_arguments(arguments, bus, error, std::cerr);
      read != BusArgumentsRead::ok) {
    return read == BusArgumentsRead::usage_error ? usage_error("slp devices", error)
                                                 : bus_arguments_status(read);
  }
  return run_devices(bus, std::cout, std::cerr, break_hold);
}

CLI::App* add_config_command(CLI::App& app, DefinitionPaths& config) {
  CLI::App* command = app.add_subcommand("config", "Print the system configuration");
  add_definition_options(*command, config);
  return command;
}

CLI::App* add_lsp_command(CLI::App& app) {
  return app.add_subcommand("lsp", "Serve editors: a language server (LSP) on standard input and output");
}

// `slp chek --help` would print slp's own help and succeed: a first word that is no command
// and no option is a usage error of its own. 0, or the usage error's status.
int refuse_unknown_command(int argc, char** argv, const std::vector<CLI::App*>& commands) {
  if (argc <= 1 || argv[1][0] == '-') return 0;
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* command : commands) names.push_back(command->get_name());
  if (std::find(names.begin(), names.end(), word) != names.end()) return 0;
  const auto nearest = nearest_name(word, names);
  return usage_error("slp", fmt::format("unknown command `{}`{}; the commands are check, run, repl, config, "
                                        "define, devices, slave and lsp (`slp --help`)",
                                        word, nearest ? fmt::format(" (did you mean `{}`?)", *nearest) : ""));
}

int run_subcommand(int argc, char** argv, StandardOutput& standard_output) {
  CLI::App app{
      "SLP: sensor-level robot programming. A program says where an actuator goes and\n"
      "which sensor readings must hold when it arrives; the runtime infers the motion."};
  app.name("slp");
  app.set_version_flag("--version", std::string("slp ") + version);
  app.require_subcommand(0, 1);
  // A flag takes no value: `--verbose=3` or `--step=no` is a usage error, not read as a truth value
  // (the subcommands copy this default when they are added).
  app.option_defaults()->disable_flag_override();

  CheckCommand check;
  CLI::App* check_command = add_check_command(app, check);
  RunCommand run;
  CLI::App* run_command = add_run_command(app, run);
  ReplCommand repl;
  CLI::App* repl_command = add_repl_command(app, repl);
  SlaveCommand slave;
  CLI::App* slave_command = add_slave_command(app, slave);
  DefineArguments define;
  CLI::App* define_command = add_define_command(app, define);
  BusArguments devices;
  bool break_hold = false;
  CLI::App* devices_command = add_devices_command(app, devices, break_hold);
  DefinitionPaths config;
  CLI::App* config_command = add_config_command(app, config);
  CLI::App* lsp_command = add_lsp_command(app);
  const std::vector<CLI::App*> commands{check_command, run_command,    repl_command,    config_command,
                                        slave_command, define_command, devices_command, lsp_command};

  if (const int status = refuse_unknown_command(argc, argv, commands); status != 0) return status;
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version: printed on standard output, status 0
  } catch (const CLI::ParseError& e) {
    // CLI11's own words and status (105+) would be foreign: slp's message, status 2 (commands.md).
    const CLI::App* command = &app;
    for (const CLI::App* sub : commands) {
      if (argc > 1 && sub->get_name() == argv[1]) command = sub;
    }
    return usage_error(command == &app ? "slp" : "slp " + command->get_name(), usage_message(e, *command));
  }
  if (check_command->parsed()) return run_check_command(check, standard_output);
  if (run_command->parsed()) return run_run_command(run);
  if (repl_command->parsed()) return run_repl_command(repl);
  if (config_command->parsed()) return run_config(config, std::cout, std::cerr);
  if (define_command->parsed()) return run_define_command(define);
  if (slave_command->parsed()) return run_slave_command(slave);
  if (devices_command->parsed()) return run_devices_command(devices, break_hold);
  if (lsp_command->parsed()) return lsp::serve(std::cin, std::cout, std::cerr, version);
  std::cout << app.help();
  return 0;
}

}  // namespace

}  // namespace slp
