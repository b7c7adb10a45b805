#pragma once
// The front end of the language: `.slp` text to a Program and every syntax error in it
// (language.md). No state survives a call, so a REPL may call parse() again and again.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

// How deep parentheses, unary operators and NOT (expressions), and IF/REPEAT/FOR/WHILE/TASK
// (blocks) may nest. Deeper input gets one error instead of exhausting the stack.
inline constexpr int max_expression_depth = 200;
inline constexpr int max_block_depth = 100;
// How many operators deep an expression's tree may be (depth(), ast.hpp): `1 + 1 + ... + 1` with
// 50,000 terms is read without nesting but is a tree 49,999 deep, which every later walk would
// recurse into. Deeper input gets one error, at the operator that goes too deep.
inline constexpr int max_operator_depth = 1000;

struct ParseResult {
  Program program;                      // every statement that parsed; a bad line is left out
  std::vector<Diagnostic> diagnostics;  // in source order
  // The only errors are that the text ended inside a block (`IF x THEN` with no `END IF` yet) or
  // after a trailing `,`, `(` or AND: a REPL should read another line and parse again.
  bool unfinished = false;
};

// Parses a whole program. After a syntax error the parser resumes at the next statement, so
// `diagnostics` lists every error of the file. The program's names get the ids first_name_id,
// first_name_id + 1, ... in the order read (Name::id; Program::end_name_id is the next free one):
// a REPL session parses each chunk from where the last one ended, so that one table of bindings
// holds every chunk's.
ParseResult parse(const SourceFile& source, std::uint32_t first_name_id = 0);
// The same for text that is not kept in a SourceMap (tests, one-off checks).
ParseResult parse(std::string_view text, std::string filename);

struct ExpressionResult {
  std::optional<Expression> expression;  // empty when there is an error
  std::vector<Diagnostic> diagnostics;
};

// Parses a lone arithmetic expression that fills the whole source, e.g. a sensor's size function
// `error / 10` (files.md). Positions are relative to `source`.
ExpressionResult parse_expression(const SourceFile& source);

// Whether `key` (lower case) is a reserved keyword, which a LET or FOR variable or a task may not be
// named (language.md, *Lexical rules*): the words that start a statement or stand next to an
// expression (`MOVE`, `END`, `TO`, `AND`, `THEN`, ...) and the function names. Words that only follow
// another keyword (`SPEED`, `OFFSET`, `ERROR`, `NOISE`, ...) are free.
bool is_keyword(std::string_view key);

}  // namespace slp
