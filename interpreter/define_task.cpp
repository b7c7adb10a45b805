// `slp define task` (docs/commands.md): the dialogue that writes an installed task file from
// sensor and actuator files, with the relationships between them.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <cmath>
#include <set>

#include "grammar/definition_parse.hpp"
#include "interpreter/define_command.hpp"
#include "interpreter/define_drafts.hpp"
#include "language/file_io.hpp"
#include "names/names.hpp"
#include "runtime/pose.hpp"

namespace slp {

namespace fs = std::filesystem;
using namespace drafts;

namespace {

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
  std::vector<std::string> io_lines;  // `output valve of gripper at 85 bit 0`, one a line
  // docs/definitions.md, *Compound sensors*: each a compound line, its correction and its
  // extension lines, a line each.
  std::vector<std::string> compounds;
  std::set<std::string> world_blocks;  // keys of the static sensors that have theirs

  // With a stand-in `world` block for each static sensor that has none yet.
  std::string text(bool stand_ins) const {
    std::string t = fmt::format("{}\n", sensors.size());
    for (const TaskSensor& s : sensors) t += s.text();
    t += fmt::format("{}\n", actuators.size());
    for (const DeviceFile& a : actuators) t += a.installed;
    for (const std::string& b : blocks) t += b;
    for (const std::string& line : io_lines) t += line + "\n";
    for (const std::string& compound : compounds) t += compound;
    if (stand_ins) {
      for (const TaskSensor& s : sensors) {
        if (s.is_static && !world_blocks.count(fold_case(s.file.name))) {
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
    if (first == "world") trial.world_blocks.insert(fold_case(sensor));
    const auto error = installed_task_error(trial.text(true));
    if (!error) return block;
    dialogue.reject(*error, "the relationship is asked again");
  }
}

// An I/O line answer (docs/definitions.md, *Digital I/O*): one line of the installed task that the
// parser reads as one more I/O line, and the cell's checks accept with the lines before it.
std::optional<std::string> io_line_error(const TaskDraft& draft, const std::string& answer) {
  const std::size_t first = answer.find_first_not_of(" \t");
  const std::string word =
      first == std::string::npos ? "" : answer.substr(first, answer.find_first_of(" \t", first) - first);
  if (fold_case(word) != "output" && fold_case(word) != "input") {
    return fmt::format("expected `output` or `input` to start an I/O line, found `{}`", word);
  }
  TaskDraft trial = draft;
  trial.io_lines.push_back(answer);
  const std::string text = trial.text(true);
  const SourceFile file(draft_name, text);
  const DefinitionResult<InstalledTaskRecord> parsed = parse_installed_task(file);
  if (auto error = first_error(parsed.diagnostics)) return error;
  if (!parsed.record || parsed.record->io_channels.size() != trial.io_lines.size()) {
    return fmt::format("expected one I/O line, found `{}`", answer);
  }
  return installed_task_error(text);
}

// The first word of an answer, lower case.
std::string first_word(const std::string& answer) {
  const std::size_t first = answer.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return fold_case(answer.substr(first, answer.find_first_of(" \t:", first) - first));
}

// A compound line (docs/definitions.md, *Compound sensors*) with its correction and extension lines:
// the line, its correction kind and vectors as the sensor dialogue asks them, then its `size`,
// `range`, `met` and `mask` lines one at a time. Each answer is read as the task would read it.
// Returns false when the first answer is Enter (no more compound lines).
bool ask_compound(Dialogue& dialogue, TaskDraft& draft, std::size_t n) {
  std::string line;
  const std::string none = "(0, 0, 0), (0, 0, 0)\n";  // a stand-in correction while it is asked
  const auto with = [&](const std::string& text) {
    TaskDraft trial = draft;
    trial.compounds.push_back(text);
    return trial;
  };
  line = dialogue.ask(
      {fmt::format("compound line {} (compound SENSOR: ATTRIBUTE = what it reads, as `compound edges: "
                   "width = btow OF camera - wtob OF camera`)",
                   n),
       "", "no more compound lines"},
      [&](const std::string& a) -> std::optional<std::string> {
        if (a.empty()) return std::nullopt;
        if (first_word(a) != "compound")
          return fmt::format("expected `compound` to start a compound line, found `{}`", a);
        if (a.find('#') != std::string::npos) return fmt::format("an answer has no comment (`#`): `{}`", a);
        const TaskDraft trial = with(a + "\n" + none);
        const std::string text = trial.text(true);
        const DefinitionResult<InstalledTaskRecord> parsed =
            parse_installed_task(SourceFile(draft_name, text));
        if (auto error = first_error(parsed.diagnostics)) return error;
        std::size_t attributes = 0;
        if (parsed.record)
          for (const CompoundRecord& c : parsed.record->compounds) attributes += c.attributes.size();
        const std::size_t before = draft.compounds.size();  // one compound line each
        if (attributes != before + 1) return fmt::format("expected one compound line, found `{}`", a);
        return installed_task_error(text);
      });
  if (line.empty()) return false;
  const std::size_t colon = line.find(':'), equals = line.find('=');
  const std::string attribute = fold_case(line.substr(colon + 1, equals - colon - 1));
  const std::size_t a0 = attribute.find_first_not_of(" \t"), a1 = attribute.find_last_not_of(" \t");
  const std::string name = line.substr(colon + 1 + a0, a1 - a0 + 1);
  const std::string kind = dialogue.choose(
      {fmt::format("the correction of `{}`: a translation (t), a rotation (r), a rotation about a shifted "
                   "origin (s) or none (n), in its first part's frame",
                   name),
       "t",
       {}},
      {"t", "r", "s", "n"});
  std::string translation = "(0, 0, 0)", axis = "(0, 0, 0)";
  const auto vector_of = [&](const std::string& question, std::string& slot) {
    slot = vector_answer(dialogue.ask({question, {}, {}},
                                      [&](const std::string& a) -> std::optional<std::string> {
                                        const VectorAnswer v = vector_answer(a);
                                        if (auto e = numbers_error(v, 3)) return e;
                                        std::string t = translation, q = axis;
                                        (&slot == &translation ? t : q) = v.text();
                                        return installed_task_error(
                                            with(fmt::format("{}\n{}, {}\n", line, t, q)).text(true));
                                      }))
               .text();
  };
  if (kind == "t") {
    vector_of(fmt::format("the direction of `{}`'s translation (x y z, a unit vector)", name), translation);
  } else if (kind == "r" || kind == "s") {
    vector_of(fmt::format("the axis of `{}`'s rotation (x y z, a unit vector)", name), axis);
    if (kind == "s")
      vector_of(fmt::format("a point on the axis of `{}`'s rotation (x y z, mm)", name), translation);
  }
  std::string text = fmt::format("{}\n{}, {}\n", line, translation, axis);
  for (;;) {
    const std::string extension = dialogue.ask(
        {fmt::format("an extension line of `{}` (size, range, met or mask, as in a sensor)", name), "",
         "no more"},
        [&](const std::string& a) -> std::optional<std::string> {
          if (a.empty()) return std::nullopt;
          const std::string word = first_word(a);
          if (word != "size" && word != "range" && word != "met" && word != "mask")
            return fmt::format(
                "expected `size`, `range`, `met` or `mask` to start an extension line, found `{}`", a);
          if (a.find('#') != std::string::npos) return fmt::format("an answer has no comment (`#`): `{}`", a);
          return installed_task_error(with(text + a + "\n").text(true));
        });
    if (extension.empty()) break;
    text += extension + "\n";
  }
  draft.compounds.push_back(text);
  return true;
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
        draft.world_blocks.insert(fold_case(s.file.name));
      }
      continue;
    }
    for (const DeviceFile& a : draft.actuators) {
      if (auto block = ask_relationship(dialogue, draft, a.name, s.file.name, true))
        draft.blocks.push_back(*block);
    }
  }
  for (std::size_t i = 0;; ++i) {
    const std::string answer =
        dialogue.ask({fmt::format("I/O line {} (output|input CHANNEL of DEVICE at ADDRESS bit BIT)", i + 1),
                      "", "no more I/O lines"},
                     [&](const std::string& a) -> std::optional<std::string> {
                       if (a.empty()) return std::nullopt;
                       return io_line_error(draft, a);
                     });
    if (answer.empty()) break;
    draft.io_lines.push_back(answer);
  }
  for (std::size_t i = 1; ask_compound(dialogue, draft, i); ++i) {
  }
  const std::string text = draft.text(false);
  if (auto e = installed_task_error(text))
    throw DefineError(fmt::format("the installed task is not valid: {}", *e), 1);
  dialogue.finish();
  write_definition(path, text);
  return path.string();
}

}  // namespace slp
