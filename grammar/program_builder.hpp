#pragma once
// The state of one parse of a program: the pieces of the statement being read, the blocks being
// filled and the diagnostics. The actions of parse.cpp push pieces and assemble nodes from them;
// nothing survives the parse (a REPL parses again and again). No PEGTL here.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

class ProgramBuilder {
 public:
  // What a statement has seen so far, for the parts whose presence the pieces do not tell.
  enum Flag : unsigned {
    straight = 1u << 0,       // MOVE ... STRAIGHT TO
    indexed = 1u << 1,        // MOVE ... INDEXED BY
    steps = 1u << 2,          // MOVE ... IN n STEPS
    moved_by = 1u << 3,       // MOVE ... BY vector
    use_states = 1u << 4,     // USE STATES
    use_positions = 1u << 5,  // USE POSITIONS
    broken = 1u << 6,         // a block header had a syntax error: leave the statement out
    until = 1u << 7,          // MOVE ... UNTIL test
    decimals = 1u << 8,       // PRINT ... WITH n DECIMALS, for the item being read
    width = 1u << 9,          // PRINT ... WIDTH w, for the item being read
    unclosed = 1u << 10,      // the block's closer is missing (already reported)
    raster = 1u << 11,        // SEARCH ... IN RASTER
    confident = 1u << 12,     // ... WITH c % CONFIDENCE
    remembering = 1u << 13,   // SEARCH ... REMEMBERING
    level_off = 1u << 20,     // SET ... TO OFF, WAIT FOR ... IS OFF, SIMULATE INPUT ... AS OFF
    after = 1u << 21,         // SIMULATE INPUT ... AFTER t SECONDS
  };

  // The sizes of the piece stacks when a statement began, so that a statement with a syntax error
  // can be taken back and the next one starts clean.
  struct Frame {
    std::size_t begin = 0;  // byte offset of the statement's first character
    std::size_t expressions = 0, names = 0, conditions = 0, strings = 0, print_items = 0, marks = 0;
    std::size_t fault_kinds = 0, handlers = 0;
    std::size_t statements = 0, body_marks = 0, done_blocks = 0;
    unsigned flags = 0;
  };

  // The names read get the ids first_name_id, first_name_id + 1, ... (Name::id).
  explicit ProgramBuilder(const SourceFile& source, std::uint32_t first_name_id = 0);

  std::string_view text() const { return text_; }
  std::size_t offset(const char* p) const { return static_cast<std::size_t>(p - text_.data()); }
  // `offset` moved back over the blanks before it: where the last token ended.
  std::size_t trim_back(std::size_t offset) const;
  SourceRange range(std::size_t begin, std::size_t end);
  // Positions are asked for mostly in increasing order, most on the line of the one before: lines
  // are counted on from the last one.
  SourcePosition position(std::size_t offset) {
    if (offset >= line_starts_.back() && offset <= scanned_) {
      return {static_cast<int>(line_starts_.size()), static_cast<int>(offset - line_starts_.back()) + 1};
    }
    return position_elsewhere(offset);
  }
  // The byte offset of a position already handed out by position() (its line has been read).
  std::size_t offset_at(SourcePosition p) const {
    return line_starts_[static_cast<std::size_t>(p.line - 1)] + static_cast<std::size_t>(p.column - 1);
  }
  // Pushes the name spelled by text_[begin, end) onto `names`, with the next id.
  void push_name(std::size_t begin, std::size_t end);
  // The id the next name will get.
  std::uint32_t next_name_id() const { return next_name_id_; }
  // Pushes an expression of `range` onto `expressions`, its node still to be set.
  Expression& push_expression(SourceRange range);

  void report(std::size_t begin, std::size_t end, std::string message);
  void report_at(SourceRange range, std::string message);
  // A failed `must<>`: fills the message's placeholders and points at the token at `offset`.
  // `word` is the keyword that was expected, if any: when the token before is that very word, a
  // name was left out and the keyword read as the name, and the message says so.
  void report_expected(std::string_view message, std::string_view keyword, std::size_t offset,
                       std::string_view word = {});
  // A character outside ASCII at byte `at`, where the grammar stops: one error that says so (a
  // letter in a name, a dash for `-`, a typographic quote); false when it is none of those.
  bool report_not_ascii(std::size_t at);
  // A missing statement: also suggests the nearest statement keyword.
  void report_not_a_statement(std::size_t offset);
  std::size_t diagnostic_count() const { return diagnostics_.size(); }
  // Adds a note, at the diagnostic's own place, to the diagnostic numbered `diagnostic` (in the
  // order of reporting).
  void add_note(std::size_t diagnostic, std::string message);

  void open_frame(std::size_t begin);
  void close_frame() { frames_.pop_back(); }
  // Takes back everything the innermost statement has pushed, then forgets its frame.
  void restore_frame();
  Frame& frame() { return frames_.back(); }
  bool inside_block() const { return !body_marks.empty(); }

  Expression pop_expression();
  Name pop_name();
  StringLiteral pop_string();
  // The statement that began at frame().begin and ended at `statement_end`, appended to the block
  // being filled; returns its node to fill.
  // The node is built in place, so that its names and expressions are moved once, from the stacks.
  template <typename Node>
  Node& finish() {
    Statement& s = statements.emplace_back();
    s.range = range(frame().begin, statement_end);
    return s.node.template emplace<Node>();
  }
  // A body begins: the statements from here on are its own.
  void open_body() { body_marks.push_back(statements.size()); }
  // A body ends: its statements, in a block of their own, wait in done_blocks for their statement.
  void close_body();
  Block take_program();
  std::vector<Diagnostic> take_diagnostics();

  // The pieces, pushed and popped by the actions.
  std::vector<Expression> expressions;
  std::vector<Name> names;
  std::vector<Condition> conditions;
  std::vector<StringLiteral> strings;
  std::vector<PrintItem> print_items;
  std::vector<std::pair<FaultKind, SourceRange>> fault_kinds;  // of the ON line being read
  std::vector<FaultHandler> handlers;                          // ON lines read, their bodies to come
  std::vector<std::size_t> marks;                              // expressions.size() at each open `(`
  // The statements of the program and of the bodies being read, one stack so that a block is
  // allocated once, at its exact size, when it ends.
  std::vector<Statement> statements;
  std::vector<std::size_t> body_marks;      // statements.size() where each open body began
  std::vector<Block> done_blocks;           // bodies read, waiting for their statement
  std::size_t statement_end = 0;            // byte offset where the last statement's text ended
  std::vector<std::string> assigned_names;  // every LET and FOR variable read, parsed or not
  std::vector<Statement> orphans;  // the body of a block whose header failed, on the way to its place
  int expression_depth = 0;
  int block_depth = 0;
  int blocks_open_at_end = 0;                // blocks still open when the text ended
  std::size_t block_open_at_end_report = 0;  // the diagnostic that reports the innermost

 private:
  const SourceFile& source_;
  std::string_view text_;
  std::uint32_t next_name_id_;
  std::vector<Frame> frames_;
  std::vector<Diagnostic> diagnostics_;
  SourcePosition position_elsewhere(std::size_t offset);

  // The parser's own line index, extended as it reads: the text is scanned while it is at hand.
  std::vector<std::size_t> line_starts_{0};  // where each line begins, up to `scanned_`
  std::size_t scanned_ = 0;  // the line breaks before this are in line_starts_; no break in between
};

}  // namespace slp
