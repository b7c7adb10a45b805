#include "lsp/features.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "language/completion.hpp"
#include "lsp/uri.hpp"
#include "names/names.hpp"

namespace slp::lsp {

namespace {

std::pair<std::size_t, std::size_t> as_pair(const Json& position) {
  return {position.at("line").get<std::size_t>(), position.at("character").get<std::size_t>()};
}

bool overlaps(const Json& a, const Range& b) {
  const auto a_start = as_pair(a.at("start"));
  const auto a_end = as_pair(a.at("end"));
  const std::pair b_start(b.start.line, b.start.character);
  const std::pair b_end(b.end.line, b.end.character);
  return a_start <= b_end && b_start <= a_end;
}

// The name a did-you-mean suggests (`...; did you mean `START`?`), if the text has one.
std::optional<std::string> suggestion(std::string_view text) {
  constexpr std::string_view marker = "did you mean `";
  const std::size_t at = text.find(marker);
  if (at == std::string_view::npos) return std::nullopt;
  const std::size_t begin = at + marker.size();
  const std::size_t end = text.find('`', begin);
  if (end == std::string_view::npos || end == begin) return std::nullopt;
  return std::string(text.substr(begin, end - begin));
}

// The name under `position` as the checks bound it, null when none.
const Name* name_under(const Analysis& analysis, const TextDocument& document, const Position& position,
                       PositionEncoding encoding) {
  const std::string_view line = document.line(position.line);
  return bound_name_at(analysis, position.line, byte_offset(line, position.character, encoding));
}

Json word_range(const TextDocument& document, std::size_t line, std::size_t begin, std::size_t end,
                PositionEncoding encoding) {
  const std::string_view text = document.line(line);
  return Json{{"start", {{"line", line}, {"character", units_before(text, begin, encoding)}}},
              {"end", {{"line", line}, {"character", units_before(text, end, encoding)}}}};
}

Json location(const SourceRange& range, const Analysis& analysis, PositionEncoding encoding) {
  return Json{{"uri", uri_of_file(range.file_name())},
              {"range", lsp_range(range, analysis.sources, encoding)}};
}

// The lines of `range` as its file writes them (at most `most`).
std::string quoted_lines(const SourceRange& range, const SourceMap& sources, int most = 24) {
  const SourceFile* file = range.file ? sources.find(*range.file) : nullptr;
  if (!file) return {};
  std::string out;
  const int last = std::min(std::max(range.end.line, range.begin.line), range.begin.line + most - 1);
  for (int line = range.begin.line; line <= last; ++line) {
    out += file->line(line);
    out += '\n';
  }
  return out;
}

std::string file_place(const SourceRange& range) {
  return fmt::format("{}:{}", std::filesystem::path(range.file_name()).filename().string(), range.begin.line);
}

std::string vector_text(const Vector6& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g}, {:.4g}, {:.4g}, {:.4g})", v(0), v(1), v(2), v(3), v(4), v(5));
}

// What the learned model holds of a state's, a sensor's or an actuator's pairs and noises.
std::string learned_text(const LearnedModel& model, NameKind kind, const std::string& key) {
  std::string out;
  for (const LearnedModel::PairEntry& pair : model.pairs) {
    const bool ours = (kind == NameKind::state && fold_case(pair.state) == key) ||
                      (kind == NameKind::sensor && fold_case(pair.sensor) == key) ||
                      (kind == NameKind::actuator && fold_case(pair.actuator) == key);
    if (!ours) continue;
    // model.md §9: the next cycle starts with P⁻ = P⁺ + u and the gain K = P⁻ / (P⁻ + v), 0 where
    // both are 0.
    const KalmanPairState& f = pair.filter;
    Vector6 gain;
    for (int i = 0; i < 6; ++i) {
      const double prior = f.covariance(i) + f.system_noise(i);
      const double sum = prior + f.measurement_noise(i);
      gain(i) = sum > 0 ? prior / sum : 0;
    }
    out += fmt::format("- pair ({}, {}), {} cycles: K = {}, v = {}, u = {}\n",
                       pair.state.empty() ? pair.actuator : pair.state, pair.sensor, pair.cycles,
                       vector_text(gain), vector_text(f.measurement_noise), vector_text(f.system_noise));
  }
  const auto& noises = kind == NameKind::sensor ? model.sensors : model.actuators;
  if (kind == NameKind::sensor || kind == NameKind::actuator) {
    for (const LearnedModel::NoiseEntry& n : noises) {
      if (fold_case(n.name) == key) out += fmt::format("- noise {}\n", vector_text(n.noise));
    }
  }
  if (kind == NameKind::state) {
    for (const LearnedModel::StateEntry& s : model.states) {
      if (fold_case(s.name) == key) out += fmt::format("- system noise {}\n", vector_text(s.noise));
    }
  }
  return out;
}

std::string_view kind_word(NameKind kind) {
  switch (kind) {
    case NameKind::state:
      return "state";
    case NameKind::sensor:
      return "sensor";
    case NameKind::actuator:
      return "actuator";
    case NameKind::attribute:
      return "attribute";
    case NameKind::io_channel:
      return "I/O channel";
    case NameKind::task:
      return "task";
    case NameKind::variable:
      return "variable";
    case NameKind::none:
      break;
  }
  return "name";
}

// LSP's CompletionItemKind of a candidate.
int completion_kind(const std::string& candidate, const SessionNames& names) {
  const auto in = [&candidate](const std::vector<std::string>& list) {
    return std::any_of(list.begin(), list.end(),
                       [&](const std::string& n) { return fold_case(n) == fold_case(candidate); });
  };
  if (in(names.states)) return 21;     // Constant
  if (in(names.sensors)) return 7;     // Class
  if (in(names.actuators)) return 9;   // Module
  if (in(names.attributes)) return 5;  // Field
  if (in(names.tasks)) return 3;       // Function
  if (in(names.variables)) return 6;   // Variable
  if (in(names.io_devices)) return 9;  // Module
  for (const auto* lists : {&names.device_inputs, &names.device_outputs}) {
    for (const auto& list : *lists) {
      if (in(list)) return 5;  // Field
    }
  }
  return 14;  // Keyword
}

}  // namespace

Json code_actions(const Analysis& analysis, const TextDocument& document, const Range& range,
                  PositionEncoding encoding) {
  Json actions = Json::array();
  const std::string own = *analysis.source->name();
  for (const Diagnostic& d : analysis.checked.diagnostics) {
    if (!d.range.file || *d.range.file != own) continue;
    std::optional<std::string> name = suggestion(d.message);
    for (auto it = d.notes.begin(); !name && it != d.notes.end(); ++it) name = suggestion(it->message);
    if (!name) continue;
    const Json diagnostic_range = lsp_range(d.range, analysis.sources, encoding);
    if (!overlaps(diagnostic_range, range)) continue;
    const std::size_t line = diagnostic_range["start"]["line"].get<std::size_t>();
    const std::string_view text = document.line(line);
    const std::size_t begin = static_cast<std::size_t>(std::max(d.range.begin.column - 1, 0));
    const std::size_t end = d.range.end.line == d.range.begin.line
                                ? static_cast<std::size_t>(std::max(d.range.end.column - 1, 0))
                                : text.size();
    const std::string old_text(text.substr(std::min(begin, text.size()), end > begin ? end - begin : 0));
    Json diagnostic{{"range", diagnostic_range},
                    {"severity", d.severity == Severity::error ? 1 : 2},
                    {"source", "slp"},
                    {"message", message_text(d.message)}};
    actions.push_back(
        Json{{"title", fmt::format("Replace `{}` with `{}`", old_text, *name)},
             {"kind", "quickfix"},
             {"isPreferred", true},
             {"diagnostics", Json::array({diagnostic})},
             {"edit",
              {{"changes",
                {{document.uri(), Json::array({{{"range", diagnostic_range}, {"newText", *name}}})}}}}}});
  }
  return actions;
}

Json completion(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding) {
  const std::string_view line = document.line(position.line);
  const std::size_t byte = byte_offset(line, position.character, encoding);
  std::size_t start = byte;
  while (start > 0) {
    const char c = line[start - 1];
    const bool name_char = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                           c == '_' || c == '-' || c == '.';
    if (!name_char) break;
    --start;
  }
  const std::string_view before = line.substr(0, start);
  const std::string_view word = line.substr(start, byte - start);
  const std::string_view after = line.substr(byte);
  Json items = Json::array();
  if (completion_place(before) != CompletionPlace::code) return items;
  SessionNames names = cell_names_for_completion(analysis.checked.cell);
  std::set<std::string> seen;
  for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
    if (const auto* let = std::get_if<LetStatement>(&s.node)) {
      if (seen.insert(let->variable.key).second) names.variables.push_back(let->variable.spelling);
    } else if (const auto* loop = std::get_if<ForStatement>(&s.node)) {
      if (seen.insert(loop->variable.key).second) names.variables.push_back(loop->variable.spelling);
    } else if (const auto* task = std::get_if<TaskStatement>(&s.node)) {
      names.tasks.push_back(task->name.spelling);
    }
  });
  const Json range = word_range(document, position.line, start, byte, encoding);
  for (const std::string& candidate : complete_statement(before, word, names, after)) {
    items.push_back(Json{{"label", candidate},
                         {"kind", completion_kind(candidate, names)},
                         {"textEdit", {{"range", range}, {"newText", candidate}}}});
  }
  return items;
}

Json hover(const Analysis& analysis, const TextDocument& document, const Position& position,
           PositionEncoding encoding, const LearnedModel* model) {
  const Name* name = name_under(analysis, document, position, encoding);
  if (!name) return nullptr;
  const NameDefinition found = definition_of(analysis, *name);
  if (found.kind == NameKind::none) return nullptr;
  std::string text = fmt::format("**{}** `{}`\n", kind_word(found.kind), name->spelling);
  const DefinitionRecords& records = analysis.checked.records;
  for (const SourceRange& name_range : found.places) {
    // The whole record the name begins: a sensor's or an actuator's description, a state's line.
    SourceRange shown = name_range;
    const auto take = [&](const DefinitionName& name, const SourceRange& whole) {
      if (name.range.file && name_range.file && *name.range.file == *name_range.file &&
          name.range.begin.line == name_range.begin.line &&
          name.range.begin.column == name_range.begin.column) {
        shown = whole;
        shown.begin.line = std::min(whole.begin.line, name_range.begin.line);
      }
    };
    if (records.task) {
      for (const SensorRecord& s : records.task->sensors) take(s.name, s.range);
      for (const ActuatorRecord& a : records.task->actuators) take(a.name, a.range);
    }
    if (records.states) {
      for (const StateRecord& s : records.states->states) take(s.name, s.range);
    }
    if (records.positions) {
      for (const PositionRecord& p : records.positions->positions) take(p.name, p.range);
    }
    text += fmt::format("\n{}:\n```\n{}```\n", file_place(name_range), quoted_lines(shown, analysis.sources));
  }
  if (model &&
      (found.kind == NameKind::state || found.kind == NameKind::sensor || found.kind == NameKind::actuator)) {
    // A model learned with another cell would show another cell's numbers: said instead.
    std::string misfit;
    if (analysis.checked.cell.task && analysis.checked.cell.states) {
      try {
        check_learned_model_fits(*model, fingerprint(*analysis.checked.cell.task),
                                 fingerprint(*analysis.checked.cell.states), "the learned model");
      } catch (const LearnedModelError& e) {
        misfit = e.what();
      }
    }
    if (!misfit.empty()) {
      text += "\nlearned: not shown: " + misfit + "\n";
    } else {
      const std::string learned = learned_text(*model, found.kind, name->key);
      if (!learned.empty()) text += "\nlearned:\n" + learned;
    }
  }
  return Json{{"contents", {{"kind", "markdown"}, {"value", text}}},
              {"range", lsp_range(name->range, analysis.sources, encoding)}};
}

Json definition(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding) {
  const Name* name = name_under(analysis, document, position, encoding);
  if (!name) return nullptr;
  const NameDefinition found = definition_of(analysis, *name);
  if (found.places.empty()) return nullptr;
  Json locations = Json::array();
  for (const SourceRange& range : found.places) locations.push_back(location(range, analysis, encoding));
  return locations;
}

Json references(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding, bool include_declaration) {
  Json locations = Json::array();
  const Name* name = name_under(analysis, document, position, encoding);
  if (!name) return locations;
  const std::string own = *analysis.source->name();
  if (include_declaration) {
    for (const SourceRange& range : definition_of(analysis, *name).places) {
      if (!range.file || *range.file != own) locations.push_back(location(range, analysis, encoding));
    }
  }
  for (const Name* use : uses_of(analysis, *name)) {
    locations.push_back(
        Json{{"uri", document.uri()}, {"range", lsp_range(use->range, analysis.sources, encoding)}});
  }
  return locations;
}

Json document_symbols(const Analysis& analysis, PositionEncoding encoding) {
  Json symbols = Json::array();
  const auto symbol = [&](const Name& name, const SourceRange& whole, int kind, std::string_view detail) {
    return Json{{"name", name.spelling},
                {"detail", std::string(detail)},
                {"kind", kind},
                {"range", lsp_range(whole, analysis.sources, encoding)},
                {"selectionRange", lsp_range(name.range, analysis.sources, encoding)}};
  };
  std::set<std::string> taught;
  for_each_statement(analysis.checked.program.statements, [&](const Statement& s) {
    if (const auto* task = std::get_if<TaskStatement>(&s.node)) {
      Json item = symbol(task->name, s.range, 12, "TASK");  // Function
      Json children = Json::array();
      for (const Name& p : task->parameters)
        children.push_back(symbol(p, p.range, 13, "parameter"));  // Variable
      item["children"] = std::move(children);
      symbols.push_back(std::move(item));
    } else if (const auto* teach = std::get_if<TeachStatement>(&s.node)) {
      if (taught.insert(teach->state.key).second)
        symbols.push_back(symbol(teach->state, s.range, 14, "TEACH"));
    } else if (const auto* define = std::get_if<DefineStatement>(&s.node)) {
      if (taught.insert(define->state.key).second)
        symbols.push_back(symbol(define->state, s.range, 14, "DEFINE"));
    }
  });
  return symbols;
}

}  // namespace slp::lsp
