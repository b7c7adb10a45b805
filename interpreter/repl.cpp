#include "interpreter/repl.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <signal.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "interpreter/define_command.hpp"
#include "interpreter/define_dialogue.hpp"
#include "interpreter/repl_commands.hpp"
#include "interpreter/repl_input.hpp"
#include "interpreter/repl_line_editor.hpp"
#include "interpreter/run_report.hpp"
#include "interpreter/version.hpp"
#include "language/file_io.hpp"
#include "language/signal_stop.hpp"
#include "names/names.hpp"
#include "runtime/pose.hpp"

namespace slp {

namespace {

constexpr const char* prompt = "slp> ";
constexpr const char* continuation_prompt = "...> ";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The first word of `s` and the rest, trimmed.
std::pair<std::string_view, std::string_view> split_word(std::string_view s) {
  s = trim(s);
  std::size_t end = 0;
  while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
  return {s.substr(0, end), trim(s.substr(end))};
}

// Six components for people: six significant digits, no `-0`, and the rounding residue of pose
// arithmetic (below 1e-12 mm or degrees, such as -8.7e-19 left in t by turning about o) shown as 0.
std::string six(const Vector6& v) {
  std::string s = "(";
  for (int i = 0; i < 6; ++i)
    s += fmt::format("{}{:.6g}", i ? ", " : "", std::abs(v[i]) < 1e-12 ? 0.0 : v[i]);
  return s + ")";
}

// The line under the heading of `:states` and `:actuators` that says what their poses are
// (docs/repl.md, *Poses*): a pose as a program writes it and, when it turns, its rotation as
// roll-pitch-yaw beside it (readable_pose).
constexpr std::string_view pose_legend =
    "  (x, y, z mm; o, a, t degrees: turn o about z, then a about the new y, then t about the new z;\n"
    "   rpy: the same turn as roll, pitch, yaw degrees about the fixed x, then y, then z axis)\n";

RunOptions session_options(const DefinitionPaths& definitions, std::uint64_t work_limit) {
  RunOptions options;
  options.definitions = definitions;
  options.work_limit = work_limit;
  return options;
}

// What a session takes of `slp repl`'s options, and its own: no report at the end, numbers printed
// to six significant digits (docs/repl.md).
RunOptions session_options(const RunOptions& given) {
  RunOptions options;
  options.definitions = given.definitions;
  options.seed = given.seed;
  options.iteration_limit = given.iteration_limit;
  options.confidence = given.confidence;
  options.weighting = given.weighting;
  options.verbose = given.verbose;
  options.remote = given.remote;  // --devices dds (docs/devices.md)
  options.work_limit = given.work_limit;
  options.report = false;
  options.print_digits = 6;
  return options;
}

// `:run N`: the most program cycles one command runs; each keeps its text and tree for the tasks it
// defines, so a bound keeps the session's memory in proportion.
constexpr int max_run_cycles = 1000;

bool is_command(std::string_view line) {
  const std::string_view t = trim(line);
  return !t.empty() && t.front() == ':';
}

}  // namespace

ReplSession::ReplSession(const DefinitionPaths& definitions, std::string input_name, std::ostream& out,
                         std::ostream& err, std::istream& in, std::uint64_t work_limit)
    : ReplSession(session_options(definitions, work_limit), std::move(input_name), out, err, in) {}

ReplSession::ReplSession(const RunOptions& options, std::string input_name, std::ostream& out,
                         std::ostream& err, std::istream& in)
    : options_(session_options(options)),
      definitions_(options.definitions),
      input_name_(std::move(input_name)),
      out_(out),
      err_(err),
      session_(options_, out, err, in),
      in_(in) {}

int ReplSession::start() {
  // cli.md: a definition file that cannot be read is exit status 2, one with errors 1.
  for (const std::optional<std::string>* path :
       {&definitions_.task, &definitions_.states, &definitions_.positions}) {
    if (!*path) continue;
    const FileText file = read_file_text(**path);
    if (!file.text) {
      err_ << fmt::format("{}: error: cannot read: {}\n", **path, file.error);
      return 2;
    }
  }
  // An empty chunk reads the definitions and starts the cell, so that completion and the `:`
  // commands know the names before the first statement.
  return session_.execute("", "<definitions>") ? 0 : 1;
}

void ReplSession::take_line(std::string_view line) {
  ++line_number_;
  if (is_command(line)) {
    status_ = run_command(trim(line)) ? 0 : 1;
    end_if_cell_unreachable();
    return;
  }
  if (pending_.empty()) pending_first_line_ = line_number_;
  pending_.append(line);
  pending_ += '\n';
  ++pending_lines_;
  const ChunkScan scan = scan_chunk(pending_);
  if (scan.empty && scan.complete()) {  // blank and comment lines: nothing to run
    pending_.clear();
    pending_lines_ = 0;
    return;
  }
  if (scan.complete()) run_chunk();
  end_if_cell_unreachable();
}

void ReplSession::end_if_cell_unreachable() {
  // docs/devices.md: without its slave a session on the bus ends at the first statement that
  // needs the cell, with the run's message (status 1).
  if (!session_.cell_unreachable()) return;
  status_ = 1;
  quit_ = true;
}

void ReplSession::end_of_input() {
  if (pending_.empty()) return;
  pending_.pop_back();  // the missing END is reported after the last line, not on an empty one
  run_chunk();
  end_if_cell_unreachable();
}

int ReplSession::drop_unfinished() {
  const int lines = pending_lines_;
  pending_.clear();
  pending_lines_ = 0;
  return lines;
}

void ReplSession::run_chunk() {
  const std::string text = std::move(pending_);
  drop_unfinished();
  const std::string name = fmt::format("<{}:{}>", input_name_, pending_first_line_);
  bool ok = false;
  try {
    ok = session_.execute(text, name);
  } catch (const std::exception& e) {  // the session goes on whatever happened
    err_ << fmt::format("{}: error: {}\n", name, e.what());
  }
  status_ = ok ? 0 : 1;
  settle_stop();
}

void ReplSession::use_stop(SignalStop* stop) {
  stop_ = stop;
  session_.use_stop(stop);
}

void ReplSession::settle_stop() {
  if (!stop_ || stop_->requested() == 0) return;
  if (stop_->requested() == SIGINT) {
    stop_->clear();  // Ctrl-C stopped the statement (reported); the session goes on
    return;
  }
  ends_for_signal(false);
}

bool ReplSession::ends_for_signal(bool terminal) {
  if (!stop_ || stop_->requested() == 0) return false;
  if (terminal && stop_->requested() == SIGINT) {
    stop_->clear();
    return false;
  }
  signal_status_ = stop_->exit_status();
  status_ = signal_status_;
  quit_ = true;
  return true;
}

bool ReplSession::run_command(std::string_view line) {
  const auto [word, arguments] = split_word(line);
  const CommandMatch match = find_command(word);
  if (!match.command) {
    if (match.candidates.size() > 1) {
      err_ << fmt::format("error: `{}` could be {}\n", word, fmt::join(match.candidates, ", "));
      return false;
    }
    std::vector<std::string> names;
    for (const ReplCommand& c : repl_commands()) names.emplace_back(c.name);
    const auto nearest = nearest_name(word, names);
    err_ << fmt::format("error: unknown command `{}`{}; `:help` lists the commands\n", word,
                        nearest ? fmt::format(" (did you mean `{}`?)", *nearest) : "");
    return false;
  }
  const ReplCommand& command = *match.command;
  const auto [first, second_and_more] = split_word(arguments);
  const auto [second, more] = split_word(second_and_more);
  const auto no_arguments = [&, &arguments = arguments]() {
    if (arguments.empty()) return true;
    err_ << fmt::format("error: `{}` takes no arguments\n", command.name);
    return false;
  };
  switch (command.kind) {
    case ReplCommandKind::help:
      return no_arguments() && show_help();
    case ReplCommandKind::load:
      if (arguments.empty()) {
        err_ << "error: `:load` needs a file: `:load FILE`\n";
        return false;
      }
      return load(arguments);
    case ReplCommandKind::states:
      return no_arguments() && show_states();
    case ReplCommandKind::sensors:
      return no_arguments() && show_sensors();
    case ReplCommandKind::actuators:
      return no_arguments() && show_actuators();
    case ReplCommandKind::io:
      return no_arguments() && show_io();
    case ReplCommandKind::pair:
      if (first.empty() || second.empty() || !more.empty()) {
        err_ << "error: `:pair` needs a state and a sensor: `:pair STATE SENSOR`\n";
        return false;
      }
      return show_pair(first, second);
    case ReplCommandKind::run:
      return run_loaded(arguments);
    case ReplCommandKind::report:
      return no_arguments() && show_report();
    case ReplCommandKind::verbose:
      return set_verbose(arguments);
    case ReplCommandKind::reset:
      return no_arguments() && reset();
    case ReplCommandKind::define:
      return define(arguments);
    case ReplCommandKind::teach:
      if (first.empty() || !more.empty()) {
        err_ << "error: `:teach` needs a state, and the actuator when the cell has several: `:teach STATE "
                "[ACTUATOR]`\n";
        return false;
      }
      return teach(first, second);
    case ReplCommandKind::quit:
      if (!no_arguments()) return false;
      quit_ = true;
      return status_ == 0;  // `:quit` keeps the status of what came before it
  }
  return false;
}

bool ReplSession::show_help() {
  out_ << "Statements run as soon as they are complete; IF, REPEAT, FOR, WHILE, TASK, TRY and SAFETY\n"
          "collect lines up to their END. Commands:\n";
  for (const ReplCommand& c : repl_commands()) {
    const std::string usage =
        c.arguments.empty() ? std::string(c.name) : fmt::format("{} {}", c.name, c.arguments);
    out_ << fmt::format("  {:<20}{}\n", usage, c.help);
  }
  return true;
}

bool ReplSession::load(std::string_view file) {
  std::string path(file);
  if (path.size() >= 2 && path.front() == '"' && path.back() == '"') path = path.substr(1, path.size() - 2);
  const FileText text = read_file_text(path);
  if (!text.text) {
    err_ << fmt::format("{}: error: cannot read: {}\n", path, text.error);
    return false;
  }
  // docs/repl.md: on a terminal, states the program names that its state file lacks are offered to
  // be defined; the session then reads its definition files again, as `:reset` does.
  if (answer_reader_) {
    FunctionAnswers answers(answer_reader_);
    if (offer_missing_states(path, definitions_, answers, out_, err_, true)) {
      session_.reset();
      out_
          << "The definition files are read again: variables, tasks and what the cell learned are forgotten, "
             "as by `:reset`.\n";
    }
  }
  loaded_path_ = path;
  loaded_text_ = *text.text;
  bool ok = false;
  try {
    // The program's own USE paths are relative to its folder, as in `slp run`, and it runs as the
    // session's next program cycle (docs/repl.md).
    ok = session_.execute(*text.text, path, std::filesystem::path(path).parent_path(),
                          session_.cycles_completed() + 1);
  } catch (const std::exception& e) {
    err_ << fmt::format("{}: error: {}\n", path, e.what());
  }
  settle_stop();
  return ok;
}

bool ReplSession::run_loaded(std::string_view count) {
  int cycles = 0;
  const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), cycles);
  if (count.empty() || error != std::errc() || end != count.data() + count.size() || cycles < 1 ||
      cycles > max_run_cycles) {
    err_ << fmt::format("error: `:run` needs a number of cycles from 1 to {}: `:run N`, not `{}`\n",
                        max_run_cycles, count);
    return false;
  }
  if (!loaded_path_) {
    err_ << "error: `:run` runs the program `:load` ran last, and no program has been loaded\n";
    return false;
  }
  const std::filesystem::path folder = std::filesystem::path(*loaded_path_).parent_path();
  for (int i = 0; i < cycles; ++i) {
    bool ok = false;
    try {
      ok = session_.execute(loaded_text_, *loaded_path_, folder, session_.cycles_completed() + 1);
    } catch (const std::exception& e) {
      err_ << fmt::format("{}: error: {}\n", *loaded_path_, e.what());
    }
    settle_stop();
    if (!ok) return false;  // reported; the cycles before it stay completed
  }
  out_ << fmt::format("Ran {} cycle{} of {}; {} cycle{} completed in this session.\n", cycles,
                      cycles == 1 ? "" : "s", *loaded_path_, session_.cycles_completed(),
                      session_.cycles_completed() == 1 ? "" : "s");
  return true;
}

bool ReplSession::show_report() {
  const Engine* engine = session_.engine();
  if (!engine) {
    out_ << "Nothing has run on the cell yet.\n";
    return true;
  }
  RunDescription run;
  run.program = loaded_path_ ? *loaded_path_ : std::string("the session");
  run.cycles = session_.cycles_completed();
  run.first_seed = run.last_seed = options_.seed;
  run.weighting = std::string(to_string(options_.weighting));
  run.weighting_description = options_.describe_weighting();
  run.estimator = std::string(to_string(options_.effective_estimator()));
  run.feedback = std::string(to_string(options_.effective_feedback()));
  out_ << human_report(run, *engine);
  return true;
}

bool ReplSession::set_verbose(std::string_view on_or_off) {
  if (on_or_off == "on") {
    session_.after_each_statement([this](const Statement& s) { say_motion_done(s); });
  } else if (on_or_off == "off") {
    session_.after_each_statement(nullptr);
  } else {
    err_ << fmt::format("error: `:verbose` takes `on` or `off`, not `{}`\n", on_or_off);
    return false;
  }
  out_ << fmt::format("Motions that succeed {} say so.\n", on_or_off == "on" ? "now" : "no longer");
  return true;
}

void ReplSession::say_motion_done(const Statement& statement) {
  const auto* move = std::get_if<MoveStatement>(&statement.node);
  const Engine* engine = session_.engine();
  const CellDefinitions& cell = session_.cell();
  if (!move || !engine || !cell.task) return;
  const Actuator* actuator = cell.task->find_actuator(move->actuator.key);
  if (!actuator) return;
  const std::optional<Pose> pose = engine->pose(*actuator);
  const State* at = engine->last_state(*actuator);
  const std::size_t conditions = move->conditions.size();
  const std::string met =
      conditions == 0 ? "" : fmt::format(", {} condition{} met", conditions, conditions == 1 ? "" : "s");
  if (!pose) {
    // A relative move (BY) before any motion to a state: the cell knows it moved, not where from.
    out_ << fmt::format("ok: {} moved{}; where it stands is not known yet (it has not been to a state)\n",
                        actuator->name(), met);
    return;
  }
  std::string where = readable_pose(*pose);
  if (at && !move->by) where = fmt::format("at {} {}", at->name(), where);
  out_ << fmt::format("ok: {} is {}{}\n", actuator->name(), where, met);
}

bool ReplSession::show_states() {
  const CellDefinitions& cell = session_.cell();
  if (!cell.states || cell.states->size() == 0) {
    out_ << "No states are defined (give --states, or USE STATES \"file\").\n";
    return true;
  }
  out_ << "States: current estimate\n" << pose_legend;
  std::size_t width = 0;
  for (const State& s : *cell.states) width = std::max(width, s.name().size());
  for (const State& s : *cell.states) {
    std::string line = fmt::format("  {:<{}}  {}", s.name(), width, readable_pose(s.estimate()));
    if (s.is_indexing()) line += fmt::format("; indexing, working copy {}", readable_pose(s.current()));
    out_ << line << '\n';
  }
  return true;
}

bool ReplSession::show_sensors() {
  const CellDefinitions& cell = session_.cell();
  if (!cell.task || cell.task->sensors().empty()) {
    out_ << "No sensors are defined (give --task, or USE TASK \"file\").\n";
    return true;
  }
  out_ << "Sensors: mounting, attributes\n";
  std::size_t width = 0;
  for (const Sensor& s : cell.task->sensors()) width = std::max(width, s.name().size());
  for (const Sensor& s : cell.task->sensors()) {
    std::vector<std::string> attributes;
    for (const Attribute& a : s.attributes()) attributes.push_back(a.name);
    std::string compound;  // docs/definitions.md, *Compound sensors*: it reads its parts
    if (s.is_compound()) {
      std::vector<std::string> parts;
      for (const std::size_t part : s.parts()) parts.push_back(cell.task->sensors().at(part).name());
      compound = fmt::format("  (compound of {})", fmt::join(parts, ", "));
    }
    out_ << fmt::format("  {:<{}}  {:<7}  {}{}\n", s.name(), width, to_string(s.mounting()),
                        fmt::join(attributes, ", "), compound);
  }
  return true;
}

bool ReplSession::show_actuators() {
  const CellDefinitions& cell = session_.cell();
  if (!cell.task || cell.task->actuators().empty()) {
    out_ << "No actuators are defined (give --task, or USE TASK \"file\").\n";
    return true;
  }
  out_ << "Actuators: where the cell believes they are\n" << pose_legend;
  const Engine* engine = session_.engine();
  std::size_t width = 0;
  for (const Actuator& a : cell.task->actuators()) width = std::max(width, a.name().size());
  for (const Actuator& a : cell.task->actuators()) {
    const std::optional<Pose> pose = engine ? engine->pose(a) : std::nullopt;
    const State* last = engine ? engine->last_state(a) : nullptr;
    std::string line =
        fmt::format("  {:<{}}  {}", a.name(), width, pose ? readable_pose(*pose) : "not known yet");
    if (last) line += fmt::format(", at {}", last->name());
    out_ << line << '\n';
  }
  return true;
}

// The I/O lines of the installed task (docs/definitions.md, *Digital I/O*); nothing is read: a
// level is read by a statement (`PRINT present OF partswitch`).
bool ReplSession::show_io() {
  const CellDefinitions& cell = session_.cell();
  if (!cell.task || cell.task->io_channels().empty()) {
    out_ << "No inputs or outputs are defined (the installed task's I/O lines give them).\n";
    return true;
  }
  out_ << "Inputs and outputs: channel OF device, wired to\n";
  std::size_t width = 0;
  for (const IoChannel& c : cell.task->io_channels().all()) {
    width = std::max(width, c.name.size() + c.device.size() + 4);
  }
  for (const IoChannel& c : cell.task->io_channels().all()) {
    out_ << fmt::format("  {:<6}  {:<{}}  address {}, bit {}\n", c.is_output() ? "output" : "input",
                        c.name + " OF " + c.device, width, c.address, c.bit);
  }
  return true;
}

bool ReplSession::show_pair(std::string_view state_name, std::string_view sensor_name) {
  const CellDefinitions& cell = session_.cell();
  const SessionNames names = session_names(session_);
  const auto unknown = [&](std::string_view what, std::string_view name,
                           const std::vector<std::string>& known) {
    const auto nearest = nearest_name(name, known);
    err_ << fmt::format("error: unknown {} `{}`{}\n", what, name,
                        nearest ? fmt::format("; did you mean `{}`?", *nearest) : "");
    return false;
  };
  const State* state = cell.states ? cell.states->find(state_name) : nullptr;
  if (!state) return unknown("state", state_name, names.states);
  const Sensor* sensor = cell.task ? cell.task->find_sensor(sensor_name) : nullptr;
  if (!sensor) return unknown("sensor", sensor_name, names.sensors);
  const Engine* engine = session_.engine();
  const ServoPair* pair = engine ? engine->find_pair(*state, *sensor) : nullptr;
  if (!pair) {
    out_ << fmt::format("No servo or feed-forward has used state `{}` with sensor `{}` yet.\n", state->name(),
                        sensor->name());
    return true;
  }
  const KalmanPair& f = pair->filter;
  // A pair's vectors are per component of a correction: o, a, t about x, y, z (not Z-Y-Z).
  out_ << fmt::format("Pair {} {}: {} cycle{} (x, y, z mm; o, a, t degrees about x, y, z)\n", state->name(),
                      sensor->name(), pair->statistics.cycles, pair->statistics.cycles == 1 ? "" : "s");
  out_ << fmt::format("  K   {}   gain\n", six(f.gain()));
  out_ << fmt::format("  P   {}   covariance\n", six(f.reported_covariance()));
  out_ << fmt::format("  u   {}   system noise\n", six(f.system_noise()));
  out_ << fmt::format("  v   {}   measurement noise\n", six(f.measurement_noise()));
  out_ << fmt::format("  r\u0302   {}   mean system error\n", six(f.mean_system_error()));
  if (const PairStatistics& s = pair->statistics; !s.share_samples.isZero(0.0)) {
    // Fused with another sensor (docs/language.md, "Several sensors on one state").
    const Vector6 share = s.share_total.cwiseQuotient(s.share_samples.cwiseMax(Vector6::Ones()));
    out_ << fmt::format("  share {} its share of the fused servos' readings, mean over {} servo{}\n",
                        six(share), static_cast<int>(s.share_samples.maxCoeff()),
                        s.share_samples.maxCoeff() == 1.0 ? "" : "s");
  }
  return true;
}

bool ReplSession::reset() {
  drop_unfinished();
  session_.reset();
  out_ << "Session reset: variables, tasks and what the cell learned are forgotten; the definitions stay.\n";
  return true;
}

bool ReplSession::define(std::string_view arguments) {
  if (answer_reader_) {
    FunctionAnswers answers(answer_reader_);
    return define_in_session(arguments, definitions_, answers, out_, err_);
  }
  // A pipe: the answers are the lines after the command, counted as the session's lines.
  StreamAnswers answers(in_, out_, fmt::format("<{}:{}>", input_name_, line_number_ + 1), false);
  const bool defined = define_in_session(arguments, definitions_, answers, out_, err_);
  line_number_ += answers.line();
  return defined;
}

// docs/repl.md, *Teaching positions*: where the actuator stands, written to the positions file as
// the state's taught position, and taught in the session as `TEACH` would.
bool ReplSession::teach(std::string_view state_name, std::string_view actuator_name) {
  const CellDefinitions& cell = session_.cell();
  const SessionNames names = session_names(session_);
  if (!cell.task || cell.task->actuators().size() == 0) {
    err_ << "error: no actuators are defined (give --task, or USE TASK \"file\")\n";
    return false;
  }
  const Actuator* actuator = nullptr;
  if (actuator_name.empty()) {
    if (cell.task->actuators().size() > 1) {
      err_ << fmt::format(
          "error: `:teach` needs the actuator when the cell has several: `:teach {} ACTUATOR` ({})\n",
          state_name, fmt::join(names.actuators, ", "));
      return false;
    }
    actuator = &*cell.task->actuators().begin();
  } else {
    actuator = cell.task->find_actuator(actuator_name);
    if (!actuator) {
      const auto nearest = nearest_name(actuator_name, names.actuators);
      err_ << fmt::format("error: unknown actuator `{}`{}\n", actuator_name,
                          nearest ? fmt::format("; did you mean `{}`?", *nearest) : "");
      return false;
    }
  }
  const State* state = cell.states ? cell.states->find(state_name) : nullptr;
  if (!state) {
    const auto nearest = nearest_name(state_name, names.states);
    err_ << fmt::format(
        "error: unknown state `{}`{}; `:define states PROGRAM` adds the states a program names\n", state_name,
        nearest ? fmt::format(" (did you mean `{}`?)", *nearest) : "");
    return false;
  }
  const Engine* engine = session_.engine();
  const std::optional<Pose> pose = engine ? engine->pose(*actuator) : std::nullopt;
  if (!pose) {
    err_ << fmt::format("error: where `{}` stands is not known yet: move it first (MOVE)\n",
                        actuator->name());
    return false;
  }
  std::string file;
  try {
    file = teach_position(session_.definition_paths(), state->name(), pose->vector());
  } catch (const DefineError& e) {
    err_ << "error: " << e.what() << '\n';
    return false;
  }
  // The session's state too, as `TEACH` teaches it (the numbers read back as the same doubles).
  std::vector<std::string> numbers;
  for (int i = 0; i < 6; ++i) numbers.push_back(fmt::format("{}", pose->vector()[i]));
  const std::string name = state->name();
  if (!session_.execute(fmt::format("TEACH {} AS ({})\n", name, fmt::join(numbers, ", ")), "<:teach>")) {
    return false;
  }
  out_ << fmt::format("Taught `{}` where {} stands, {}; wrote `{}`.\n", name, actuator->name(),
                      readable_pose(*pose), file);
  return true;
}

int read_to_end(ReplSession& session, std::istream& in) {
  std::string line;
  int number = 0;
  // A line is bounded like a file (`slp repl < /dev/zero` would otherwise grow one without end).
  while (!session.quit_requested() && read_line(in, line, max_input_bytes)) {
    ++number;
    if (line.size() > max_input_bytes) {
      std::cerr << fmt::format(
          "<stdin>:{}: error: the line is longer than the limit of {} MiB; the session ends\n", number,
          max_input_bytes >> 20);
      return 2;
    }
    session.take_line(line);
  }
  // A signal while waiting for a line ends a piped session at once (docs/repl.md).
  if (session.ends_for_signal(false)) return session.signal_status();
  if (!session.quit_requested()) session.end_of_input();
  return session.status();
}

namespace {

int read_terminal(ReplSession& session, const SignalStop& stop, const std::string& cell) {
  const char* const slp_history = std::getenv("SLP_HISTORY");
  const char* const xdg_state_home = std::getenv("XDG_STATE_HOME");
  std::optional<std::filesystem::path> history =
      history_file(slp_history, xdg_state_home, std::getenv("HOME"));
  // Only the XDG default's folder is made; one that $SLP_HISTORY names must exist (docs/repl.md).
  if (history) {
    const bool xdg = !slp_history && xdg_state_home && std::filesystem::path(xdg_state_home).is_absolute();
    if (const auto warning = prepare_history_folder(*history, xdg)) {
      std::cerr << *warning << '\n';
      history.reset();
    }
  }
  LineEditor editor(std::move(history),
                    [&session](std::string_view before, std::string_view word, std::string_view after) {
                      return complete_line(before, word, session.names(), after);
                    });
  session.use_answer_reader([&editor](const std::string& prompt) {  // `:define`'s questions
    std::cout.flush();
    return editor.read_line(prompt);
  });
  std::cout << fmt::format("SLP {} on {}. :help lists the commands; :quit or Ctrl-D ends.\n", version, cell);
  while (!session.quit_requested()) {
    std::cout.flush();
    std::cerr.flush();
    const std::optional<std::string> line =
        editor.read_line(session.collecting() ? continuation_prompt : prompt);
    if (!line && stop.requested() != 0) {
      // Ctrl-C at the prompt clears the line (and an unfinished block), as shells do; SIGTERM and
      // SIGHUP end the session. (libedit echoes nothing of it.)
      std::cout << (stop.requested() == SIGINT ? "^C\n" : "\n");
      if (session.ends_for_signal(true)) return session.signal_status();
      session.drop_unfinished();
      continue;
    }
    if (!line) {
      if (!session.collecting()) {
        std::cout << '\n';  // the shell's prompt starts on a line of its own
        break;
      }
      // Ctrl-D in a block: the way out of it without running it.
      const int dropped = session.drop_unfinished();
      std::cout << fmt::format("\n(dropped the unfinished block of {} line{})\n", dropped,
                               dropped == 1 ? "" : "s");
      continue;
    }
    if (!trim(*line).empty()) {
      if (const auto warning = editor.remember(*line)) std::cerr << *warning << '\n';
    }
    session.take_line(*line);
  }
  // A session on the bus whose cell could not be reached ends with status 1 (docs/devices.md).
  if (session.cell_unreachable()) return 1;
  return session.signal_status();
}

}  // namespace

int run_repl(const RunOptions& options) {
  const bool terminal = isatty(0) == 1;
  ReplSession session(options, terminal ? "repl" : "stdin", std::cout, std::cerr, std::cin);
  if (const int status = session.start(); status != 0) return status;
  // From here a signal stops the running statement in order (docs/repl.md). libedit's own
  // handlers, while it reads a line, restore the terminal and pass the signal on to these.
  SignalStop stop;
  session.use_stop(&stop);
  const std::string cell =
      options.remote ? fmt::format("the bus ({})", options.remote->where) : "the simulated cell";
  return terminal ? read_terminal(session, stop, cell) : read_to_end(session, std::cin);
}

}  // namespace slp
