#include "interpreter/repl_input.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "names/names.hpp"

namespace slp {

namespace {

enum class TokenKind { word, other, line_end };

struct Token {
  TokenKind kind = TokenKind::other;
  std::string word;       // a word in lower case
  bool after_of = false;  // the word follows OF, so it is a name whatever it spells
};

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_letter(c) || is_digit(c) || c == '_'; }

bool is_block_word(std::string_view w) {
  return w == "if" || w == "repeat" || w == "for" || w == "while" || w == "task" || w == "try" ||
         w == "safety";
}

// The words that begin a statement (grammar/program_rules.hpp, `statement`); every one is
// reserved, so inside a FOR or WHILE head it can only be the first statement of the body.
bool is_statement_keyword(std::string_view w) {
  static constexpr std::array<std::string_view, 30> words = {
      "abort", "define",     "emergency", "end",   "feed-forward", "for",   "halt",   "if",
      "index", "initialize", "let",       "move",  "perform",      "print", "repeat", "set",
      "shift", "simulate",   "task",      "teach", "use",          "wait",  "while",  "else",
      "try",   "on",         "retry",     "raise", "safety",       "search"};
  return std::find(words.begin(), words.end(), w) != words.end();
}

// What the last thing on the current line was, for the continuation rule.
enum class LineEnd { nothing, comma, open_paren, and_word, other };

struct Tokens {
  std::vector<Token> tokens;
  bool continued = false;
};

// Splits `text` into words, other tokens and the ends of logical lines; a line break after a
// trailing `,`, `(` or AND (and the blank or comment lines after it) joins the lines, as the
// grammar's `continuation` does.
Tokens tokenize(std::string_view text) {
  Tokens result;
  LineEnd last = LineEnd::nothing;
  bool continuing = false;  // inside a statement continued from an earlier line
  bool previous_was_of = false;
  std::size_t i = 0;
  const std::size_t n = text.size();
  const auto other = [&](LineEnd kind) {
    result.tokens.push_back({TokenKind::other, {}, false});
    last = kind;
    previous_was_of = false;
  };
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      if (last == LineEnd::comma || last == LineEnd::open_paren || last == LineEnd::and_word) {
        continuing = true;
      } else if (last != LineEnd::nothing || !continuing) {
        continuing = false;
        result.tokens.push_back({TokenKind::line_end, {}, false});
        previous_was_of = false;
      }
      last = LineEnd::nothing;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
    } else if (c == '"') {  // one line, `\"` and `\\` escaped
      ++i;
      while (i < n && text[i] != '"' && text[i] != '\n')
        i += (text[i] == '\\' && i + 1 < n && text[i + 1] != '\n') ? 2 : 1;
      if (i < n && text[i] == '"') ++i;
      other(LineEnd::other);
    } else if (is_letter(c)) {  // language.md, *Names*: joined by `-` and `.` but not ending in them
      std::string word;
      while (i < n) {
        if (is_name_char(text[i])) {
          word += fold_letter(text[i++]);
          continue;
        }
        std::size_t j = i;
        while (j < n && (text[j] == '-' || text[j] == '.')) ++j;
        if (j == i || j == n || !is_name_char(text[j])) break;
        word.append(text.substr(i, j - i));
        i = j;
      }
      const bool after_of = previous_was_of;
      last = (word == "and" && !after_of) ? LineEnd::and_word : LineEnd::other;
      previous_was_of = word == "of" && !after_of;
      result.tokens.push_back({TokenKind::word, std::move(word), after_of});
    } else if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {  // `30`, `.2`, `1e-3`
      while (i < n && is_digit(text[i])) ++i;
      if (i < n && text[i] == '.') ++i;
      while (i < n && is_digit(text[i])) ++i;
      if (i < n && (text[i] == 'e' || text[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < n && (text[j] == '+' || text[j] == '-')) ++j;
        if (j < n && is_digit(text[j])) {
          i = j;
          while (i < n && is_digit(text[i])) ++i;
        }
      }
      other(LineEnd::other);
    } else {
      ++i;
      other(c == ',' ? LineEnd::comma : c == '(' ? LineEnd::open_paren : LineEnd::other);
    }
  }
  result.continued = last == LineEnd::comma || last == LineEnd::open_paren || last == LineEnd::and_word ||
                     (last == LineEnd::nothing && continuing);
  return result;
}

// Where the scan stands in the statement being read.
enum class Expect {
  statement,     // a statement starts here
  rest,          // inside a statement that opens no block: only a closer matters
  if_test,       // the test of IF or ELSE IF, up to THEN
  repeat_count,  // the count of REPEAT, up to TIMES
  head,          // the head of FOR or WHILE, up to the first statement keyword
  task_name,     // the name after TASK
  after_else,    // right after ELSE: IF here continues the same IF
};

}  // namespace

ChunkScan scan_chunk(std::string_view text) {
  const Tokens lexed = tokenize(text);
  const std::vector<Token>& tokens = lexed.tokens;
  ChunkScan scan;
  scan.continued = lexed.continued;
  Expect expect = Expect::statement;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind == TokenKind::line_end) {
      expect = Expect::statement;
      continue;
    }
    scan.empty = false;
    const bool starts = expect == Expect::statement || expect == Expect::after_else;
    if (t.kind == TokenKind::other || t.after_of) {
      if (starts || expect == Expect::task_name) expect = Expect::rest;
      continue;
    }
    const std::string& w = t.word;
    if (w == "end" && i + 1 < tokens.size() && tokens[i + 1].kind == TokenKind::word &&
        is_block_word(tokens[i + 1].word)) {
      scan.open_blocks = std::max(0, scan.open_blocks - 1);
      ++i;
      expect = Expect::statement;
      continue;
    }
    if (w == "endif" || w == "endrepeat" || w == "endfor" || w == "endwhile" || w == "endtask" ||
        w == "endtry" || w == "endsafety") {
      // `ENDIF`: an error (it is `END IF`), but the parser ends the block there (program_rules.hpp).
      scan.open_blocks = std::max(0, scan.open_blocks - 1);
      expect = Expect::statement;
      continue;
    }
    if (w == "else") {
      expect = Expect::after_else;
      continue;
    }
    if (w == "on" && expect == Expect::statement) {  // a TRY's handler: its kinds, then its body
      expect = Expect::rest;
      continue;
    }
    switch (expect) {
      case Expect::statement:
      case Expect::after_else:
        if (w == "if") {
          if (expect == Expect::statement) ++scan.open_blocks;
          expect = Expect::if_test;
        } else if (w == "repeat") {
          ++scan.open_blocks;
          expect = Expect::repeat_count;
        } else if (w == "for" || w == "while") {
          ++scan.open_blocks;
          expect = Expect::head;
        } else if (w == "task") {
          ++scan.open_blocks;
          expect = Expect::task_name;
        } else if (w == "try" || w == "safety") {
          ++scan.open_blocks;
          expect = Expect::rest;  // TRY's body and SAFETY WHEN test's begin on the next line
        } else {
          expect = Expect::rest;  // USE TASK "f", END INDEXING s, MOVE ..., LET ...
        }
        break;
      case Expect::if_test:
        if (w == "then") expect = Expect::statement;
        break;
      case Expect::repeat_count:
        if (w == "times") expect = Expect::statement;
        break;
      case Expect::head:
        if (is_statement_keyword(w)) {
          expect = Expect::statement;
          --i;  // read this word again as the body's first statement
        }
        break;
      case Expect::task_name:
        expect = Expect::statement;
        break;
      case Expect::rest:
        break;
    }
  }
  return scan;
}

}  // namespace slp
