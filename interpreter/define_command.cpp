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

// A sensor defined here has at most this many attributes (the example cells have one to three):
// each is a few questions, and a count typed by mistake (`2000`) should not start thousands.
constexpr unsigned long long most_attributes = 100;

// The name the answers' stand-in files go by; never shown (a reason is the message only).
constexpr const char* draft_name = "<definition>";

// --- Checking: the answers so far read as the file would be -----------------------------------------

std::optional<std::string> first_error(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) {
    if (d.severity == Severity::error) return d.message;
  }
  return std::nullopt;
}

// The errors of the definition `text` would be, as the parser and the cell's checks report them.
std::optional<std::string> installed_task_error(const std::string& text) {
  const SourceFile file(draft_name, text);
  DefinitionResult<InstalledTaskRecord> result = parse_installed_task(file);
  if (auto error = first_error(result.diagnostics)) return error;
  DefinitionRecords records;
  records.task = std::move(result.record);
  std::vector<Diagnostic> diagnostics;
  build_cell(records, diagnostics);
  return first_error(diagnostics);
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
  const SourceFile file(draft_name, text);
  DefinitionResult<StateFileRecord> result = parse_state_file(file);
  if (auto error = first_error(result.diagnostics)) return error;
  DefinitionRecords records;
  records.states = std::move(result.record);
  std::vector<Diagnostic> diagnostics;
  build_cell(records, diagnostics);
  return first_error(diagnostics);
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

// The numbers of a vector answer: `1 0 0`, `1, 0, 0` or `(1, 0, 0)`; separated as in the files (blanks
// and at most one comma). The numbers themselves are checked where they are placed.
struct VectorAnswer {
  std::vector<std::string> items;
  std::optional<std::string> error;
  std::string text() const { return fmt::format("({})", fmt::join(items, ", ")); }
};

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

// --- Actuators ------------------------------------------------------------------------------------------

struct ActuatorDraft {
  std::string name = "actuator";
  std::string address = "0";
  std::string resolution_translational = "0";
  std::string resolution_rotational = "0";
  std::string repeatability_translational = "0";
  std::string repeatability_rotational = "0";

  std::string file() const {
    return fmt::format("{}, {}\n{}, {}\n{}, {}\n", name, address, resolution_translational,
                       resolution_rotational, repeatability_translational, repeatability_rotational);
  }
  // As an installed task would hold it: the cell's checks (the limits, no negative resolution, no
  // actuator called `world`) are the task's.
  std::string installed() const { return fmt::format("0\n1\n{}", file()); }
  std::optional<std::string> error() const {
    if (auto e = actuator_file_error(file())) return e;
    return installed_task_error(installed());
  }
};

// --- Sensors -------------------------------------------------------------------------------------------

struct AttributeDraft {
  std::string name;
  std::string translation = "(0, 0, 0)";
  std::string rotation_axis = "(0, 0, 0)";
  std::string size;   // empty: the sensor's
  std::string range;  // `LOW to HIGH`; empty: any reading
  std::string met;    // empty: 0
};

struct SensorDraft {
  std::string name = "sensor";
  std::string address = "0";
  std::string activation = "0";
  std::string count;  // as answered; empty: the number of attributes
  std::vector<AttributeDraft> attributes;
  std::string noise = "(0, 0, 0, 0, 0, 0)";
  std::string size;  // empty: none

  std::string count_text() const { return count.empty() ? std::to_string(attributes.size()) : count; }
  std::string extension_lines() const {
    std::string text;
    if (!size.empty()) text += fmt::format("size {}\n", size);
    for (const AttributeDraft& a : attributes) {
      if (!a.size.empty()) text += fmt::format("size {}: {}\n", a.name, a.size);
    }
    for (const AttributeDraft& a : attributes) {
      if (!a.range.empty()) text += fmt::format("range {}: {}\n", a.name, a.range);
    }
    for (const AttributeDraft& a : attributes) {
      if (!a.met.empty()) text += fmt::format("met {}: {}\n", a.name, a.met);
    }
    return text;
  }
  std::string corrections() const {
    std::string text;
    for (const AttributeDraft& a : attributes)
      text += fmt::format("{}, {}\n", a.translation, a.rotation_axis);
    return text;
  }
  std::string file() const {
    std::vector<std::string> names;
    for (const AttributeDraft& a : attributes) names.push_back(a.name);
    return fmt::format("{}, {}, {}, {}\n{}\n{}{}\n{}", name, address, activation, count_text(),
                       fmt::join(names, ", "), corrections(), noise, extension_lines());
  }
  std::string installed() const {
    std::string names;
    for (const AttributeDraft& a : attributes) names += a.name + "\n";
    return fmt::format("1\n{}\ndynamic\n{} {} {}\n{}{}{}\n{}0\n", name, address, activation, count_text(),
                       names, corrections(), noise, extension_lines());
  }
  std::optional<std::string> error() const {
    if (auto e = sensor_file_error(file())) return e;
    return installed_task_error(installed());
  }
};

// A stand-in attribute name no answer has taken.
std::string stand_in_name(const SensorDraft& draft, std::size_t index) {
  std::string name = fmt::format("attribute-{}", index + 1);
  for (;;) {
    const bool taken =
        std::any_of(draft.attributes.begin(), draft.attributes.end(),
                    [&](const AttributeDraft& a) { return name_key(a.name) == name_key(name); });
    if (!taken) return name;
    name += "x";
  }
}

// The attributes from `first` on get stand-in names again, none clashing with an answer.
void renew_stand_ins(SensorDraft& draft, std::size_t first) {
  for (std::size_t j = first; j < draft.attributes.size(); ++j) {
    draft.attributes[j].name.clear();
    draft.attributes[j].name = stand_in_name(draft, j);
  }
}

// --- Relationships --------------------------------------------------------------------------------------

using Matrix = std::array<std::array<std::string, 4>, 4>;

std::string block_text(const std::string& header, const Matrix& m) {
  std::size_t width = 0;
  for (const auto& row : m) {
    for (const std::string& entry : row) width = std::max(width, entry.size());
  }
  std::string text = header + "\n";
  for (const auto& row : m) {
    for (const std::string& entry : row) text += fmt::format(" {:>{}}", entry, width + 1);
    text += "\n";
  }
  return text;
}

Matrix identity_matrix() {
  return {{{"1", "0", "0", "0"}, {"0", "1", "0", "0"}, {"0", "0", "1", "0"}, {"0", "0", "0", "1"}}};
}

// Trans(x, y, z) · Rz(o) · Ry(a) · Rz(t): the pose convention of the taught positions. Entries
// within 1e-12 of a whole number are that number, so that quarter turns give exact 0 and ±1
// (cos 90° is 6e-17); the cell makes the rotation exactly orthonormal when it is built.
Matrix matrix_from(const VectorAnswer& translation, const VectorAnswer& angles) {
  const Eigen::Matrix3d R =
      zyz_rotation(number_of(angles.items[0]), number_of(angles.items[1]), number_of(angles.items[2]));
  Matrix m;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      double value = R(static_cast<int>(i), static_cast<int>(j));
      if (std::abs(value - std::round(value)) < 1e-12) value = std::round(value);
      m[i][j] = format_number(value);
    }
    m[i][3] = translation.items[i];
  }
  m[3] = {"0", "0", "0", "1"};
  return m;
}

}  // namespace

// --- The dialogues --------------------------------------------------------------------------------------

std::string define_actuator(Dialogue& dialogue, const DefineOptions& options) {
  ActuatorDraft draft;
  const auto field = [&](std::string ActuatorDraft::*member, std::string_view what) {
    return [&draft, member, what](const std::string& answer) -> std::optional<std::string> {
      if (auto e = one_item(answer, what)) return e;
      ActuatorDraft trial = draft;
      trial.*member = answer;
      return trial.error();
    };
  };
  draft.name = dialogue.ask({"the actuator's name", {}, {}},
                            [&](const std::string& answer) -> std::optional<std::string> {
                              if (auto e = name_error(answer, "the name of an actuator")) return e;
                              if (auto e = field(&ActuatorDraft::name, "a single name")(answer)) return e;
                              return taken_file(options, target_of(options, answer, "act"));
                            });
  const std::string& n = draft.name;
  draft.address = dialogue.ask({fmt::format("the bus address of `{}` (0-255)", n), {}, {}},
                               field(&ActuatorDraft::address, "a single whole number"));
  draft.resolution_translational =
      dialogue.ask({fmt::format("the translational resolution of `{}` (mm)", n), {}, {}},
                   field(&ActuatorDraft::resolution_translational, "a single number"));
  draft.resolution_rotational =
      dialogue.ask({fmt::format("the rotational resolution of `{}` (degrees)", n), {}, {}},
                   field(&ActuatorDraft::resolution_rotational, "a single number"));
  draft.repeatability_translational =
      dialogue.ask({fmt::format("the translational repeatability of `{}` (mm)", n), {}, {}},
                   field(&ActuatorDraft::repeatability_translational, "a single number"));
  draft.repeatability_rotational =
      dialogue.ask({fmt::format("the rotational repeatability of `{}` (degrees)", n), {}, {}},
                   field(&ActuatorDraft::repeatability_rotational, "a single number"));
  if (auto e = draft.error()) throw DefineError(fmt::format("the actuator is not valid: {}", *e), 1);
  const fs::path path = target_of(options, draft.name, "act");
  dialogue.finish();
  write_definition(path, draft.file());
  return path.string();
}

std::string define_sensor(Dialogue& dialogue, const DefineOptions& options) {
  SensorDraft draft;
  const auto check = [&draft](const std::function<void(SensorDraft&, const std::string&)>& set) {
    return [&draft, set](const std::string& answer) -> std::optional<std::string> {
      SensorDraft trial = draft;
      set(trial, answer);
      return trial.error();
    };
  };
  const auto item = [&check](std::string SensorDraft::*member, std::string_view what) {
    return [check, member, what](const std::string& answer) -> std::optional<std::string> {
      if (auto e = one_item(answer, what)) return e;
      return check([member](SensorDraft& d, const std::string& a) { d.*member = a; })(answer);
    };
  };
  const auto vector = [&check](const std::function<std::string&(SensorDraft&)>& slot) {
    return [check, slot](const std::string& answer) -> std::optional<std::string> {
      const VectorAnswer v = vector_answer(answer);
      if (v.error) return v.error;
      return check([slot, text = v.text()](SensorDraft& d, const std::string&) { slot(d) = text; })(answer);
    };
  };
  // A direction or an axis: `0 0 0` has none (the file would read it as no correction at all).
  const auto unit = [&vector](const std::function<std::string&(SensorDraft&)>& slot) {
    return [checked = vector(slot)](const std::string& answer) -> std::optional<std::string> {
      if (auto e = checked(answer)) return e;
      const VectorAnswer v = vector_answer(answer);
      if (std::any_of(v.items.begin(), v.items.end(),
                      [](const std::string& i) { return number_of(i) != 0.0; }))
        return std::nullopt;
      return fmt::format(
          "`{}` has no direction: a unit vector has length 1 (for no correction answer `n` "
          "to the correction)",
          answer);
    };
  };

  draft.name = dialogue.ask({"the sensor's name", {}, {}},
                            [&](const std::string& answer) -> std::optional<std::string> {
                              if (auto e = name_error(answer, "the name of a sensor")) return e;
                              if (auto e = item(&SensorDraft::name, "a single name")(answer)) return e;
                              return taken_file(options, target_of(options, answer, "sen"));
                            });
  const std::string n = draft.name;
  draft.address = dialogue.ask({fmt::format("the bus address of `{}` (0-255)", n), {}, {}},
                               item(&SensorDraft::address, "a single whole number"));
  draft.activation = dialogue.ask({fmt::format("the activation number of `{}`", n), {}, {}},
                                  item(&SensorDraft::activation, "a single whole number"));
  const std::string count = dialogue.ask(
      {fmt::format("the number of attributes of `{}`", n), "1", {}},
      [&](const std::string& answer) -> std::optional<std::string> {
        if (auto e = one_item(answer, "a single whole number")) return e;
        unsigned long long value = 0;
        const auto [end, error] = std::from_chars(answer.data(), answer.data() + answer.size(), value);
        if (error != std::errc() || end != answer.data() + answer.size()) {
          SensorDraft trial = draft;
          trial.count = answer;
          if (auto e = sensor_file_error(trial.file())) return e;
          return fmt::format("expected a whole number, found `{}`", answer);
        }
        if (value == 0) return std::string("a sensor reads at least 1 attribute, not 0");
        if (value > most_attributes) {
          return fmt::format("a sensor defined here has at most {} attributes, not {}", most_attributes,
                             answer);
        }
        return std::nullopt;
      });
  const std::size_t attributes = std::stoul(count);
  draft.count = count;
  for (std::size_t i = 0; i < attributes; ++i)
    draft.attributes.push_back(AttributeDraft{stand_in_name(draft, i), "(0, 0, 0)", "(0, 0, 0)", "", "", ""});
  for (std::size_t i = 0; i < attributes; ++i) {
    draft.attributes[i].name =
        dialogue.ask({fmt::format("the name of attribute {} of `{}`", i + 1, n), {}, {}},
                     [&, i](const std::string& answer) -> std::optional<std::string> {
                       if (auto e = name_error(answer, "the name of an attribute")) return e;
                       SensorDraft trial = draft;
                       // The stand-ins after this one must not clash with it.
                       trial.attributes[i].name = answer;
                       renew_stand_ins(trial, i + 1);
                       return trial.error();
                     });
    renew_stand_ins(draft, i + 1);
  }
  for (std::size_t i = 0; i < attributes; ++i) {
    const std::string a = draft.attributes[i].name;
    const std::string kind = dialogue.choose(
        {fmt::format("the correction of `{}`: a translation (t), a rotation (r), a rotation about a shifted "
                     "origin (s) or none (n)",
                     a),
         "t",
         {}},
        {"t", "r", "s", "n"});
    const auto translation = [i](SensorDraft& d) -> std::string& { return d.attributes[i].translation; };
    const auto axis = [i](SensorDraft& d) -> std::string& { return d.attributes[i].rotation_axis; };
    if (kind == "t") {
      draft.attributes[i].translation =
          vector_answer(
              dialogue.ask({fmt::format("the direction of `{}`'s translation (x y z, a unit vector, "
                                        "sensor frame)",
                                        a),
                            {},
                            {}},
                           unit(translation)))
              .text();
    } else if (kind == "r" || kind == "s") {
      draft.attributes[i].rotation_axis =
          vector_answer(
              dialogue.ask(
                  {fmt::format("the axis of `{}`'s rotation (x y z, a unit vector, sensor frame)", a),
                   {},
                   {}},
                  unit(axis)))
              .text();
      if (kind == "s") {
        draft.attributes[i].translation =
            vector_answer(
                dialogue.ask({fmt::format("a point on the axis of `{}`'s rotation (x y z, mm, sensor "
                                          "frame)",
                                          a),
                              {},
                              {}},
                             vector(translation)))
                .text();
      }
    }
  }
  draft.noise =
      vector_answer(dialogue.ask({fmt::format("the measurement noise variance of `{}` (x y z o a t, "
                                              "sensor frame)",
                                              n),
                                  {},
                                  {}},
                                 vector([](SensorDraft& d) -> std::string& { return d.noise; })))
          .text();
  if (dialogue.confirm(
          {fmt::format("extension lines for `{}` (size functions, reading ranges, met bands)?", n),
           "n",
           {}})) {
    const auto line = [&check](const std::function<std::string&(SensorDraft&)>& slot) {
      return [check, slot](const std::string& answer) -> std::optional<std::string> {
        if (answer.find('#') != std::string::npos)
          return fmt::format("an answer has no comment (`#`): `{}`", answer);
        return check([slot](SensorDraft& d, const std::string& a) { slot(d) = a; })(answer);
      };
    };
    draft.size = dialogue.ask(
        {fmt::format("the size function of every attribute of `{}` (an expression in `error`)", n), "",
         "none"},
        line([](SensorDraft& d) -> std::string& { return d.size; }));
    for (std::size_t i = 0; i < attributes; ++i) {
      const std::string a = draft.attributes[i].name;
      draft.attributes[i].size = dialogue.ask(
          {fmt::format("the size function of `{}`", a), "", draft.size.empty() ? "none" : "the sensor's"},
          line([i](SensorDraft& d) -> std::string& { return d.attributes[i].size; }));
      draft.attributes[i].range = dialogue.ask(
          {fmt::format("the permitted reading range of `{}` (LOW to HIGH)", a), "", "any reading"},
          line([i](SensorDraft& d) -> std::string& { return d.attributes[i].range; }));
      draft.attributes[i].met = dialogue.ask(
          {fmt::format("the band within which `{}` counts as met (sensor units)", a), "", "0"},
          [&, i](const std::string& answer) -> std::optional<std::string> {
            if (auto e = one_item(answer, "a single number")) return e;
            return check([i](SensorDraft& d, const std::string& v) { d.attributes[i].met = v; })(answer);
          });
    }
  }
  if (auto e = draft.error()) throw DefineError(fmt::format("the sensor is not valid: {}", *e), 1);
  const fs::path path = target_of(options, draft.name, "sen");
  dialogue.finish();
  write_definition(path, draft.file());
  return path.string();
}

namespace {

// A definition file named by an answer, parsed: its text in the installed task's form, or the reason
// it will not do.
struct DeviceFile {
  std::string name;       // the device's name as spelled
  std::string installed;  // its description in an installed task (the sensor's kind: {kind})
  std::optional<std::string> error;
};

std::size_t offset_of(const SourceFile& file, SourcePosition position) {
  const std::string_view line = file.line(position.line);
  return static_cast<std::size_t>(line.data() - file.text().data()) +
         static_cast<std::size_t>(position.column - 1);
}

std::string ending_line(std::string text) {
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

template <class Record>
std::optional<std::string> file_errors(const std::string& path, const DefinitionResult<Record>& result) {
  std::size_t errors = 0;
  const Diagnostic* first = nullptr;
  for (const Diagnostic& d : result.diagnostics) {
    if (d.severity != Severity::error) continue;
    if (!first) first = &d;
    ++errors;
  }
  if (!first) return std::nullopt;
  return fmt::format("`{}` has errors: {}:{}:{}: {}{}", path, path, first->range.begin.line,
                     first->range.begin.column, first->message,
                     errors > 1 ? fmt::format(" (and {} more)", errors - 1) : std::string());
}

DeviceFile read_device_file(const std::string& path, bool sensor) {
  DeviceFile device;
  const FileText text = read_file_text(path);
  if (!text.text) {
    device.error = fmt::format("cannot read `{}`: {}", path, text.error);
    return device;
  }
  const SourceFile file(path, *text.text);
  if (sensor) {
    const DefinitionResult<SensorRecord> result = parse_sensor_file(file);
    device.error = file_errors(path, result);
    if (device.error) return device;
    device.name = result.record->name.spelling;
    // The file's own text, with the kind after the name: its numbers stay as written.
    const std::string_view all = file.text();
    const std::size_t name_end = offset_of(file, result.record->name.range.end);
    const std::size_t address = offset_of(file, result.record->address_range.begin);
    device.installed = fmt::format("{}\n{{kind}}\n{}", all.substr(0, name_end),
                                   ending_line(std::string(all.substr(address))));
  } else {
    const DefinitionResult<ActuatorRecord> result = parse_actuator_file(file);
    device.error = file_errors(path, result);
    if (device.error) return device;
    device.name = result.record->name.spelling;
    device.installed = ending_line(std::string(file.text()));
  }
  return device;
}

struct TaskSensor {
  DeviceFile file;
  bool is_static = false;
  std::string text() const {
    std::string t = file.installed;
    const std::size_t at = t.find("{kind}");
    return t.replace(at, 6, is_static ? "static" : "dynamic");
  }
};

struct TaskDraft {
  std::vector<TaskSensor> sensors;
  std::vector<DeviceFile> actuators;
  std::vector<std::string> blocks;
  std::set<std::string> world_blocks;  // keys of the static sensors that have theirs

  // With a stand-in `world` block for each static sensor that has none yet.
  std::string text(bool stand_ins) const {
    std::string t = fmt::format("{}\n", sensors.size());
    for (const TaskSensor& s : sensors) t += s.text();
    t += fmt::format("{}\n", actuators.size());
    for (const DeviceFile& a : actuators) t += a.installed;
    for (const std::string& b : blocks) t += b;
    if (stand_ins) {
      for (const TaskSensor& s : sensors) {
        if (s.is_static && !world_blocks.count(name_key(s.file.name))) {
          t += block_text("world " + s.file.name, identity_matrix());
        }
      }
    }
    return t;
  }
};

// One relationship block, as a matrix or a translation and Z-Y-Z angles; none when the pair has none.
std::optional<std::string> ask_relationship(Dialogue& dialogue, const TaskDraft& draft,
                                            const std::string& first, const std::string& sensor,
                                            bool optional) {
  const std::string header = fmt::format("{} {}", first, sensor);
  const std::string form = dialogue.choose(
      {optional
           ? fmt::format(
                 "the relationship `{}`: a matrix (m), a translation and Z-Y-Z angles (t) or none (n)",
                 header)
           : fmt::format("the relationship `{}`: a matrix (m) or a translation and Z-Y-Z angles (t)", header),
       optional ? "n" : "t",
       {}},
      optional ? std::vector<std::string>{"m", "t", "n"} : std::vector<std::string>{"m", "t"});
  if (form == "n") return std::nullopt;
  for (;;) {
    Matrix m = identity_matrix();
    if (form == "m") {
      for (std::size_t row = 0; row < 4; ++row) {
        const std::string answer =
            dialogue.ask({fmt::format("row {} of the matrix of `{}` (4 numbers)", row + 1, header),
                          row == 3 ? std::optional<std::string>("0 0 0 1") : std::nullopt,
                          {}},
                         [](const std::string& a) { return numbers_error(vector_answer(a), 4); });
        const VectorAnswer v = vector_answer(answer);
        std::copy(v.items.begin(), v.items.end(), m[row].begin());
      }
    } else {
      const auto three = [](const std::string& a) { return numbers_error(vector_answer(a), 3); };
      const VectorAnswer translation = vector_answer(dialogue.ask(
          {fmt::format("the translation of `{}` (x y z, mm, {}'s frame)", header, first), "0 0 0", {}},
          three));
      const VectorAnswer angles = vector_answer(dialogue.ask(
          {fmt::format("the Z-Y-Z angles of `{}` (o a t, degrees)", header), "0 0 0", {}}, three));
      m = matrix_from(translation, angles);
    }
    const std::string block = block_text(header, m);
    TaskDraft trial = draft;
    trial.blocks.push_back(block);
    if (first == "world") trial.world_blocks.insert(name_key(sensor));
    const auto error = installed_task_error(trial.text(true));
    if (!error) return block;
    dialogue.reject(*error, "the relationship is asked again");
  }
}

}  // namespace

std::string define_task(Dialogue& dialogue, const DefineOptions& options) {
  TaskDraft draft;
  const fs::path path = options.output ? fs::path(*options.output) : fs::path("itask");
  if (auto taken = taken_file(options, path)) throw DefineError(*taken, 2);  // before any question
  for (std::size_t i = 0;; ++i) {
    DeviceFile device;
    const std::string answer = dialogue.ask({fmt::format("sensor file {}", i + 1), "", "no more sensors"},
                                            [&](const std::string& a) -> std::optional<std::string> {
                                              if (a.empty()) return std::nullopt;
                                              device = read_device_file(a, true);
                                              if (device.error) return device.error;
                                              TaskDraft trial = draft;
                                              trial.sensors.push_back({device, false});
                                              return installed_task_error(trial.text(true));
                                            });
    if (answer.empty()) break;
    const bool is_static =
        dialogue.choose({fmt::format("is `{}` static or dynamic", device.name), "dynamic", {}},
                        {"static", "dynamic"}) == "static";
    draft.sensors.push_back({device, is_static});
  }
  for (std::size_t i = 0;; ++i) {
    DeviceFile device;
    const std::string answer = dialogue.ask({fmt::format("actuator file {}", i + 1), "", "no more actuators"},
                                            [&](const std::string& a) -> std::optional<std::string> {
                                              if (a.empty()) return std::nullopt;
                                              device = read_device_file(a, false);
                                              if (device.error) return device.error;
                                              TaskDraft trial = draft;
                                              trial.actuators.push_back(device);
                                              return installed_task_error(trial.text(true));
                                            });
    if (answer.empty()) break;
    draft.actuators.push_back(device);
  }
  for (const TaskSensor& s : draft.sensors) {
    if (s.is_static) {
      if (auto block = ask_relationship(dialogue, draft, "world", s.file.name, false)) {
        draft.blocks.push_back(*block);
        draft.world_blocks.insert(name_key(s.file.name));
      }
      continue;
    }
    for (const DeviceFile& a : draft.actuators) {
      if (auto block = ask_relationship(dialogue, draft, a.name, s.file.name, true))
        draft.blocks.push_back(*block);
    }
  }
  const std::string text = draft.text(false);
  if (auto e = installed_task_error(text))
    throw DefineError(fmt::format("the installed task is not valid: {}", *e), 1);
  dialogue.finish();
  write_definition(path, text);
  return path.string();
}

namespace {

// The state file a program runs against: --states, else its USE STATES (relative to the program's
// folder); none when it names none.
std::optional<fs::path> state_file_of(const Program& program, const fs::path& folder,
                                      const DefinitionPaths& paths) {
  if (paths.states) return fs::path(*paths.states);
  std::vector<Diagnostic> ignored;
  for (const UseStatement* use : use_statements(program, ignored)) {
    if (use->kind != UseKind::states) continue;
    fs::path path = use->path.value;
    if (path.is_relative()) path = folder / path;
    return path;
  }
  return std::nullopt;
}

struct MissingStates {
  std::optional<fs::path> file;     // the state file in force
  std::vector<std::string> states;  // as the program first spells them
};

// The states `program` names that its state file lacks, found by the checks of `slp check`. Throws
// DefineError after printing the errors of the program or of its definition files.
MissingStates missing_states(const std::string& program, const DefinitionPaths& given, std::ostream& err,
                             bool program_use_wins = false) {
  const std::string name = program == "-" ? "<stdin>" : program;
  const FileText text = read_file_text(program);
  if (!text.text) throw DefineError(fmt::format("cannot read the program `{}`: {}", program, text.error), 2);
  SourceMap sources;
  const SourceFile& source = sources.add(name, *text.text);
  ParseResult parsed = parse(source);
  if (has_errors(parsed.diagnostics)) {
    print_diagnostics(parsed.diagnostics, sources, err);
    throw DefineError(
        fmt::format("the program `{}` has errors; its states are defined once it parses", program), 1);
  }
  const fs::path folder = program == "-" ? fs::current_path() : fs::path(program).parent_path();
  // In a REPL session a program's USE replaces the session's file of that kind (docs/repl.md).
  DefinitionPaths definitions = given;
  if (program_use_wins) {
    std::vector<Diagnostic> ignored;
    for (const UseStatement* use : use_statements(parsed.program, ignored)) {
      if (use->kind == UseKind::task) definitions.task.reset();
      if (use->kind == UseKind::states) definitions.states.reset();
      if (use->kind == UseKind::positions) definitions.positions.reset();
    }
  }
  MissingStates missing;
  missing.file = state_file_of(parsed.program, folder, definitions);
  if (!missing.file) return missing;
  DefinitionPaths paths = definitions;
  paths.missing_states_empty = true;
  DefinitionLoad load = load_definition_files(parsed.program, folder, paths, sources);
  std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
  // The taught positions name the states the file is about to get: not an error here.
  load.records.positions.reset();
  const CellDefinitions cell = build_cell(load.records, diagnostics);
  if (has_errors(diagnostics)) {
    print_diagnostics(diagnostics, sources, err);
    throw DefineError("the definition files have errors; states are defined once they load",
                      load.unreadable_file ? 2 : 1);
  }
  CheckContext context;
  context.sources = &sources;
  context.list_unknown_states = true;
  std::vector<Diagnostic> ignored;
  const CheckResult checked = check_names(parsed.program, cell, ignored, std::move(context));
  // A state named like a device of the cell is not missing but a second thing of one name
  // (`` `feeder` is an I/O device, not a state ``): said, not skipped (issue 24).
  std::erase_if(ignored, [](const Diagnostic& d) { return !d.message.ends_with(", not a state"); });
  if (!ignored.empty()) {
    print_diagnostics(ignored, sources, err);
    throw DefineError("one name is one thing in a cell: a state cannot be named like a device; rename it", 1);
  }
  std::set<std::string> seen;
  for (const Name* use : checked.unknown_states) {
    if (seen.insert(use->key).second) missing.states.push_back(use->spelling);
  }
  return missing;
}

struct StateDraft {
  std::string name;
  std::string departure = "(0, 0, 0, 0, 0, 0)";
  std::string system_noise = "(0, 0, 0, 0, 0, 0)";
  std::string tolerance = "(0, 0, 0, 0, 0, 0)";
  std::string text() const {
    return fmt::format("{} {}\n{}\n{}\n", name, departure, system_noise, tolerance);
  }
};

std::string states_text(const std::string& existing, const std::vector<StateDraft>& states) {
  std::string text = ending_line(existing);
  for (const StateDraft& s : states) {
    if (!text.empty()) text += '\n';
    text += s.text();
  }
  return text;
}

StatesDefined ask_states(Dialogue& dialogue, const MissingStates& missing) {
  StatesDefined result;
  const fs::path& path = *missing.file;
  std::string existing;
  std::error_code error;
  if (fs::symlink_status(path, error).type() != fs::file_type::not_found) {
    const FileText text = read_file_text(path.string());
    if (!text.text)
      throw DefineError(fmt::format("cannot read the state file `{}`: {}", path.string(), text.error), 2);
    existing = *text.text;
  }
  std::vector<StateDraft> drafts;
  for (const std::string& name : missing.states) {
    drafts.push_back({name});
    StateDraft& draft = drafts.back();
    const auto vector = [&](std::string StateDraft::*member) {
      return [&, member](const std::string& answer) -> std::optional<std::string> {
        const VectorAnswer v = vector_answer(answer);
        if (v.error) return v.error;
        std::vector<StateDraft> trial = drafts;
        trial.back().*member = v.text();
        return state_file_error(states_text(existing, trial));
      };
    };
    draft.departure =
        vector_answer(
            dialogue.ask(
                {fmt::format("the departure of `{}` (x y z o a t, mm and degrees)", name), "0 0 0 0 0 0", {}},
                vector(&StateDraft::departure)))
            .text();
    draft.system_noise =
        vector_answer(
            dialogue.ask(
                {fmt::format("the system noise of `{}` (x y z o a t, variance per cycle)", name), {}, {}},
                vector(&StateDraft::system_noise)))
            .text();
    draft.tolerance =
        vector_answer(
            dialogue.ask({fmt::format("the tolerance of `{}` (x y z o a t, mm and degrees)", name), {}, {}},
                         vector(&StateDraft::tolerance)))
            .text();
  }
  const std::string text = states_text(existing, drafts);
  if (auto e = state_file_error(text))
    throw DefineError(fmt::format("the state file is not valid: {}", *e), 1);
  dialogue.finish();
  write_definition(path, text);
  result.file = path.string();
  result.states = missing.states;
  return result;
}

}  // namespace

StatesDefined define_states(Dialogue& dialogue, const DefineOptions& options, std::ostream& err) {
  const MissingStates missing = missing_states(options.program, options.definitions, err);
  if (!missing.file) {
    throw DefineError(
        fmt::format("the program `{}` names no state file: give it `USE STATES \"FILE\"` or use "
                    "--states FILE",
                    options.program),
        2);
  }
  if (missing.states.empty()) {
    dialogue.say(fmt::format("every state `{}` names is in `{}`", options.program, missing.file->string()));
    return {};
  }
  dialogue.say(fmt::format("`{}` lacks {} state{} that `{}` names: {}", missing.file->string(),
                           missing.states.size(), missing.states.size() == 1 ? "" : "s", options.program,
                           fmt::join(missing.states, ", ")));
  return ask_states(dialogue, missing);
}

bool offer_missing_states(const std::string& program, const DefinitionPaths& definitions,
                          AnswerSource& answers, std::ostream& out, std::ostream& err,
                          bool program_use_wins) {
  std::ostringstream quiet;  // the program's errors are the run's to report
  MissingStates missing;
  try {
    missing = missing_states(program, definitions, quiet, program_use_wins);
  } catch (const DefineError&) {
    return false;
  }
  if (!missing.file || missing.states.empty()) return false;
  Dialogue dialogue(answers, out);
  try {
    if (!dialogue.confirm(
            {fmt::format("`{}` lacks state{} {} that `{}` names; define {} now?", missing.file->string(),
                         missing.states.size() == 1 ? "" : "s", fmt::join(missing.states, ", "), program,
                         missing.states.size() == 1 ? "it" : "them"),
             "y",
             {}})) {
      return false;
    }
    const StatesDefined defined = ask_states(dialogue, missing);
    dialogue.say(fmt::format("wrote `{}`", *defined.file));
    return true;
  } catch (const DialogueEnded& e) {
    err << e.what() << '\n';
  } catch (const DefineError& e) {
    err << "error: " << e.what() << '\n';
  }
  return false;
}

namespace {
std::unique_ptr<LineEditor> terminal_editor();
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
        if (defined.file) dialogue.say(fmt::format("wrote `{}`", *defined.file));
        // What is still missing, if anything, in `slp check`'s words.
        CheckOptions check;
        check.files = {options.program};
        check.definitions = options.definitions;
        const int status = run_check(check, out, err);
        if (status == 0) dialogue.say(fmt::format("`slp check {}`: no errors", options.program));
        return status;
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
  const std::string usage = "`:define` takes actuator [FILE], sensor [FILE], task [FILE] or states PROGRAM";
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
  } else {
    err << "error: " << usage << '\n';
    return false;
  }
  if (options.kind != DefineKind::states && given.size() == 2) {
    options.output = given[1];
    std::error_code error;
    if (fs::symlink_status(given[1], error).type() != fs::file_type::not_found) {
      err << fmt::format("error: `{}` exists already\n", given[1]);
      return false;
    }
  }
  Dialogue dialogue(answers, out);
  try {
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
            fmt::format("wrote `{}`; the session's states are those it started with (a new `slp repl` "
                        "reads the file)",
                        *defined.file));
        return true;
      }
    }
  } catch (const DialogueEnded& e) {
    err << e.what() << '\n';
  } catch (const DefineError& e) {
    err << "error: " << e.what() << '\n';
  }
  return false;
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
  CLI::App* define = app.add_subcommand(
      "define", "Write a definition file by answering questions: actuator, sensor, task, or states PROGRAM");
  define->add_option("kind", arguments.kind, "actuator, sensor, task or states")->required();
  define->add_option("program", arguments.program,
                     "With states: the program whose missing states are asked for");
  define->add_option(
      "--output", arguments.output,
      "The file to write (default NAME.act, NAME.sen, itask; states: the program's state file)");
  define->add_option("--answers", arguments.answers,
                     "Read the answers from FILE, one per line (`-`: standard input)");
  define->add_flag("--replace", arguments.replace, "Write over an existing file");
  define->add_option("--task", arguments.definitions.task,
                     "With states: installed task file (overrides USE TASK)");
  define->add_option("--states", arguments.definitions.states,
                     "With states: state file (overrides USE STATES)");
  define->add_option("--positions", arguments.definitions.positions,
                     "With states: taught positions file (overrides USE POSITIONS)");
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
  } else {
    return usage(fmt::format("`slp define` takes actuator, sensor, task or states PROGRAM, not `{}`", kind));
  }
  if (options.kind == DefineKind::states) {
    if (arguments.program.empty())
      return usage("`slp define states` needs the program: `slp define states PROGRAM`");
    if (arguments.program == "-") {
      return usage("`slp define states` reads the program from a file (standard input may hold the answers)");
    }
    if (arguments.output)
      return usage("--output does not apply to states: they go to the program's state file");
    if (arguments.replace)
      return usage("--replace does not apply to states: they are added to the state file");
  } else {
    if (!arguments.program.empty()) {
      return usage(fmt::format("unexpected argument `{}`: only `slp define states` takes a program",
                               arguments.program));
    }
    if (arguments.definitions.task || arguments.definitions.states || arguments.definitions.positions) {
      return usage("--task, --states and --positions apply to `slp define states` only");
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
