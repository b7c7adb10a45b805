#include "language/completion.hpp"

#include <algorithm>
#include <optional>
#include <set>
#include <utility>

#include "names/names.hpp"

namespace slp {

namespace {

bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }

bool before(const std::string& a, const std::string& b) { return before_ignoring_case(a, b); }

std::vector<std::string> matching(std::string_view prefix, const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (const std::string& w : words) {
    if (begins_with_name(w, prefix)) out.push_back(w);
  }
  std::sort(out.begin(), out.end(), before);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::vector<std::string> SessionNames::all() const {
  std::vector<std::string> out;
  for (const auto* list : {&actuators, &sensors, &attributes, &states, &variables, &tasks, &io_devices}) {
    out.insert(out.end(), list->begin(), list->end());
  }
  for (const auto* lists : {&device_inputs, &device_outputs}) {
    for (const std::vector<std::string>& list : *lists) out.insert(out.end(), list.begin(), list.end());
  }
  return out;
}

const std::vector<std::string_view>& language_keywords() {
  // The keywords of grammar/program_rules.hpp (`kw_...`) and the functions of language.md.
  static const std::vector<std::string_view> keywords = {
      "ABORT",    "ACCELERATION", "ACHIEVING", "ACTUATOR",   "AND",       "AS",          "AT",
      "BETWEEN",  "BY",           "DEFINE",    "ELSE",       "EMERGENCY", "END",         "ERROR",
      "FAILURE",  "FEED-FORWARD", "FOR",       "FROM",       "HALT",      "IF",          "IN",
      "INDEX",    "INDEXED",      "INDEXING",  "INITIALIZE", "LET",       "MEAN",        "MEASUREMENT",
      "MOVE",     "NOISE",        "NOT",       "OF",         "OFFSET",    "OR",          "PERFORM",
      "POSITION", "POSITIONS",    "PRINT",     "RECOVERY",   "REPEAT",    "SECONDS",     "SET",
      "SHIFT",    "SIMULATE",     "SPEED",     "STATES",     "STEP",      "STEPS",       "STOP",
      "STRAIGHT", "SYSTEM",       "TASK",      "TEACH",      "THEN",      "TIMES",       "TO",
      "USE",      "WAIT",         "WHILE",     "WITH",       "ABS",       "SQRT",        "MIN",
      "MAX",      "FLOOR",        "ROUND",     "UNTIL",      "TRY",       "ON",          "RETRY",
      "RAISE",    "SAFETY",       "WHEN",      "FAULT",      "MESSAGE",   "KIND",        "DECIMALS",
      "WIDTH",    "SEARCH",       "AROUND",    "SPIRAL",     "RASTER",    "REMEMBERING", "WITHIN",
      "MM",       "LOCAL",        "OFF",       "IS",         "AFTER",     "INPUT",       "TIMEOUT",
      "SENSOR"};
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
    if (begins_with_name(name, prefix) && taken.insert(fold_case(name)).second) out.push_back(name);
  }
  for (const std::string_view keyword : language_keywords()) {
    if (!begins_with_name(keyword, prefix)) continue;
    std::string word(keyword);
    if (lower_keywords) word = fold_case(word);
    if (taken.insert(fold_case(word)).second) out.push_back(std::move(word));
  }
  std::sort(out.begin(), out.end(), before);
  return out;
}

std::string common_completion(std::string_view typed, const std::vector<std::string>& candidates) {
  if (candidates.empty()) return std::string(typed);
  const std::string& first = candidates.front();
  std::size_t shared = first.size();
  for (const std::string& c : candidates) {
    std::size_t i = 0;
    while (i < shared && i < c.size() && fold_letter(c[i]) == fold_letter(first[i])) ++i;
    shared = i;
  }
  if (shared <= typed.size()) return std::string(typed);
  return first.substr(0, shared);
}

namespace {

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.';
}

// The words of a statement's text in lower case, in order; other characters separate them, and a
// word `(` or `,` ... is kept as itself so that `TO (` is not `TO`.
std::vector<std::string> statement_words(std::string_view text) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (is_word_char(c)) {
      std::string w;
      while (i < text.size() && is_word_char(text[i])) w += fold_letter(text[i++]);
      words.push_back(std::move(w));
    } else if (c == ' ' || c == '\t') {
      ++i;
    } else if (c == '"') {  // a string is one word
      ++i;
      while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
      ++i;
      words.emplace_back("\"");
    } else {
      words.emplace_back(1, c);
      ++i;
    }
  }
  return words;
}

// How many of the words' parentheses are open at their end.
int open_parentheses(const std::vector<std::string>& words) {
  int open = 0;
  for (const std::string& w : words) open += w == "(" ? 1 : w == ")" ? -1 : 0;
  return open;
}

bool contains(const std::vector<std::string>& words, std::string_view w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

const std::vector<std::string>& statement_keywords() {
  static const std::vector<std::string> words = {
      "ABORT", "DEFINE", "ELSE",       "EMERGENCY", "END",    "FEED-FORWARD", "FOR",   "HALT",
      "IF",    "INDEX",  "INITIALIZE", "LET",       "MOVE",   "PERFORM",      "PRINT", "REPEAT",
      "SET",   "SHIFT",  "SIMULATE",   "TASK",      "TEACH",  "USE",          "WAIT",  "WHILE",
      "TRY",   "ON",     "RETRY",      "RAISE",     "SAFETY", "SEARCH",       "LOCAL", "SENSOR"};
  return words;
}

// Keywords in the case of the typed prefix, as completion_candidates() spells them.
std::vector<std::string> keywords_as_typed(std::string_view prefix,
                                           const std::vector<std::string>& keywords) {
  const bool lower_keywords = std::any_of(prefix.begin(), prefix.end(), is_lower) &&
                              std::none_of(prefix.begin(), prefix.end(), is_upper);
  std::vector<std::string> out = matching(prefix, keywords);
  if (lower_keywords) {
    for (std::string& w : out) w = fold_case(w);
  }
  return out;
}

// The inputs (or outputs) of every I/O device; of one device when `device` (lower case) is given.
std::vector<std::string> channels(const SessionNames& names, bool outputs, std::string_view device = {}) {
  std::vector<std::string> out;
  const auto& lists = outputs ? names.device_outputs : names.device_inputs;
  for (std::size_t i = 0; i < names.io_devices.size() && i < lists.size(); ++i) {
    if (!device.empty() && fold_case(names.io_devices[i]) != device) continue;
    out.insert(out.end(), lists[i].begin(), lists[i].end());
  }
  return out;
}

// The I/O devices that have a channel `channel` (lower case).
std::vector<std::string> devices_with(const SessionNames& names, std::string_view channel) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names.io_devices.size(); ++i) {
    for (const auto* lists : {&names.device_inputs, &names.device_outputs}) {
      if (i >= lists->size()) continue;
      for (const std::string& c : (*lists)[i]) {
        if (fold_case(c) == channel) out.push_back(names.io_devices[i]);
      }
    }
  }
  return out;
}

// Digital I/O (language.md, *Digital I/O*): what `SET`, `WAIT FOR`, `SIMULATE INPUT` and a
// channel's `OF` want next; none: no rule of theirs applies.
std::optional<std::vector<std::string>> wanted_io(const std::vector<std::string>& words,
                                                  std::string_view word,
                                                  const std::vector<std::string>& ahead,
                                                  const SessionNames& names) {
  if (ahead.size() >= 2 && ahead[0] == "of") {  // before `OF device`: its channels
    std::vector<std::string> own = channels(names, false, ahead[1]);
    const std::vector<std::string> outputs = channels(names, true, ahead[1]);
    own.insert(own.end(), outputs.begin(), outputs.end());
    if (!own.empty()) return matching(word, own);
  }
  if (words.empty()) return std::nullopt;
  const std::string& first = words.front();
  const std::string& previous = words.back();
  const std::string before_previous = words.size() >= 2 ? words[words.size() - 2] : std::string();
  if (first == "set" && words.size() == 1) {
    std::vector<std::string> out = keywords_as_typed(word, {"SPEED", "ACCELERATION"});
    const std::vector<std::string> outputs = matching(word, channels(names, true));
    out.insert(out.end(), outputs.begin(), outputs.end());
    return out;
  }
  if (first == "wait" && previous == "for" && words.size() == 2)
    return matching(word, channels(names, false));
  if (first == "simulate" && previous == "input") return matching(word, channels(names, false));
  if ((first == "set" && previous == "to" && contains(words, "of") && words[1] != "speed" &&
       words[1] != "acceleration") ||
      (first == "wait" && previous == "is") ||
      (first == "simulate" && contains(words, "input") && previous == "as")) {
    return keywords_as_typed(word, {"ON", "OFF"});
  }
  if (first == "wait" && contains(words, "for") && words.size() == 5) {
    return keywords_as_typed(word, {"IS", "WITHIN"});
  }
  if (previous == "of") {
    const std::vector<std::string> devices = devices_with(names, before_previous);
    if (!devices.empty()) return matching(word, devices);
  }
  return std::nullopt;
}

bool is_component(std::string_view w) {
  return w == "x" || w == "y" || w == "z" || w == "o" || w == "a" || w == "t";
}

// The names that the words of the statement so far want next, if they say; none: no rule applies.
std::optional<std::vector<std::string>> wanted_names(const std::vector<std::string>& words,
                                                     std::string_view word, std::string_view after,
                                                     const SessionNames& names) {
  // Before `OF sensor`: that sensor's attributes (and the components, before `OF state`).
  const std::vector<std::string> ahead = statement_words(after);
  if (auto io = wanted_io(words, word, ahead, names)) return io;
  if (ahead.size() >= 2 && ahead[0] == "of") {
    for (std::size_t i = 0; i < names.sensors.size() && i < names.sensor_attributes.size(); ++i) {
      if (fold_case(names.sensors[i]) == ahead[1]) return matching(word, names.sensor_attributes[i]);
    }
    for (const std::string& state : names.states) {
      if (fold_case(state) == ahead[1]) return matching(word, {"x", "y", "z", "o", "a", "t"});
    }
  }
  if (words.empty()) return std::nullopt;
  const std::string& first = words.front();
  const std::string& previous = words.back();
  const std::string before_previous = words.size() >= 2 ? words[words.size() - 2] : std::string();
  if (first == "on") {  // the fault kinds of a handler (language.md, *TRY*)
    return keywords_as_typed(
        word, {"SERVO", "READING", "CONFLICT", "DEVICE", "GUARD", "SAFETY", "SEARCH", "TIMEOUT", "ANY"});
  }
  if (first == "sensor") {  // language.md, *Switching a sensor off and on*
    if (previous == "sensor" && words.size() == 1) return matching(word, names.sensors);
    if (words.size() == 2) return keywords_as_typed(word, {"OFF", "ON"});
  }
  if (first == "search") {  // language.md, *SEARCH*
    if (previous == "search") return matching(word, names.actuators);
    if (previous == "around") return matching(word, names.states);
    if (previous == "in") return keywords_as_typed(word, {"SPIRAL", "RASTER"});
    if (previous == "spiral" || previous == "raster")
      return keywords_as_typed(word, {"REMEMBERING", "WITHIN"});
    if (previous == "remembering") return keywords_as_typed(word, {"WITHIN"});
    if (previous == "for" || previous == ",") return matching(word, names.attributes);
  }
  if (previous == "of" && before_previous == "contact") return matching(word, names.attributes);
  if (first == "retry" && previous == "at") return keywords_as_typed(word, {"MOST"});
  if (previous == "simulate") {
    return keywords_as_typed(
        word, {"MEASUREMENT", "SYSTEM", "ACTUATOR", "OFFSET", "FAILURE", "RECOVERY", "CONTACT", "INPUT"});
  }
  if (previous == "move" || previous == "halt" || previous == "initialize" || previous == "stop") {
    return matching(word, names.actuators);
  }
  if (previous == "perform") return matching(word, names.tasks);
  if (previous == "teach" || previous == "shift" || previous == "index" || previous == "indexing" ||
      previous == "at" || (previous == "define" && words.size() == 1)) {
    return matching(word, names.states);
  }
  if (previous == "by" && (before_previous == "indexed" || first == "index"))
    return matching(word, names.states);
  if (previous == "to" && first != "set" && first != "for" && !contains(words, "for")) {
    return matching(word, names.states);
  }
  if (previous == "between") return matching(word, names.attributes);
  if (previous == "," && first == "feed-forward" && open_parentheses(words) == 0) {
    // Another attribute of the FEED-FORWARD's sensor (language.md, *FEED-FORWARD*): `FEED-FORWARD
    // ERROR BETWEEN attribute OF sensor ...` names the sensor fifth.
    for (std::size_t i = 0; words.size() > 5 && words[4] == "of" && i < names.sensors.size() &&
                            i < names.sensor_attributes.size();
         ++i) {
      if (fold_case(names.sensors[i]) == words[5]) return matching(word, names.sensor_attributes[i]);
    }
    return matching(word, names.attributes);
  }
  if (previous == "in" && contains(words, "achieving")) return matching(word, names.attributes);
  // `... WITH c % CONFIDENCE`, a servo's or a feed-forward's own (docs/language.md).
  if (previous == "%" && (contains(words, "achieving") || first == "feed-forward"))
    return keywords_as_typed(word, {"CONFIDENCE"});
  if (previous == "of") {
    if (before_previous == "speed" || before_previous == "acceleration" || before_previous == "position" ||
        (before_previous == "noise" && contains(words, "actuator"))) {
      return matching(word, names.actuators);
    }
    if (before_previous == "offset") return matching(word, names.states);
    if (before_previous == "noise") return matching(word, names.sensors);
    if (before_previous == "failure" || before_previous == "recovery") {
      std::vector<std::string> out = names.sensors;  // or an I/O device, failing as a whole
      out.insert(out.end(), names.io_devices.begin(), names.io_devices.end());
      return matching(word, out);
    }
    if (is_component(before_previous)) {
      // `x OF`: a state, an actuator (its pose), or a sensor with an attribute of that name.
      std::vector<std::string> out = names.states;
      out.insert(out.end(), names.sensors.begin(), names.sensors.end());
      out.insert(out.end(), names.actuators.begin(), names.actuators.end());
      return matching(word, out);
    }
    std::vector<std::string> sensors;  // the sensors with that attribute, if any has it
    for (std::size_t i = 0; i < names.sensors.size() && i < names.sensor_attributes.size(); ++i) {
      for (const std::string& a : names.sensor_attributes[i]) {
        if (fold_case(a) == before_previous) sensors.push_back(names.sensors[i]);
      }
    }
    return matching(word, sensors.empty() ? names.sensors : sensors);
  }
  return std::nullopt;
}

}  // namespace

CompletionPlace completion_place(std::string_view before) {
  bool in_string = false;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const char c = before[i];
    if (in_string && c == '\\') {
      ++i;
    } else if (c == '"') {
      in_string = !in_string;
    } else if (!in_string && c == '#') {
      return CompletionPlace::comment;
    }
  }
  return in_string ? CompletionPlace::string : CompletionPlace::code;
}

std::vector<std::string> complete_statement(std::string_view before, std::string_view word,
                                            const SessionNames& names, std::string_view after) {
  // The statement the word stands in: after the last `THEN`, `ELSE` or `TIMES` on the line, since a
  // one-line block holds statements (`IF x THEN MOVE pu`).
  std::vector<std::string> words = statement_words(before);
  for (std::size_t i = words.size(); i-- > 0;) {
    if (words[i] == "then" || words[i] == "else" || words[i] == "times") {
      words.erase(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      break;
    }
  }
  if (auto wanted = wanted_names(words, word, after, names)) return std::move(*wanted);
  if (words.empty()) return keywords_as_typed(word, statement_keywords());
  return completion_candidates(word, names.all());
}

SessionNames cell_names_for_completion(const CellDefinitions& cell) {
  SessionNames names;
  if (cell.task) {
    for (const Actuator& a : cell.task->actuators()) names.actuators.push_back(a.name());
    std::set<std::string> seen;
    for (const Sensor& s : cell.task->sensors()) {
      names.sensors.push_back(s.name());
      names.sensor_attributes.emplace_back();
      for (const Attribute& a : s.attributes()) {
        names.sensor_attributes.back().push_back(a.name);
        if (seen.insert(fold_case(a.name)).second) names.attributes.push_back(a.name);
      }
    }
  }
  if (cell.task) {
    const IoChannels& channels = cell.task->io_channels();
    for (const std::string& device : channels.devices()) {
      names.io_devices.push_back(device);
      names.device_inputs.emplace_back();
      names.device_outputs.emplace_back();
      for (const IoChannel* c : channels.of_device(device)) {
        (c->is_output() ? names.device_outputs : names.device_inputs).back().push_back(c->name);
      }
    }
  }
  if (cell.states) {
    for (const State& s : *cell.states) names.states.push_back(s.name());
  }
  names.variables.push_back("cycle");  // language.md: the built-in variable
  return names;
}

}  // namespace slp
