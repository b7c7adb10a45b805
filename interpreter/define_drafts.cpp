#include "interpreter/define_drafts.hpp"

#include <charconv>

#include "grammar/definition_parse.hpp"
#include "language/cell_builder.hpp"
#include "runtime/file_system.hpp"

namespace slp::drafts {

namespace fs = std::filesystem;

// --- Checking: the answers so far read as the file would be -----------------------------------------

std::optional<std::string> first_error(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) {
    if (d.severity == Severity::error) return d.message;
  }
  return std::nullopt;
}

// The errors of the definition `text` would be, as the parser and then the cell's checks on what it
// gives (`into`, the records' field it fills) report them.
template <typename Parse, typename Field>
std::optional<std::string> built_draft_error(const std::string& text, Parse parse,
                                             Field DefinitionRecords::*into) {
  const SourceFile file(draft_name, text);
  auto result = parse(file);
  if (auto error = first_error(result.diagnostics)) return error;
  DefinitionRecords records;
  records.*into = std::move(result.record);
  std::vector<Diagnostic> diagnostics;
  build_cell(records, diagnostics);
  return first_error(diagnostics);
}

std::optional<std::string> installed_task_error(const std::string& text) {
  return built_draft_error(text, parse_installed_task, &DefinitionRecords::task);
}

std::optional<std::string> actuator_file_error(const std::string& text) {
  const SourceFile file(draft_name, text);
  return first_error(parse_actuator_file(file).diagnostics);
}

std::optional<std::string> sensor_file_error(const std::string& text) {
  const SourceFile file(draft_name, text);
  return first_error(parse_sensor_file(file).diagnostics);
}

std::optional<std::string> state_file_error(const std::string& text) {
  return built_draft_error(text, parse_state_file, &DefinitionRecords::states);
}

// An answer that is one item of a file (a name, a number): no blanks, commas, parentheses or `#`,
// which would make it several items or a comment.
std::optional<std::string> one_item(const std::string& answer, std::string_view what) {
  if (answer.find_first_of(" \t,()#") == std::string::npos) return std::nullopt;
  return fmt::format("expected {}, found `{}`", what, answer);
}

// A name answer must be a name as a whole: the parsers would read `länge` as the name `l` and
// something after it.
std::optional<std::string> name_error(const std::string& answer, std::string_view what) {
  if (auto e = one_item(answer, fmt::format("{}", what))) return e;
  const SourceFile file(draft_name, fmt::format("{} (0, 0, 0, 0, 0, 0)\n", answer));
  const DefinitionResult<PositionsFileRecord> result = parse_positions_file(file);
  if (result.record && result.record->positions.size() == 1 &&
      result.record->positions[0].name.spelling == answer) {
    return std::nullopt;
  }
  return fmt::format("expected {}, found `{}`", what, answer);
}

VectorAnswer vector_answer(std::string_view answer) {
  VectorAnswer result;
  std::string_view inside = answer;
  const bool opens = !inside.empty() && inside.front() == '(';
  const bool closes = !inside.empty() && inside.back() == ')';
  if (opens != closes) {
    result.error = fmt::format("expected numbers, in parentheses or without, found `{}`", answer);
    return result;
  }
  if (opens) inside = inside.substr(1, inside.size() - 2);
  if (inside.find_first_of("()#") != std::string_view::npos) {
    result.error = fmt::format("expected numbers separated by blanks or a comma, found `{}`", answer);
    return result;
  }
  bool comma = true;  // a comma may not come first
  std::string item;
  const auto flush = [&] {
    if (item.empty()) return;
    result.items.push_back(item);
    item.clear();
    comma = false;
  };
  for (const char c : inside) {
    if (c == ' ' || c == '\t') {
      flush();
    } else if (c == ',') {
      flush();
      if (comma) {
        result.error = fmt::format("expected a number before `,` in `{}`", answer);
        return result;
      }
      comma = true;
    } else {
      item += c;
    }
  }
  flush();
  if (comma && !result.items.empty())
    result.error = fmt::format("expected a number after the last `,` in `{}`", answer);
  if (result.items.empty()) result.error = fmt::format("expected numbers, found `{}`", answer);
  return result;
}

// A vector of `count` numbers, each checked by the definition files' number rules (a positions
// file's coordinates read them).
std::optional<std::string> numbers_error(const VectorAnswer& vector, std::size_t count) {
  if (vector.error) return vector.error;
  if (vector.items.size() != count) {
    return fmt::format("expected {} numbers, found {}", count, vector.items.size());
  }
  for (const std::string& item : vector.items) {
    const SourceFile file(draft_name, fmt::format("n ({}, 0, 0, 0, 0, 0)\n", item));
    if (auto error = first_error(parse_positions_file(file).diagnostics)) return error;
  }
  return std::nullopt;
}

double number_of(const std::string& item) {
  double value = 0;
  std::string_view text = item;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// A number computed here (a matrix from angles) as the files write it: the shortest text that
// reads back as the same double, and no `-0`.
std::string format_number(double value) {
  if (value == 0.0) value = 0.0;
  return fmt::format("{}", value);
}

void write_definition(const fs::path& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const AtomicWriteError& e) {
    throw DefineError(fmt::format("cannot write `{}`: {}", path.string(), e.what()), 2);
  }
}

// The file a definition of `name` is written to: --output, else NAME.EXTENSION here.
fs::path target_of(const DefineOptions& options, const std::string& name, std::string_view extension) {
  if (options.output) return *options.output;
  return fs::path(fmt::format("{}.{}", name, extension));
}

std::optional<std::string> taken_file(const DefineOptions& options, const fs::path& path) {
  std::error_code error;
  if (options.replace || fs::symlink_status(path, error).type() == fs::file_type::not_found)
    return std::nullopt;
  return fmt::format("`{}` exists already (`--replace` writes over it)", path.string());
}

std::string ending_line(std::string text) {
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

}  // namespace slp::drafts
