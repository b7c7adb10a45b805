#pragma once
// Line editing for `slp repl` on a terminal, through libedit's readline interface
// (docs/building.md): prompts, history kept in a file across sessions, tab completion.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "interpreter/repl_completion.hpp"

namespace slp {

// Where the history is kept (docs/repl.md), from the environment's values (null when unset):
// $SLP_HISTORY when set (set and empty: keep no history file), else $XDG_STATE_HOME/slp/history
// when XDG_STATE_HOME is an absolute path, else $HOME/.slp_history; none without a HOME.
std::optional<std::filesystem::path> history_file(const char* slp_history, const char* xdg_state_home,
                                                  const char* home);

// Makes the history file's folder ready: `create_folder` (the XDG default, docs/repl.md) creates
// it; otherwise ($SLP_HISTORY, $HOME) the folder must exist already, as slp never makes folders a
// user named. Returns the warning to show when the folder is missing or cannot be made: the
// history is then kept for the session only, and no file is written.
std::optional<std::string> prepare_history_folder(const std::filesystem::path& file, bool create_folder);

// The lines that history keeps: at most this many, the oldest dropped first.
inline constexpr int history_size = 1000;

class LineEditor {
 public:
  // What completes `word` given the line in front of it (repl_completion.hpp, complete_line).
  using Completer =
      std::function<LineCompletion(std::string_view before, std::string_view word, std::string_view after)>;

  // Reads the history file, if any, and installs the completion. Sets LC_CTYPE so that the line
  // is read in the terminal's encoding, UTF-8 where the environment names none (and restores it
  // when it ends): libedit drops what the locale does not call a character. One editor at a time: libedit's
  // completion callback is a plain C function, and finds this editor through a static pointer
  // that is set here and cleared by the destructor (the only global of the REPL).
  LineEditor(std::optional<std::filesystem::path> history, Completer completer);
  ~LineEditor();
  LineEditor(const LineEditor&) = delete;
  LineEditor& operator=(const LineEditor&) = delete;

  // Shows `prompt` and reads a line; none at end of input (Ctrl-D on an empty line).
  std::optional<std::string> read_line(const std::string& prompt);
  // Adds a line to the history and writes the history file (so a session that is killed keeps it).
  // Returns a warning to show, once, when the file cannot be written.
  std::optional<std::string> remember(const std::string& line);

  // For libedit's callbacks (repl_line_editor.cpp).
  LineCompletion complete(std::string_view before, std::string_view word, std::string_view after) const;
  std::vector<std::string>& matches() { return matches_; }
  std::size_t& next_match() { return next_match_; }

 private:
  std::optional<std::filesystem::path> history_;
  Completer completer_;
  std::vector<std::string> matches_;  // of the completion in progress
  std::size_t next_match_ = 0;
  bool warned_ = false;
  std::string previous_ctype_;  // LC_CTYPE before this editor, restored by the destructor
};

}  // namespace slp
