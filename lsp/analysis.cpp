#include "lsp/analysis.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "grammar/definition_parse.hpp"
#include "grammar/diagnostic.hpp"
#include "lsp/uri.hpp"
#include "names/names.hpp"

namespace slp::lsp {

namespace {

Json lsp_position(int line, int byte_column, const SourceFile* file, PositionEncoding encoding) {
  const std::size_t line0 = line >= 1 ? static_cast<std::size_t>(line - 1) : 0;
  const std::size_t byte0 = byte_column >= 1 ? static_cast<std::size_t>(byte_column - 1) : 0;
  const std::size_t character = file ? units_before(file->line(line), byte0, encoding) : byte0;
  return Json{{"line", line0}, {"character", character}};
}

int lsp_severity(Severity severity) {
  switch (severity) {
    case Severity::error:
      return 1;
    case Severity::warning:
      return 2;
    case Severity::note:
      return 3;  // Information
  }
  return 1;
}

}  // namespace

void for_each_statement(const Block& block, const std::function<void(const Statement&)>& f) {
  for (const Statement& s : block) {
    f(s);
    std::visit(
        [&f](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) for_each_statement(b.body, f);
            if (node.else_body) for_each_statement(*node.else_body, f);
          } else if constexpr (std::is_same_v<Node, TryStatement>) {
            for_each_statement(node.body, f);
            for (const FaultHandler& h : node.handlers) for_each_statement(h.body, f);
          } else if constexpr (requires { node.body; }) {
            for_each_statement(node.body, f);
          }
        },
        s.node);
  }
}

std::unique_ptr<Analysis> analyze(const std::filesystem::path& path, std::string text,
                                  const OpenFiles* open) {
  auto analysis = std::make_unique<Analysis>();
  analysis->path = path;
  analysis->source = &analysis->sources.add(path.string(), std::move(text));
  DefinitionPaths files;
  files.open_files = open;
  analysis->checked = check_program(*analysis->source, path.parent_path(), files, analysis->sources, true);
  return analysis;
}

std::optional<std::string_view> definition_file_kind(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  const std::string name = path.filename().string();
  if (extension == ".itask" || name == "itask") return "TASK";
  if (extension == ".states" || name == "taskrt" || name == "states") return "STATES";
  if (extension == ".pos") return "POSITIONS";
  return std::nullopt;
}

std::unique_ptr<Analysis> analyze_definition_file(const std::filesystem::path& path, std::string_view kind,
                                                  const OpenFiles* open) {
  std::string quoted;
  for (const char c : path.string()) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  std::filesystem::path program = path;
  program += ".use.slp";  // a name only: nothing is read from it or written to it
  return analyze(program, fmt::format("USE {} \"{}\"\n", kind, quoted), open);
}

std::optional<PartFile> part_file_kind(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".sen") return PartFile::sensor;
  if (extension == ".act") return PartFile::actuator;
  return std::nullopt;
}

std::unique_ptr<Analysis> analyze_part_file(const std::filesystem::path& path, PartFile kind,
                                            std::string text) {
  auto analysis = std::make_unique<Analysis>();
  analysis->path = path;
  analysis->source = &analysis->sources.add(path.string(), std::move(text));
  analysis->checked.diagnostics = kind == PartFile::sensor
                                      ? parse_sensor_file(*analysis->source).diagnostics
                                      : parse_actuator_file(*analysis->source).diagnostics;
  return analysis;
}

Json lsp_range(const SourceRange& range, const SourceMap& sources, PositionEncoding encoding) {
  const SourceFile* file = range.file ? sources.find(*range.file) : nullptr;
  const bool end_first =
      std::pair(range.end.line, range.end.column) < std::pair(range.begin.line, range.begin.column);
  const SourcePosition& end = end_first ? range.begin : range.end;
  return Json{{"start", lsp_position(range.begin.line, range.begin.column, file, encoding)},
              {"end", lsp_position(end.line, end.column, file, encoding)}};
}

std::string uri_of_file(std::string_view file_name) {
  std::error_code error;
  std::filesystem::path path = std::filesystem::absolute(std::filesystem::path(file_name), error);
  if (error) path = std::filesystem::path(file_name);
  return uri_of_path(path.lexically_normal());
}

std::map<std::string, Json> lsp_diagnostics(const Analysis& analysis, PositionEncoding encoding) {
  std::map<std::string, Json> by_uri;
  const std::string own_uri = uri_of_file(*analysis.source->name());
  by_uri[own_uri] = Json::array();
  const auto add = [&](const Diagnostic& d, Json related) {
    Json item{{"range", lsp_range(d.range, analysis.sources, encoding)},
              {"severity", lsp_severity(d.severity)},
              {"source", "slp"},
              {"message", message_text(d.message)}};
    if (!related.empty()) item["relatedInformation"] = std::move(related);
    const std::string uri = d.range.file ? uri_of_file(*d.range.file) : own_uri;
    auto [it, added] = by_uri.try_emplace(uri, Json::array());
    it->second.push_back(std::move(item));
  };
  for (const Diagnostic& d : analysis.checked.diagnostics) {
    Json related = Json::array();
    for (const Diagnostic& note : d.notes) {
      const std::string uri = note.range.file ? uri_of_file(*note.range.file) : own_uri;
      related.push_back(
          Json{{"location", {{"uri", uri}, {"range", lsp_range(note.range, analysis.sources, encoding)}}},
               {"message", message_text(note.message)}});
    }
    add(d, std::move(related));
    // An error in a USE file is reported at the USE statement with a note at its place in the
    // file: shown in that file too, with the diagnostic's severity.
    for (const Diagnostic& note : d.notes) {
      if (note.range.file && d.range.file && *note.range.file != *d.range.file) {
        Diagnostic in_file = note;
        in_file.severity = d.severity;
        add(in_file, Json::array());
      }
    }
  }
  return by_uri;
}

const Name* bound_name_at(const Analysis& analysis, std::size_t line, std::size_t byte) {
  const int line1 = static_cast<int>(line) + 1;
  const int column1 = static_cast<int>(byte) + 1;
  const std::string& own = *analysis.source->name();
  for (const Name* name : analysis.checked.bound_names) {
    const SourceRange& r = name->range;
    if (r.begin.line == line1 && r.end.line == line1 && r.begin.column <= column1 &&
        column1 <= r.end.column && r.file && *r.file == own) {
      return name;
    }
  }
  return nullptr;
}

namespace {

bool same_binding(const Binding& a, const Binding& b) {
  return a.kind == b.kind && a.index == b.index && a.table == b.table;
}

// Whether `inner` lies within `outer`.
bool within(const SourceRange& inner, const SourceRange& outer) {
  return std::pair(outer.begin.line, outer.begin.column) <= std::pair(inner.begin.line, inner.begin.column) &&
         std::pair(inner.end.line, inner.end.column) <= std::pair(outer.end.line, outer.end.column);
}

// Where a variable bound to `slot` is given its value for a use at `use`: a parameter or a LOCAL
// of the task around the use, else the first LET or FOR of the program.
std::optional<SourceRange> variable_definition(const Analysis& analysis, const Binding& slot,
                                               const Name& use) {
  const Bindings& bindings = analysis.checked.bindings;
  const auto bound_here = [&](const Name& n) { return same_binding(bindings[n], slot); };
  const Statement* around = nullptr;  // the innermost TASK around the use (met after the outer ones)
  std::optional<SourceRange> first;
  for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
    if (std::holds_alternative<TaskStatement>(s.node) && within(use.range, s.range)) around = &s;
    const Name* assigned = nullptr;
    if (const auto* let = std::get_if<LetStatement>(&s.node)) assigned = &let->variable;
    if (const auto* loop = std::get_if<ForStatement>(&s.node)) assigned = &loop->variable;
    if (assigned && !first && bound_here(*assigned)) first = assigned->range;
  });
  if (around) {
    const auto& task = std::get<TaskStatement>(around->node);
    for (const Name& p : task.parameters) {
      if (bound_here(p)) return p.range;
    }
    std::optional<SourceRange> local;
    for_each_statement(task.body, [&](const Statement& s) {
      const auto* let = std::get_if<LetStatement>(&s.node);
      if (!local && let && let->local && bound_here(let->variable)) local = let->variable.range;
    });
    if (local) return local;
  }
  return first;
}

}  // namespace

NameDefinition definition_of(const Analysis& analysis, const Name& name) {
  NameDefinition found;
  const CheckedProgram& checked = analysis.checked;
  const DefinitionRecords& records = checked.records;
  const Binding& binding = checked.bindings[name];
  const std::string& key = name.key;
  switch (binding.kind) {
    case Binding::Kind::state: {
      found.kind = NameKind::state;
      if (records.states) {
        for (const StateRecord& s : records.states->states) {
          if (s.name.key == key) found.places.push_back(s.name.range);
        }
      }
      if (records.positions) {
        for (const PositionRecord& p : records.positions->positions) {
          if (p.name.key == key) found.places.push_back(p.name.range);
        }
      }
      if (found.places.empty()) {  // a state the program teaches: its first TEACH or DEFINE
        for_each_statement(checked.program.statements, [&](const Statement& s) {
          const Name* made = nullptr;
          if (const auto* teach = std::get_if<TeachStatement>(&s.node)) made = &teach->state;
          if (const auto* define = std::get_if<DefineStatement>(&s.node)) made = &define->state;
          if (made && found.places.empty() && same_binding(checked.bindings[*made], binding)) {
            found.places.push_back(made->range);
          }
        });
      }
      break;
    }
    case Binding::Kind::sensor:
    case Binding::Kind::io_device:
      if (!records.task) break;
      for (const SensorRecord& s : records.task->sensors) {
        if (s.name.key == key) {
          found.kind = NameKind::sensor;
          found.places.push_back(s.name.range);
        }
      }
      break;
    case Binding::Kind::actuator:
      if (!records.task) break;
      found.kind = NameKind::actuator;
      for (const ActuatorRecord& a : records.task->actuators) {
        if (a.name.key == key) found.places.push_back(a.name.range);
      }
      break;
    case Binding::Kind::attribute:
      if (!records.task) break;
      found.kind = NameKind::attribute;
      for (const SensorRecord& s : records.task->sensors) {
        if (binding.index < s.attributes.size() && s.attributes[binding.index].name.key == key) {
          found.places.push_back(s.attributes[binding.index].name.range);
        }
      }
      break;
    case Binding::Kind::io_channel:
      if (!records.task || binding.index >= records.task->io_channels.size()) break;
      found.kind = NameKind::io_channel;
      found.places.push_back(records.task->io_channels[binding.index].range);
      break;
    case Binding::Kind::task:
      found.kind = NameKind::task;
      for_each_statement(checked.program.statements, [&](const Statement& s) {
        const auto* task = std::get_if<TaskStatement>(&s.node);
        if (task && found.places.empty() && same_binding(checked.bindings[task->name], binding)) {
          found.places.push_back(task->name.range);
        }
      });
      break;
    case Binding::Kind::variable:
      found.kind = NameKind::variable;
      if (auto place = variable_definition(analysis, binding, name)) found.places.push_back(*place);
      break;
    case Binding::Kind::component:
    case Binding::Kind::builtin:
    case Binding::Kind::none:
      break;
  }
  return found;
}

std::vector<const Name*> uses_of(const Analysis& analysis, const Name& name) {
  const Bindings& bindings = analysis.checked.bindings;
  const Binding& binding = bindings[name];
  std::vector<const Name*> uses;
  if (binding.kind == Binding::Kind::none) return uses;
  for (const Name* n : analysis.checked.bound_names) {
    if (same_binding(bindings[*n], binding) && n->key == name.key) uses.push_back(n);
  }
  std::sort(uses.begin(), uses.end(), [](const Name* a, const Name* b) {
    return std::pair(a->range.begin.line, a->range.begin.column) <
           std::pair(b->range.begin.line, b->range.begin.column);
  });
  uses.erase(std::unique(uses.begin(), uses.end()), uses.end());  // `puma` of `x OF puma` is bound twice
  return uses;
}

}  // namespace slp::lsp
