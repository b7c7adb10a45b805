#include "interpreter/repl_completion.hpp"

#include <algorithm>
#include <set>

#include "interpreter/interpreter.hpp"
#include "interpreter/repl_commands.hpp"

namespace slp {

namespace {

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }

std::string lower_case(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = lower(c);
  return out;
}

bool begins_with_ignoring_case(std::string_view word, std::string_view prefix) {
  if (prefix.size() > word.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (lower(word[i]) != lower(prefix[i])) return false;
  }
  return true;
}

// Case-insensitive order, then the exact spelling so that the order is total.
bool before_ignoring_case(const std::string& a, const std::string& b) {
  const std::string la = lower_case(a);
  const std::string lb = lower_case(b);
  return la != lb ? la < lb : a < b;
}

std::vector<std::string> matching(std::string_view prefix, const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (const std::string& w : words) {
    if (begins_with_ignoring_case(w, prefix)) out.push_back(w);
  }
  std::sort(out.begin(), out.end(), before_ignoring_case);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string_view trim_left(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

std::vector<std::string_view> words_of(std::string_view s) {
  std::vector<std::string_view> words;
  while (true) {
    s = trim_left(s);
    if (s.empty()) return words;
    std::size_t end = 0;
    while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
    words.push_back(s.substr(0, end));
    s.remove_prefix(end);
  }
}

// Where the end of `before` stands: in code, inside a string (`"` ... with `\"` escaped) or in a
// comment (`#` outside strings).
enum class Place { code, string, comment };

Place place_at_end(std::string_view before) {
  bool in_string = false;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const char c = before[i];
    if (in_string && c == '\\') {
      ++i;
    } else if (c == '"') {
      in_string = !in_string;
    } else if (!in_string && c == '#') {
      return Place::comment;
    }
  }
  return in_string ? Place::string : Place::code;
}

}  // namespace

std::vector<std::string> SessionNames::all() const {
  std::vector<std::string> out;
  for (const auto* list : {&actuators, &sensors, &attributes, &states, &variables, &tasks}) {
    out.insert(out.end(), list->begin(), list->end());
  }
  return out;
}

SessionNames session_names(const Interpreter& interpreter) {
  SessionNames names;
  const CellDefinitions& cell = interpreter.cell();
  if (cell.task) {
    for (const Actuator& a : cell.task->actuators()) names.actuators.push_back(a.name());
    std::set<std::string> seen;
    for (const Sensor& s : cell.task->sensors()) {
      names.sensors.push_back(s.name());
      for (const Attribute& a : s.attributes()) {
        if (seen.insert(lower_case(a.name)).second) names.attributes.push_back(a.name);
      }
    }
  }
  if (cell.states) {
    for (const State& s : *cell.states) names.states.push_back(s.name());
  }
  names.variables = interpreter.variable_names();
  names.variables.push_back("cycle");  // language.md: the built-in variable
  std::sort(names.variables.begin(), names.variables.end());
  names.tasks = interpreter.task_names();
  std::sort(names.tasks.begin(), names.tasks.end(), before_ignoring_case);
  return names;
}

const std::vector<std::string_view>& language_keywords() {
  // The keywords of grammar/program_rules.hpp (`kw_...`) and the functions of language.md.
  static const std::vector<std::string_view> keywords = {
      "ABORT",    "ACCELERATION", "ACHIEVING", "ACTUATOR",   "AND",       "AS",      "AT",
      "BETWEEN",  "BY",           "DEFINE",    "ELSE",       "EMERGENCY", "END",     "ERROR",
      "FAILURE",  "FEED-FORWARD", "FOR",       "FROM",       "HALT",      "IF",      "IN",
      "INDEX",    "INDEXED",      "INDEXING",  "INITIALIZE", "LET",       "MEAN",    "MEASUREMENT",
      "MOVE",     "NOISE",        "NOT",       "OF",         "OFFSET",    "OR",      "PERFORM",
      "POSITION", "POSITIONS",    "PRINT",     "RECOVERY",   "REPEAT",    "SECONDS", "SET",
      "SHIFT",    "SIMULATE",     "SPEED",     "STATES",     "STEP",      "STEPS",   "STOP",
      "STRAIGHT", "SYSTEM",       "TASK",      "TEACH",      "THEN",      "TIMES",   "TO",
      "USE",      "WAIT",         "WHILE",     "WITH",       "ABS",       "SQRT",    "MIN",
      "MAX",      "FLOOR",        "ROUND"};
  return keywords;
}

std::vector<std::string> completion_candidates(std::string_view prefix,
                                               const std::vector<std::string>& names) {
  // Keywords follow the case of what was typed: `mo` completes to `move`, `Mo` and `MO` to `MOVE`.
  const bool lower_keywords = std::any_of(prefix.begin(), prefix.end(), is_lower) &&
                              std::none_of(prefix.begin(), prefix.end(), is_upper);
  std::vector<std::string> out;
  std::set<std::string> taken;  // lower-case keys
  for (const std::string& name : names) {
    if (begins_with_ignoring_case(name, prefix) && taken.insert(lower_case(name)).second) out.push_back(name);
  }
  for (const std::string_view keyword : language_keywords()) {
    if (!begins_with_ignoring_case(keyword, prefix)) continue;
    std::string word(keyword);
    if (lower_keywords) word = lower_case(word);
    if (taken.insert(lower_case(word)).second) out.push_back(std::move(word));
  }
  std::sort(out.begin(), out.end(), before_ignoring_case);
  return out;
}

std::string common_completion(std::string_view typed, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return std::string(typed);
  const std::string& first = candidates.front();
  std::size_t shared = first.size();
  for (const std::string& c : candidates) {
    std::size_t i = 0;
    while (i < shared && i < c.size() && lower(c[i]) == lower(first[i])) ++i;
    shared = i;
  }
  if (shared <= typed.size()) return std::string(typed);
  return first.substr(0, shared);
}

LineCompletion complete_line(std::string_view before, std::string_view word, const SessionNames& names) {
  LineCompletion result;
  const std::string_view line = trim_left(before);
  if (line.empty() && !word.empty() && word.front() == ':') {
    for (const ReplCommand& c : repl_commands()) {
      if (begins_with_ignoring_case(c.name, word)) result.candidates.emplace_back(c.name);
    }
    return result;
  }
  if (!line.empty() && line.front() == ':') {
    const std::vector<std::string_view> words = words_of(line);
    const CommandMatch match = find_command(words.front());
    if (!match.command) return result;
    if (match.command->kind == ReplCommandKind::load) {
      result.file_names = words.size() == 1;
    } else if (match.command->kind == ReplCommandKind::pair) {
      if (words.size() == 1) result.candidates = matching(word, names.states);
      if (words.size() == 2) result.candidates = matching(word, names.sensors);
    }
    return result;
  }
  switch (place_at_end(before)) {
    case Place::string:
      result.file_names = true;
      return result;
    case Place::comment:
      return result;
    case Place::code:
      break;
  }
  result.candidates = completion_candidates(word, names.all());
  return result;
}

}  // namespace slp
