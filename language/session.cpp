#include "language/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <istream>
#include <ostream>

#include "grammar/diagnostic.hpp"
#include "grammar/parse.hpp"
#include "language/diagnostic_output.hpp"
#include "language/evaluation_error.hpp"
#include "language/evaluator.hpp"
#include "language/name_check.hpp"
#include "language/program_check.hpp"
#include "language/recorded_cell.hpp"
#include "language/run_trace.hpp"

namespace slp {

Session::Session(RunOptions options, std::ostream& out, std::ostream& err, std::istream& in)
    : options_(std::move(options)), out_(out), err_(err), in_(in), definition_paths_(options_.definitions) {}

Session::~Session() = default;

// ---------------------------------------------------------------------------------------------
// The front ends' ways in: a file, a REPL chunk

int Session::run_file(const std::string& path, const FileText* read) {
  const auto started = std::chrono::steady_clock::now();
  // `slp run -` reads standard input, named `<stdin>` in messages as `slp check -` names it.
  const std::string name = path == "-" ? "<stdin>" : path;
  const FileText file = read ? *read : read_file_text(path);
  if (!file.text) {
    err_ << fmt::format("{}: error: cannot read: {}\n", name, file.error);
    return 2;
  }
  const SourceFile& source = sources_.add(name, *file.text);
  const std::filesystem::path folder =
      path == "-" ? std::filesystem::current_path() : std::filesystem::path(path).parent_path();
  return interpret({source, folder, true, path, name, std::nullopt, started});
}

bool Session::execute(const std::string& text, const std::string& name, const std::filesystem::path& folder,
                      std::optional<int> cycle) {
  const SourceFile& source = sources_.add(name, text);
  return interpret({source, folder, false, {}, name, cycle, {}}) == 0;
}

// ---------------------------------------------------------------------------------------------
// Check, then run

int Session::interpret(const Chunk& chunk) {
  stop_status_ = 0;
  stop_emergency_ = false;
  CheckedProgram checked = chunk.whole_program ? check_program(chunk) : check_chunk(chunk);
  // A run known to stop does not start (language.md, MOVE): the check's warnings on motions every
  // run reaches become errors once the cell has started, unless it gave the state a position.
  if (!has_errors(checked.diagnostics)) {
    std::erase_if(checked.diagnostics, [&checked](const Diagnostic& d) {
      return std::any_of(
          checked.certain_stops.begin(), checked.certain_stops.end(), [&d](const CertainStop& c) {
            return c.warning.message == d.message && c.warning.range.begin.line == d.range.begin.line &&
                   c.warning.range.begin.column == d.range.begin.column;
          });
    });
  } else {
    checked.certain_stops.clear();
  }
  print_diagnostics(checked.diagnostics, sources_, err_);
  if (checked.unreadable_definition_file) return 2;
  if (has_errors(checked.diagnostics)) return 1;
  auto program = std::make_unique<Program>(std::move(checked.program));
  if (chunk.whole_program) {
    if (checked.statement_count == 0) {
      err_ << fmt::format("{}: warning: the program has no statements: nothing runs\n", chunk.name);
    }
    if (const int status = outputs_.prepare(chunk.path, checked.records.files, options_, err_); status != 0)
      return status;
    definitions_ = std::move(checked.cell);
    variables_.slots = std::move(checked.variable_slots);
    tasks_.slots = std::move(checked.task_slots);
    variables_.size_to_slots();
    tasks_.size_to_slots();
    bindings_ = std::move(checked.bindings);
  } else {
    bindings_.add(checked.bindings);  // the earlier chunks' tasks keep theirs
  }
  tasks_.define(*program, bindings_);
  // A REPL's cell on the bus is reached at the first statement that needs it (the evaluator's).
  if (!live_ && (chunk.whole_program || !options_.remote)) {
    if (const int status = start_cell(chunk.whole_program); status != 0) return status;
  }
  if (chunk.whole_program && refuse_certain_stops(checked.certain_stops)) {
    outputs_.finish(options_, err_);
    outputs_.finish_record(options_, err_);
    return 1;
  }
  const int status = chunk.whole_program ? run_cycles(*program, chunk) : run_chunk(*program, chunk);
  kept_programs_.push_back(std::move(program));
  return status;
}

bool Session::refuse_certain_stops(const std::vector<CertainStop>& stops) {
  std::vector<Diagnostic> errors;
  for (const CertainStop& stop : stops) {
    const State* state = states().find(stop.state);
    if (!state || !state->has_position()) errors.push_back(stop.error);
  }
  print_diagnostics(errors, sources_, err_);
  return !errors.empty();
}

CheckedProgram Session::check_program(const Chunk& chunk) {
  return check_program_file(chunk.source, chunk.folder, definition_paths_, sources_);
}

CheckedProgram Session::check_chunk(const Chunk& chunk) {
  CheckedProgram checked;
  ParseResult parsed = parse(chunk.source, next_name_id_);
  next_name_id_ = parsed.program.end_name_id;  // the next chunk's names follow this one's
  checked.diagnostics = std::move(parsed.diagnostics);
  checked.program = std::move(parsed.program);

  // USE in a session replaces that kind of definition file and starts a new cell; a USE of the
  // file in force already changes nothing, so that `:run N` keeps what the cell learned.
  bool uses = false;
  for (const UseStatement* use : use_statements(checked.program, checked.diagnostics)) {
    std::optional<std::string>& slot = use->kind == UseKind::task     ? definition_paths_.task
                                       : use->kind == UseKind::states ? definition_paths_.states
                                                                      : definition_paths_.positions;
    const std::filesystem::path path(use->path.value);
    std::string file = chunk.folder.empty() || path.is_absolute()
                           ? use->path.value
                           : (chunk.folder / path).lexically_normal().string();
    if (slot == file) continue;
    slot = std::move(file);
    uses = true;
  }
  if (uses ||
      (!live_ && (definition_paths_.task || definition_paths_.states || definition_paths_.positions))) {
    end_cell();             // before the definitions it refers to are replaced
    cycles_completed_ = 0;  // a new cell
    DefinitionLoad load = load_definition_files(Program{}, {}, definition_paths_, sources_);
    for (Diagnostic& d : load.diagnostics) checked.diagnostics.push_back(std::move(d));
    if (!has_errors(checked.diagnostics)) definitions_ = build_cell(load.records, checked.diagnostics);
  }
  CheckContext context;
  context.variables = variables_.assigned_keys();
  context.tasks = tasks_.defined_keys();
  context.sources = &sources_;
  context.variable_slots = std::move(variables_.slots);
  context.task_slots = std::move(tasks_.slots);
  CheckResult names = check_names(checked.program, definitions_, checked.diagnostics, std::move(context));
  checked.bindings = std::move(names.bindings);
  variables_.slots = std::move(names.variable_slots);
  tasks_.slots = std::move(names.task_slots);
  variables_.size_to_slots();  // the names the chunk adds have slots, with no value
  tasks_.size_to_slots();
  // The slots the checks bound the states the chunk teaches to (CheckResult::reserved_states).
  if (!has_errors(checked.diagnostics) && definitions_.states) {
    for (const std::string& state_name : names.reserved_states) definitions_.states->reserve(state_name);
  }
  return checked;
}

int Session::start_cell(bool whole_program) {
  try {
    live_.emplace(task(), states(), options_, program_out(), err_, in_, outputs_.record_writer());
    live_->engine().set_observer(&outputs_.observer(options_, err_));
    // A wide trace's rows, MCAP's messages and the events are moments of simulated time (the clock
    // is read from the cell: an exchange too).
    if (outputs_.wants_clock(options_)) {
      outputs_.set_clock([this] { return live_ ? live_->engine().simulated_time_s() : std::nullopt; });
    }
    // A REPL chunk runs in the cycle the session is in.
    if (!whole_program) live_->engine().begin_program_cycle(cycles_completed_ + 1);
    return 0;
  } catch (const EvaluationError& e) {
    // A size function the simulated cell cannot invert: reported where it is defined.
    print_diagnostics({make_error(e.range(), e.what())}, sources_, err_);
  } catch (const RemoteCellFileError& e) {
    err_ << e.what();  // rendered diagnostics of the devices file
  } catch (const std::exception& e) {
    // A slave's words may be in it (the side channel's refusals): control characters escaped.
    err_ << fmt::format("{}: {}\n", whole_program ? "slp run" : "slp repl", printable(e.what()));
  }
  if (!whole_program) {
    end_cell();
    cell_unreachable_ = options_.remote.has_value();
  }
  return 1;
}

bool Session::execute_block(const Block& block, int cycle) {
  const std::function<bool()> start = [this] { return start_cell(false) == 0; };
  EvaluatorContext context{definitions_,     task(),           states(), live_,    start,         variables_,
                           tasks_,           bindings_,        options_, sources_, program_out(), err_,
                           after_statement_, outputs_.events()};
  const ExecutionOutcome outcome = slp::execute_block(block, cycle, context);
  if (outcome.stop_status != 0) {
    stop_status_ = outcome.stop_status;
    stop_emergency_ = outcome.stop_emergency;
  }
  return outcome.ok;
}

int Session::run_cycles(const Program& program, const Chunk& chunk) {
  Engine& engine = live_->engine();
  bool ok = true;
  int cycles_run = 0;
  for (int cycle = 1; cycle <= options_.cycles && ok; ++cycle) {
    if (cycle > 1 && options_.stop && options_.stop->requested() != 0) {
      // A signal between two cycles (while the learned model was written, say): no statement ran,
      // so no line is the place; said of the file.
      const StopRequest& stop = *options_.stop;
      engine.halt_all(stop.emergency());
      stop_status_ = 128 + stop.requested();
      stop_emergency_ = stop.emergency();
      err_ << fmt::format("{}: error: {} between cycles {} and {}: no statement was running\n", chunk.name,
                          stop.reason(), cycle - 1, cycle);
      ok = false;
      break;
    }
    try {
      engine.begin_program_cycle(cycle);
    } catch (const std::exception& e) {
      // The side channel did not take the new cycle (a replay whose record ends before it, a
      // slave gone): no statement runs, so the cycle is the place.
      engine.halt_all(false);
      err_ << fmt::format("{}: error: cycle {} cannot begin: {}\n", chunk.name, cycle, printable(e.what()));
      ok = false;
    }
    if (ok) ok = execute_block(program.statements, cycle);
    if (ok) {
      try {
        engine.end_program_cycle();
      } catch (const std::exception& e) {
        engine.halt_all(false);
        err_ << fmt::format("slp run: {}\n", printable(e.what()));
        ok = false;
      }
    }
    ++cycles_run;
    if (ok) cycles_completed_ = cycles_run;
    if (!ok && stop_status_ == 0) {
      // A runtime error: where in the run it happened, so that it can be run again up to there.
      const std::string covered = cycles_completed_ == 0
                                      ? "no cycle was completed before it"
                                      : fmt::format(
                                            "the report counts the {} program cycle{} completed "
                                            "before it (its pairs, their servos up to the stop)",
                                            cycles_completed_, cycles_completed_ == 1 ? "" : "s");
      err_ << fmt::format("{}: the run stopped in cycle {} of {} (seed {}); {}\n", chunk.name, cycle,
                          options_.cycles, options_.seed, covered);
    }
  }
  int output_status = outputs_.finish(options_, err_);

  RunDescription run;
  run.program = chunk.name;
  run.cycles = ok ? cycles_run : cycles_completed_;  // stopped: the cycles completed
  run.first_seed = run.last_seed = options_.seed;
  run.weighting = std::string(to_string(options_.weighting));
  run.weighting_description = options_.describe_weighting();
  run.estimator = std::string(to_string(options_.effective_estimator()));
  run.feedback = std::string(to_string(options_.effective_feedback()));
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk.started).count();
  run.event_counts = outputs_.event_counts();
  // A stop or a runtime error prints the report so far; an emergency stop prints nothing more
  // (docs/commands.md).
  const bool reported = !stop_emergency_;
  if (reported && options_.reporter && (options_.summary_json || options_.report)) {
    options_.reporter(out_, run, engine, options_.summary_json);
  }
  // The record ends after the report, whose simulated time is an exchange of the run too.
  output_status = std::max(output_status, outputs_.finish_record(options_, err_));
  if (const ReplayCell* replay = live_->replay();
      ok && replay && replay->match() == ReplayMatch::exact && replay->served() < replay->held()) {
    err_ << fmt::format(
        "slp run: warning: the replay answered {} of the {} exchanges of its record ({}): the run that wrote "
        "it went on further\n",
        replay->served(), replay->held(), options_.replay_path);
  }
  if (stop_status_ != 0) return stop_status_;
  return !ok ? 1 : output_status;
}

int Session::run_chunk(const Program& program, const Chunk& chunk) {
  // A cell on the bus may not be reached yet (none of the chunks so far needed it).
  const auto engine = [this]() -> Engine* { return live_ ? &live_->engine() : nullptr; };
  const int this_cycle = chunk.cycle ? *chunk.cycle : cycles_completed_ + 1;
  if (chunk.cycle && engine()) engine()->begin_program_cycle(this_cycle);
  bool ok = execute_block(program.statements, this_cycle);
  if (ok && chunk.cycle) {
    try {
      if (engine()) engine()->end_program_cycle();
      cycles_completed_ = this_cycle;
      if (engine()) engine()->begin_program_cycle(this_cycle + 1);  // the cycle the next chunk runs in
    } catch (const std::exception& e) {
      engine()->halt_all(false);
      err_ << fmt::format("slp repl: {}\n", printable(e.what()));
      ok = false;
    }
  }
  return ok ? 0 : 1;
}

// ---------------------------------------------------------------------------------------------
// The session between chunks

void Session::reset() {
  cycles_completed_ = 0;
  variables_.clear();
  tasks_.clear();
  bindings_.clear();
  kept_programs_.clear();
  end_cell();
  DefinitionLoad load = load_definition_files(Program{}, {}, definition_paths_, sources_);
  std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
  definitions_ = {};
  if (!has_errors(diagnostics)) definitions_ = build_cell(load.records, diagnostics);
  print_diagnostics(diagnostics, sources_, err_);
}

std::size_t Session::name_lookups() const {
  const InstalledTask& installed = task();
  const StateTable& table = definitions_.states ? *definitions_.states : empty_states_;
  return installed.actuators().lookups() + installed.sensors().lookups() + installed.io_channels().lookups() +
         table.lookups() + variables_.slots.lookups() + tasks_.slots.lookups();
}

}  // namespace slp
