#pragma once
// What the `slp define` dialogues share (interpreter/define_command.hpp): each answer read as the
// file being written would read it (the parsers and the cell's checks, with valid stand-ins for
// what is not asked yet), the forms of the answers (one item, a name, a vector of numbers), and
// the file written at the end. One dialogue a file: define_actuator.cpp, define_sensor.cpp,
// define_task.cpp, define_states.cpp.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "interpreter/define_command.hpp"
#include "language/definition_files.hpp"

namespace slp::drafts {

// The name the answers' stand-in files go by; never shown (a reason is the message only).
inline constexpr const char* draft_name = "<definition>";

std::optional<std::string> first_error(const std::vector<Diagnostic>& diagnostics);

// The errors of the definition `text` would be, as the parser and the cell's checks report them.
std::optional<std::string> installed_task_error(const std::string& text);
std::optional<std::string> actuator_file_error(const std::string& text);
std::optional<std::string> sensor_file_error(const std::string& text);
std::optional<std::string> state_file_error(const std::string& text);

// An answer that is one item of a file (a name, a number): no blanks, commas, parentheses or `#`,
// which would make it several items or a comment.
std::optional<std::string> one_item(const std::string& answer, std::string_view what);
// A name answer must be a name as a whole: the parsers would read `länge` as the name `l` and
// something after it.
std::optional<std::string> name_error(const std::string& answer, std::string_view what);

// The numbers of a vector answer: `1 0 0`, `1, 0, 0` or `(1, 0, 0)`; separated as in the files (blanks
// and at most one comma). The numbers themselves are checked where they are placed.
struct VectorAnswer {
  std::vector<std::string> items;
  std::optional<std::string> error;
  std::string text() const { return fmt::format("({})", fmt::join(items, ", ")); }
};
VectorAnswer vector_answer(std::string_view answer);
// A vector of `count` numbers, each checked by the definition files' number rules (a positions
// file's coordinates read them).
std::optional<std::string> numbers_error(const VectorAnswer& vector, std::size_t count);
double number_of(const std::string& item);
// A number computed here (a matrix from angles) as the files write it: the shortest text that
// reads back as the same double, and no `-0`.
std::string format_number(double value);

// Writes the definition atomically; DefineError (2) when it cannot.
void write_definition(const std::filesystem::path& path, const std::string& text);
// The file a definition of `name` is written to: --output, else NAME.EXTENSION here.
std::filesystem::path target_of(const DefineOptions& options, const std::string& name,
                                std::string_view extension);
// Why `path` may not be written (it exists, and no --replace); none when it may.
std::optional<std::string> taken_file(const DefineOptions& options, const std::filesystem::path& path);

// The file of `kind` a program runs against: the command line's, else its USE (relative to the
// program's folder); none when it names none.
std::optional<std::filesystem::path> definition_file_of(const Program& program,
                                                        const std::filesystem::path& folder,
                                                        const DefinitionPaths& paths, UseKind kind);

// A state's taught position as the positions file writes it: its name, six numbers as answered.
struct TaughtPosition {
  std::string state;
  std::vector<std::string> numbers;  // x y z o a t
};
// The text of the positions file `path` (none yet: empty) with `positions` in it, each state's line
// replaced where the file has one, else added at the end; DefineError when the file cannot be read
// or has errors, or the result would not be valid.
std::string positions_file_with(const std::filesystem::path& path,
                                const std::vector<TaughtPosition>& positions);
// Asks the taught position of `state` (six numbers); `optional`: Enter answers none (`numbers`
// empty). Returns the answer.
std::string ask_position(Dialogue& dialogue, const std::string& state, bool optional,
                         std::vector<std::string>& numbers);

// `text` ending with a line break.
std::string ending_line(std::string text);

// Runs a dialogue of the REPL's (`:define`, the offer of a program's missing states): what
// `dialogue` returns, or false after reporting on `err` a dialogue that ended first (DialogueEnded)
// or a definition refused (DefineError, `error: ` and the reason).
template <class Function>
bool reported_in_session(std::ostream& err, Function&& dialogue) {
  try {
    return dialogue();
  } catch (const DialogueEnded& e) {
    err << e.what() << '\n';
  } catch (const DefineError& e) {
    err << "error: " << e.what() << '\n';
  }
  return false;
}

}  // namespace slp::drafts
