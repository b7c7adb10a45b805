#include "interpreter/repl_line_editor.hpp"

#include <editline/readline.h>

#include <clocale>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <system_error>

#include <langinfo.h>

namespace slp {

namespace {

// The editor whose session is running: libedit's completion callbacks are plain C functions
// with no user pointer, so this is how they find it. Set by LineEditor's constructor, cleared by
// its destructor.
LineEditor* active_editor = nullptr;

// libedit asks for the matches one at a time (state 0 first) and frees each string it is given.
char* next_match(const char* /*text*/, int state) {
  LineEditor* editor = active_editor;
  if (!editor) return nullptr;
  if (state == 0) editor->next_match() = 0;
  std::size_t& next = editor->next_match();
  if (next >= editor->matches().size()) return nullptr;
  return strdup(editor->matches()[next++].c_str());
}

char** attempt_completion(const char* text, int start, int end) {
  LineEditor* editor = active_editor;
  if (!editor) return nullptr;
  const std::string_view line(rl_line_buffer ? rl_line_buffer : "");
  const std::string_view before =
      line.substr(0, std::min(line.size(), static_cast<std::size_t>(std::max(start, 0))));
  const std::string_view after =
      line.substr(std::min(line.size(), static_cast<std::size_t>(std::max(end, 0))));
  LineCompletion completion = editor->complete(before, text, after);
  rl_attempted_completion_over = 1;
  rl_completion_append_character = ' ';
  if (completion.file_names) {
    // Our own file names, not libedit's: a folder completes with `/` and no blank, so that Tab goes
    // on into it (docs/repl.md); a file in a string closes the string.
    // `/` breaks words (for `a/b`), so the path's folders stand before `text`: complete the whole
    // path, and offer what replaces `text`.
    std::size_t path_begin = before.size();
    while (path_begin > 0 && before[path_begin - 1] != ' ' && before[path_begin - 1] != '\t' &&
           before[path_begin - 1] != '"')
      --path_begin;
    const std::string folders(before.substr(path_begin));
    completion.candidates = file_candidates(folders + text);
    for (std::string& candidate : completion.candidates) candidate.erase(0, folders.size());
    if (completion.candidates.size() == 1) {
      const bool folder = completion.candidates.front().ends_with('/');
      rl_completion_append_character = folder ? '\0' : completion.in_string ? '"' : ' ';
    }
  }
  if (completion.candidates.empty()) return nullptr;
  const std::string common = common_completion(text, completion.candidates);
  editor->matches() = std::move(completion.candidates);
  char** matches = rl_completion_matches(text, next_match);
  if (matches && matches[0]) {  // libedit frees every entry with free()
    std::free(matches[0]);
    matches[0] = strdup(common.c_str());
  }
  return matches;
}

// Names contain `-` and `.` (language.md), so those do not break a word; `:` starts a command.
constexpr const char* word_breaks = " \t\n\"\\'`@$><=;|&{(,)+*/";

}  // namespace

std::optional<std::filesystem::path> history_file(const char* slp_history, const char* xdg_state_home,
                                                  const char* home) {
  if (slp_history) {
    if (*slp_history == '\0') return std::nullopt;
    return std::filesystem::path(slp_history);
  }
  // The XDG base directory specification: a relative XDG_STATE_HOME is to be ignored.
  if (xdg_state_home && *xdg_state_home && std::filesystem::path(xdg_state_home).is_absolute()) {
    return std::filesystem::path(xdg_state_home) / "slp" / "history";
  }
  if (home && *home) return std::filesystem::path(home) / ".slp_history";
  return std::nullopt;
}

std::optional<std::string> prepare_history_folder(const std::filesystem::path& file, bool create_folder) {
  if (!file.has_parent_path()) return std::nullopt;  // the working folder
  const std::filesystem::path folder = file.parent_path();
  std::error_code error;
  if (create_folder) std::filesystem::create_directories(folder, error);
  if (std::filesystem::is_directory(folder, error)) return std::nullopt;
  return "warning: the folder of the history file `" + file.string() + "` does not exist" +
         (create_folder ? " and cannot be made" : "") + "; history is kept for this session only";
}

namespace {

// Sets LC_CTYPE for the terminal's characters; returns the LC_CTYPE it replaced.
std::string read_characters_as_typed() {
  const char* before = std::setlocale(LC_CTYPE, nullptr);
  std::string previous = before ? before : "C";
  // libedit reads a line as characters of LC_CTYPE's encoding (mbrtowc), and in the "C" locale
  // every process starts in, a byte above 0x7f is no character: it was dropped without a word
  // (`PRINT "größe"` ran as `PRINT "gre"`). The terminal's characters are the environment's
  // LC_CTYPE; where that is plain ASCII (C, POSIX, unset), UTF-8, as strings are (language.md).
  // Only LC_CTYPE: numbers are still read and printed with `.`.
  if (std::setlocale(LC_CTYPE, "") == nullptr || std::string_view(nl_langinfo(CODESET)) == "ANSI_X3.4-1968") {
    if (std::setlocale(LC_CTYPE, "C.UTF-8") == nullptr) std::setlocale(LC_CTYPE, previous.c_str());
  }
  return previous;
}

}  // namespace

LineEditor::LineEditor(std::optional<std::filesystem::path> history, Completer completer)
    : history_(std::move(history)),
      completer_(std::move(completer)),
      previous_ctype_(read_characters_as_typed()) {
  rl_readline_name = "slp";  // `slp:` lines of ~/.editrc apply
  rl_initialize();
  using_history();
  stifle_history(history_size);
  if (history_) read_history(history_->c_str());  // a missing file is an empty history
  rl_basic_word_break_characters = word_breaks;
  rl_attempted_completion_function = attempt_completion;
  active_editor = this;
}

LineEditor::~LineEditor() {
  rl_attempted_completion_function = nullptr;
  active_editor = nullptr;
  std::setlocale(LC_CTYPE, previous_ctype_.c_str());
}

std::optional<std::string> LineEditor::read_line(const std::string& prompt) {
  char* line = readline(prompt.c_str());
  if (!line) return std::nullopt;
  std::string text(line);
  std::free(line);
  return text;
}

std::optional<std::string> LineEditor::remember(const std::string& line) {
  add_history(line.c_str());
  if (!history_ || write_history(history_->c_str()) == 0 || warned_) return std::nullopt;
  warned_ = true;
  return "warning: cannot write the history file `" + history_->string() +
         "`; history is kept for this session only";
}

LineCompletion LineEditor::complete(std::string_view before, std::string_view word,
                                    std::string_view after) const {
  return completer_(before, word, after);
}

}  // namespace slp
