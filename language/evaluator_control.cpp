// The statements of control flow (language.md, *IF*, *REPEAT*, *FOR*, *WHILE*, *TASK*) and of
// error recovery (*TRY*, *SAFETY*): the blocks they run, a PERFORM's frame, the ON handlers with
// RETRY and RAISE, and the SAFETY levels in force.
#include "language/evaluator_impl.hpp"

#include <fmt/format.h>

#include <exception>

#include "language/scope_exit.hpp"

namespace slp::evaluation {

namespace {

// How deep PERFORM may nest (a task that performs itself would otherwise exhaust the stack).
constexpr int max_perform_depth = 100;
// How many blocks may be running one inside the other, across PERFORMs: each is a frame of stack
// (about 0.1 KiB, 0.6 KiB under AddressSanitizer), and 100 PERFORMs through the 100 blocks the
// parser allows would take 7 MiB of the usual 8 MiB under AddressSanitizer (language.md, tasks).
constexpr int max_running_blocks = 1000;

}  // namespace

void Evaluator::run(const IfStatement& n, const Statement&) {
  for (const IfBranch& b : n.branches) {
    if (evaluate_test(b.test, *this)) {
      block(b.body);
      return;
    }
  }
  if (n.else_body) block(*n.else_body);
}

void Evaluator::run(const RepeatStatement& n, const Statement&) {
  const long long count = whole(n.count, "a loop count", 0, max_loop_count);
  for (long long i = 0; i < count; ++i) block(n.body);
}

void Evaluator::run(const ForStatement& n, const Statement&) {
  const double from = number(n.from);
  const double to = number(n.to);
  const double step = n.step ? number(*n.step) : 1.0;
  if (step == 0.0) throw EvaluationError(n.step->range, "`STEP 0` never reaches the end of the loop");
  const double rounds = for_rounds(from, to, step);
  if (!(rounds <= max_loop_count)) {
    throw EvaluationError(span_of(n.from, n.step ? *n.step : *n.to),
                          fmt::format("a `FOR` loop goes round at most {} times; this one would go round {} "
                                      "times (from {} to {} in steps of {})",
                                      max_loop_count, rounds_text(rounds), from, to, step));
  }
  const auto count = static_cast<long long>(rounds);
  for (long long i = 0; i < count; ++i) {
    assign(n.variable, from + static_cast<double>(i) * step);
    block(n.body);
  }
}

void Evaluator::run(const WhileStatement& n, const Statement& s) {
  // language.md: guarded by the run's iteration limit.
  long long rounds = 0;
  for (;;) {
    readings_.clear();  // each evaluation of the test reads anew
    if (!evaluate_test(n.test, *this)) break;
    if (++rounds > in_.options.iteration_limit) {
      throw EvaluationError(s.range,
                            fmt::format("`WHILE` went round more than {} times (the iteration limit, "
                                        "--iteration-limit)",
                                        in_.options.iteration_limit));
    }
    block(n.body);
  }
}

void Evaluator::run(const TaskStatement&, const Statement&) {}  // defined before anything runs

void Evaluator::run(const PerformStatement& n, const Statement& s) {
  const TaskStatement* const performed = in_.tasks.nodes[names_.binding(n.task).index];
  if (!performed) throw EvaluationError(n.task.range, fmt::format("unknown task `{}`", n.task.spelling));
  if (perform_depth_ >= max_perform_depth) {
    throw EvaluationError(s.range, fmt::format("`PERFORM {}` nested more than {} deep (does the task perform "
                                               "itself?)",
                                               n.task.spelling, max_perform_depth));
  }
  if (running_blocks_ >= max_running_blocks) {
    throw EvaluationError(s.range, fmt::format("`PERFORM {}` runs inside more than {} blocks, counting those "
                                               "of the tasks that perform it (does the task perform itself?)",
                                               n.task.spelling, max_running_blocks));
  }
  // language.md, *TASK*: the parameters are the task's own variables while it runs; what the
  // names held before comes back after (a recursion's caller keeps its values).
  const TaskStatement& task = *performed;
  if (n.arguments.size() != task.parameters.size()) {
    throw EvaluationError(
        n.task.range,
        fmt::format("task `{}` takes {} argument{}, not {}", task.name.spelling, task.parameters.size(),
                    task.parameters.size() == 1 ? "" : "s", n.arguments.size()));
  }
  std::vector<double> values;
  values.reserve(n.arguments.size());
  for (const Expression& a : n.arguments) values.push_back(number(a));
  // The frame of this PERFORM: what the parameters' slots, and those of the LOCALs it runs,
  // held before (language.md, *TASK*).
  std::vector<SavedVariable> saved;
  saved.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint32_t slot = names_.binding(task.parameters[i]).index;
    saved.push_back({slot, in_.variables.values[slot], in_.variables.assigned[slot]});
    assign(task.parameters[i], values[i]);
  }
  const ScopeExit restore([this, &saved, outer = frame_] {
    for (auto s = saved.rbegin(); s != saved.rend(); ++s) {
      in_.variables.values[s->slot] = s->value;
      in_.variables.assigned[s->slot] = s->assigned;
    }
    frame_ = outer;
  });
  frame_ = &saved;
  ++perform_depth_;
  block(task.body);
  --perform_depth_;
}

void Evaluator::run(const AbortStatement& n, const Statement& s) {
  throw EvaluationError(s.range, fmt::format("ABORT: {}", n.message.value));
}

const FaultHandler* Evaluator::handler_for(const TryStatement& n, FaultKind kind) const {
  for (const FaultHandler& h : n.handlers) {
    for (const FaultKind k : h.kinds) {
      if (k == kind || k == FaultKind::any) return &h;
    }
  }
  return nullptr;
}

void Evaluator::run(const TryStatement& n, const Statement&) {
  long long retries = 0;
  for (;;) {
    const int perform_depth = perform_depth_;
    const int running_blocks = running_blocks_;
    std::exception_ptr fault;
    try {
      block(n.body);
      return;
    } catch (const StopError&) {
      throw;
    } catch (const EvaluationError&) {
      throw;  // the program's own error, not a fault of the cell
    } catch (const RetrySignal&) {
      throw;  // the RETRY of a handler around
    } catch (...) {
      fault = std::current_exception();
    }
    const std::optional<FaultKind> kind = catchable_kind(fault);
    const FaultHandler* handler = kind ? handler_for(n, *kind) : nullptr;
    if (!handler) std::rethrow_exception(fault);
    // The engine has halted every actuator before the fault left it (engine.hpp).
    perform_depth_ = perform_depth;
    running_blocks_ = running_blocks;
    const SourceRange site = fault_site_       ? *fault_site_
                             : failed_reading_ ? *failed_reading_
                             : current_        ? *current_
                                               : SourceRange{};
    fault_site_.reset();
    failed_reading_.reset();
    handling_.push_back(Handling{fault, *kind, message_of(fault), site});
    tell_.fault(site, fault_kind_spelling(*kind), handling_.back().message, true);
    tell_.handler(handler->range, fault_kind_spelling(*kind));
    const ScopeExit pop([this] { handling_.pop_back(); });
    try {
      block(handler->body);
    } catch (const RetrySignal& retry) {
      perform_depth_ = perform_depth;
      running_blocks_ = running_blocks;
      tell_.retry(current_ ? *current_ : handler->range, retries + 1, retry.limit);
      if (retries < retry.limit) {
        ++retries;
        continue;
      }
      raise_again(handling_.back());  // retried as often as allowed: the fault goes on
    }
    return;
  }
}

void Evaluator::raise_again(const Handling& h) {
  engine().halt_all(false);  // a handler may have moved: halted again before the fault goes on
  fault_site_ = h.site;
  std::rethrow_exception(h.fault);
}

void Evaluator::run(const RetryStatement& n, const Statement& s) {
  const long long limit = whole(n.limit, "a number of retries", 0, max_loop_count);
  if (handling_.empty()) throw EvaluationError(s.range, "`RETRY` runs only in an `ON` handler");
  throw RetrySignal{limit};
}

void Evaluator::run(const RaiseStatement&, const Statement& s) {
  if (handling_.empty()) throw EvaluationError(s.range, "`RAISE` runs only in an `ON` handler");
  tell_.raise(s.range, fault_kind_spelling(handling_.back().kind), handling_.back().message);
  raise_again(handling_.back());
}

void Evaluator::run(const SafetyStatement& n, const Statement&) {
  safeties_.push_back(&n);
  const ScopeExit pop([this] { safeties_.pop_back(); });
  block(n.body);
}

}  // namespace slp::evaluation
