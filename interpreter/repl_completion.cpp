#include "interpreter/repl_completion.hpp"

#include <algorithm>
#include <filesystem>

#include "interpreter/repl_commands.hpp"
#include "language/session.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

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

std::vector<std::string> matching(std::string_view prefix, const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (const std::string& w : words) {
    if (begins_with_name(w, prefix)) out.push_back(w);
  }
  std::sort(out.begin(), out.end(),
            [](const std::string& a, const std::string& b) { return before_ignoring_case(a, b); });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

SessionNames session_names(const Session& session) {
  SessionNames names = cell_names_for_completion(session.cell());
  names.variables = session.variable_names();
  names.variables.push_back("cycle");  // language.md: the built-in variable
  std::sort(names.variables.begin(), names.variables.end());
  names.tasks = session.task_names();
  std::sort(names.tasks.begin(), names.tasks.end(),
            [](const std::string& a, const std::string& b) { return before_ignoring_case(a, b); });
  return names;
}

std::vector<std::string> file_candidates(std::string_view typed) {
  const std::size_t slash = typed.rfind('/');
  const std::string folder_part =
      slash == std::string_view::npos ? std::string() : std::string(typed.substr(0, slash + 1));
  const std::string_view prefix = slash == std::string_view::npos ? typed : typed.substr(slash + 1);
  const std::filesystem::path folder =
      folder_part.empty() ? std::filesystem::path(".") : std::filesystem::path(folder_part);
  std::vector<std::string> out;
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(prefix) || (name.starts_with('.') && !prefix.starts_with('.'))) continue;
    std::error_code ignored;
    out.push_back(folder_part + name + (it->is_directory(ignored) ? "/" : ""));
  }
  std::sort(out.begin(), out.end());
  return out;
}

LineCompletion complete_line(std::string_view before, std::string_view word, const SessionNames& names,
                             std::string_view after) {
  LineCompletion result;
  const std::string_view line = trim_left(before);
  if (line.empty() && !word.empty() && word.front() == ':') {
    for (const ReplCommand& c : repl_commands()) {
      if (begins_with_name(c.name, word)) result.candidates.emplace_back(c.name);
    }
    return result;
  }
  if (!line.empty() && line.front() == ':') {
    const std::vector<std::string_view> words = words_of(line);
    const CommandMatch match = find_command(words.front());
    if (!match.command) return result;
    if (match.command->kind == ReplCommandKind::load) {
      // The file is the first argument; its folders stand in `before` (`/` breaks words).
      const bool in_argument = !before.empty() && before.back() != ' ' && before.back() != '\t';
      result.file_names = words.size() == 1 || (words.size() == 2 && in_argument);
    } else if (match.command->kind == ReplCommandKind::pair) {
      if (words.size() == 1) result.candidates = matching(word, names.states);
      if (words.size() == 2) result.candidates = matching(word, names.sensors);
    }
    return result;
  }
  switch (completion_place(before)) {
    case CompletionPlace::string:
      result.file_names = true;
      result.in_string = true;
      return result;
    case CompletionPlace::comment:
      return result;
    case CompletionPlace::code:
      break;
  }
  result.candidates = complete_statement(before, word, names, after);
  return result;
}

}  // namespace slp
