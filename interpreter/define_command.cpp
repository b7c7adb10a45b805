#include "interpreter/define_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "grammar/definition_parse.hpp"
#include "grammar/parse.hpp"
#include "interpreter/check_command.hpp"
#include "interpreter/define_drafts.hpp"
#include "interpreter/repl_line_editor.hpp"
#include "language/cell_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "language/file_io.hpp"
#include "language/name_check.hpp"
#include "runtime/file_system.hpp"
#include "runtime/named_table.hpp"
#include "runtime/pose.hpp"

namespace slp {

namespace fs = std::filesystem;

namespace {
std::unique_ptr<LineEditor> terminal_editor();
}  // namespace

namespace {

std::string wrote(const StatesDefined& defined) {
  return defined.positions_file ? fmt::format("wrote `{}` and `{}`", *defined.file, *defined.positions_file)
                                : fmt::format("wrote `{}`", *defined.file);
}

// What is still missing after `define states` or `define positions`, if anything, in `slp check`'s
// words: its exit status.
int check_after(const DefineOptions& options, std::ostream& out, std::ostream& err, Dialogue& dialogue) {
  CheckOptions check;
  check.files = {options.program};
  check.definitions = options.definitions;
  const int status = run_check(check, out, err);
  if (status == 0) dialogue.say(fmt::format("`slp check {}`: no errors", options.program));
  return status;
}

}  // namespace

int run_define(const DefineOptions& options, std::istream& in, std::ostream& out, std::ostream& err) {
  const std::string command = "slp define";
  if (options.output && !options.replace) {
    std::error_code error;
    if (fs::symlink_status(*options.output, error).type() != fs::file_type::not_found) {
      err << fmt::format("{}: error: `{}` exists already (`--replace` writes over it)\n", command,
                         *options.output);
      return 2;
    }
  }
  std::ifstream file;
  std::unique_ptr<AnswerSource> answers;
  std::unique_ptr<LineEditor> editor;
  if (options.answers && *options.answers != "-") {
    file.open(*options.answers);
    if (!file) {
      err << fmt::format("{}: error: cannot read the answers `{}`\n", command, *options.answers);
      return 2;
    }
    answers = std::make_unique<StreamAnswers>(file, out, *options.answers, false, true);
  } else if (!options.answers && isatty(0) == 1) {
    // A person: libedit's line editing, file names completed with Tab (the task's files); no history.
    editor = terminal_editor();
    answers = std::make_unique<FunctionAnswers>([&editor, &out](const std::string& prompt) {
      out.flush();
      return editor->read_line(prompt);
    });
  } else {
    answers = std::make_unique<StreamAnswers>(in, out, "<stdin>", false, true);
  }
  Dialogue dialogue(*answers, out);
  try {
    switch (options.kind) {
      case DefineKind::actuator:
        dialogue.say(fmt::format("wrote `{}`", define_actuator(dialogue, options)));
        return 0;
      case DefineKind::sensor:
        dialogue.say(fmt::format("wrote `{}`", define_sensor(dialogue, options)));
        return 0;
      case DefineKind::task:
        dialogue.say(fmt::format("wrote `{}`", define_task(dialogue, options)));
        return 0;
      case DefineKind::states: {
        const StatesDefined defined = define_states(dialogue, options, err);
        if (defined.file) dialogue.say(wrote(defined));
        return check_after(options, out, err, dialogue);
      }
      case DefineKind::positions: {
        const PositionsDefined defined = define_positions(dialogue, options, err);
        if (defined.file) dialogue.say(fmt::format("wrote `{}`", *defined.file));
        return check_after(options, out, err, dialogue);
      }
    }
  } catch (const DialogueEnded& e) {
    out.flush();
    err << e.what() << '\n';
    return 1;
  } catch (const DefineError& e) {
    out.flush();
    err << fmt::format("{}: error: {}\n", command, e.what());
    return e.status();
  }
  return 0;
}

namespace {

std::unique_ptr<LineEditor> terminal_editor() {
  return std::make_unique<LineEditor>(std::nullopt, [](std::string_view, std::string_view, std::string_view) {
    LineCompletion completion;
    completion.file_names = true;  // the task's files
    return completion;
  });
}

}  // namespace

bool define_in_session(std::string_view arguments, const DefinitionPaths& definitions, AnswerSource& answers,
                       std::ostream& out, std::ostream& err) {
  std::istringstream words{std::string(arguments)};
  std::vector<std::string> given;
  for (std::string word; words >> word;) given.push_back(word);
  const std::string usage =
      "`:define` takes actuator [FILE], sensor [FILE], task [FILE], states PROGRAM or positions PROGRAM";
  if (given.empty() || given.size() > 2) {
    err << "error: " << usage << '\n';
    return false;
  }
  DefineOptions options;
  options.definitions = definitions;
  const std::string& kind = given[0];
  if (kind == "actuator") {
    options.kind = DefineKind::actuator;
  } else if (kind == "sensor") {
    options.kind = DefineKind::sensor;
  } else if (kind == "task") {
    options.kind = DefineKind::task;
  } else if (kind == "states" && given.size() == 2) {
    options.kind = DefineKind::states;
    options.program = given[1];
  } else if (kind == "positions" && given.size() == 2) {
    options.kind = DefineKind::positions;
    options.program = given[1];
  } else {
    err << "error: " << usage << '\n';
    return false;
  }
  const bool of_program = options.kind == DefineKind::states || options.kind == DefineKind::positions;
  if (!of_program && given.size() == 2) {
    options.output = given[1];
    std::error_code error;
    if (fs::symlink_status(given[1], error).type() != fs::file_type::not_found) {
      err << fmt::format("error: `{}` exists already\n", given[1]);
      return false;
    }
  }
  Dialogue dialogue(answers, out);
  return drafts::reported_in_session(err, [&] {
    switch (options.kind) {
      case DefineKind::actuator:
        dialogue.say(fmt::format("wrote `{}`", define_actuator(dialogue, options)));
        return true;
      case DefineKind::sensor:
        dialogue.say(fmt::format("wrote `{}`", define_sensor(dialogue, options)));
        return true;
      case DefineKind::task:
        dialogue.say(fmt::format("wrote `{}`", define_task(dialogue, options)));
        return true;
      case DefineKind::states: {
        const StatesDefined defined = define_states(dialogue, options, err);
        if (!defined.file) return true;
        dialogue.say(
            fmt::format("{}; the session's states are those it started with (a new `slp repl` or `:reset` "
                        "reads the files)",
                        wrote(defined)));
        return true;
      }
      case DefineKind::positions: {
        const PositionsDefined defined = define_positions(dialogue, options, err);
        if (!defined.file) return true;
        dialogue.say(fmt::format(
            "wrote `{}`; the session's positions are those it started with (`:reset` reads the file)",
            *defined.file));
        return true;
      }
    }
    return false;
  });
}

bool offer_missing_states_on_terminal(const std::string& program, const DefinitionPaths& definitions) {
  const std::unique_ptr<LineEditor> editor = terminal_editor();
  FunctionAnswers answers([&editor](const std::string& prompt) {
    std::cout.flush();
    return editor->read_line(prompt);
  });
  return offer_missing_states(program, definitions, answers, std::cout, std::cerr);
}

CLI::App* add_define_command(CLI::App& app, DefineArguments& arguments) {
  CLI::App* define = app.add_subcommand("define",
                                        "Write a definition file by answering questions: actuator, sensor, "
                                        "task, states PROGRAM or positions PROGRAM");
  define->add_option("kind", arguments.kind, "actuator, sensor, task, states or positions")->required();
  define->add_option("program", arguments.program,
                     "With states, positions: the program whose missing states or positions are asked for");
  define->add_option(
      "--output", arguments.output,
      "The file to write (default NAME.act, NAME.sen, itask; states: the program's state file)");
  define->add_option("--answers", arguments.answers,
                     "Read the answers from FILE, one per line (`-`: standard input)");
  define->add_flag("--replace", arguments.replace, "Write over an existing file");
  define->add_option("--task", arguments.definitions.task,
                     "With states, positions: installed task file (overrides USE TASK)");
  define->add_option("--states", arguments.definitions.states,
                     "With states, positions: state file (overrides USE STATES)");
  define->add_option("--positions", arguments.definitions.positions,
                     "With states, positions: taught positions file (overrides USE POSITIONS)");
  return define;
}

int run_define_command(const DefineArguments& arguments) {
  const auto usage = [](const std::string& message) {
    std::cerr << fmt::format("slp define: error: {}\n", message);
    return 2;
  };
  DefineOptions options;
  const std::string kind = arguments.kind;
  if (kind == "actuator") {
    options.kind = DefineKind::actuator;
  } else if (kind == "sensor") {
    options.kind = DefineKind::sensor;
  } else if (kind == "task") {
    options.kind = DefineKind::task;
  } else if (kind == "states") {
    options.kind = DefineKind::states;
  } else if (kind == "positions") {
    options.kind = DefineKind::positions;
  } else {
    return usage(fmt::format(
        "`slp define` takes actuator, sensor, task, states PROGRAM or positions PROGRAM, not `{}`", kind));
  }
  if (options.kind == DefineKind::states || options.kind == DefineKind::positions) {
    const std::string what = kind == "states" ? "states" : "positions";
    const std::string file = kind == "states" ? "state file" : "positions file";
    if (arguments.program.empty())
      return usage(fmt::format("`slp define {0}` needs the program: `slp define {0} PROGRAM`", what));
    if (arguments.program == "-") {
      return usage(fmt::format(
          "`slp define {}` reads the program from a file (standard input may hold the answers)", what));
    }
    if (arguments.output)
      return usage(fmt::format("--output does not apply to {}: they go to the program's {}", what, file));
    if (arguments.replace)
      return usage(fmt::format("--replace does not apply to {}: they are added to the {}", what, file));
  } else {
    if (!arguments.program.empty()) {
      return usage(fmt::format(
          "unexpected argument `{}`: only `slp define states` and `slp define positions` take a program",
          arguments.program));
    }
    if (arguments.definitions.task || arguments.definitions.states || arguments.definitions.positions) {
      return usage("--task, --states and --positions apply to `slp define states` and `positions` only");
    }
  }
  options.program = arguments.program;
  options.output = arguments.output;
  options.answers = arguments.answers;
  options.replace = arguments.replace;
  options.definitions = arguments.definitions;
  return run_define(options, std::cin, std::cout, std::cerr);
}

}  // namespace slp
