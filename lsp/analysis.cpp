#include "lsp/analysis.hpp"

#include <algorithm>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "grammar/diagnostic.hpp"
#include "lsp/uri.hpp"
#include "names/names.hpp"

namespace slp::lsp {

namespace {

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_joiner(char c) { return c == '-' || c == '.'; }
bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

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

std::unique_ptr<Analysis> analyze(const std::filesystem::path& path, std::string text) {
  auto analysis = std::make_unique<Analysis>();
  analysis->path = path;
  analysis->source = &analysis->sources.add(path.string(), std::move(text));
  analysis->checked =
      check_program(*analysis->source, path.parent_path(), DefinitionPaths{}, analysis->sources);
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

std::unique_ptr<Analysis> analyze_definition_file(const std::filesystem::path& path, std::string_view kind) {
  std::string quoted;
  for (const char c : path.string()) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  std::filesystem::path program = path;
  program += ".use.slp";  // a name only: nothing is read from it or written to it
  return analyze(program, fmt::format("USE {} \"{}\"\n", kind, quoted));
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

std::optional<Word> word_at(std::string_view line, std::size_t byte) {
  if (byte > line.size()) return std::nullopt;
  // The characters a name may hold, around the place (a place just after a name is in it).
  std::size_t begin = byte;
  while (begin > 0 && (is_name_char(line[begin - 1]) || is_joiner(line[begin - 1]))) --begin;
  std::size_t end = byte;
  while (end < line.size() && (is_name_char(line[end]) || is_joiner(line[end]))) ++end;
  while (begin < end && !is_letter(line[begin])) ++begin;  // a name begins with a letter
  while (end > begin && is_joiner(line[end - 1])) --end;   // and ends in no joiner
  if (begin >= end || byte < begin || byte > end) return std::nullopt;
  Word w;
  w.text = std::string(line.substr(begin, end - begin));
  w.key = fold_case(w.text);
  w.begin = begin;
  w.end = end;
  return w;
}

NameDefinition find_definition(const Analysis& analysis, std::string_view key) {
  NameDefinition found;
  const DefinitionRecords& records = analysis.checked.records;
  const auto named = [&key](const DefinitionName& name) { return name.key == key; };
  if (records.states) {
    for (const StateRecord& s : records.states->states) {
      if (named(s.name)) found.places.push_back(s.name.range);
    }
  }
  if (records.positions) {
    for (const PositionRecord& p : records.positions->positions) {
      if (named(p.name)) found.places.push_back(p.name.range);
    }
  }
  if (found.places.empty()) {
    for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
      if (const auto* teach = std::get_if<TeachStatement>(&s.node); teach && teach->state.key == key) {
        found.places.push_back(teach->state.range);
      } else if (const auto* define = std::get_if<DefineStatement>(&s.node);
                 define && define->state.key == key) {
        found.places.push_back(define->state.range);
      }
    });
    if (found.places.size() > 1) found.places.resize(1);
  }
  if (!found.places.empty()) {
    found.kind = NameKind::state;
    return found;
  }
  if (records.task) {
    for (const SensorRecord& s : records.task->sensors) {
      if (named(s.name)) {
        found.kind = NameKind::sensor;
        found.places.push_back(s.name.range);
        return found;
      }
    }
    for (const ActuatorRecord& a : records.task->actuators) {
      if (named(a.name)) {
        found.kind = NameKind::actuator;
        found.places.push_back(a.name.range);
        return found;
      }
    }
  }
  for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
    if (found.kind != NameKind::none) return;
    if (const auto* task = std::get_if<TaskStatement>(&s.node); task && task->name.key == key) {
      found.kind = NameKind::task;
      found.places.push_back(task->name.range);
    }
  });
  if (found.kind != NameKind::none) return found;
  for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
    if (found.kind != NameKind::none) return;
    if (const auto* let = std::get_if<LetStatement>(&s.node); let && let->variable.key == key) {
      found.kind = NameKind::variable;
      found.places.push_back(let->variable.range);
    }
  });
  return found;
}

std::vector<WordPlace> word_places(std::string_view text, std::string_view key) {
  std::vector<WordPlace> places;
  std::size_t line = 0;
  std::size_t line_start = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      in_string = false;  // a string ends at its line (the grammar's strings hold no line break)
      continue;
    }
    if (in_string) {
      if (c == '\\') ++i;
      if (c == '"') in_string = false;
      ++i;
      continue;
    }
    if (c == '"') {
      in_string = true;
      ++i;
      continue;
    }
    if (c == '#') {  // a comment, to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (is_letter(c) && (i == line_start || !is_name_char(text[i - 1]))) {
      std::size_t end = i;
      while (end < text.size() &&
             (is_name_char(text[end]) ||
              (is_joiner(text[end]) && end + 1 < text.size() && is_name_char(text[end + 1])))) {
        ++end;
      }
      if (end - i == key.size() && fold_case(text.substr(i, end - i)) == key) {
        places.push_back(WordPlace{line, i - line_start, end - line_start});
      }
      i = end;
      continue;
    }
    ++i;
  }
  return places;
}

}  // namespace slp::lsp
