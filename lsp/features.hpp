#pragma once
// The answers to an editor's questions about an open program (LSP 3.17, *Language Features*),
// each from the document's text and its last check (lsp/analysis.hpp): plain functions from the
// request's position to the result's JSON, tested without a client.

#include <optional>

#include "lsp/analysis.hpp"
#include "lsp/json_rpc.hpp"
#include "lsp/text_document.hpp"
#include "runtime/learned_model.hpp"

namespace slp::lsp {

// textDocument/codeAction: a quick fix for each did-you-mean of the check (in the message or in a
// note) whose name lies in `range`: replace the name by the one suggested.
Json code_actions(const Analysis& analysis, const TextDocument& document, const Range& range,
                  PositionEncoding encoding);

// textDocument/completion: the REPL's rules (language/completion.hpp) on the line's text before and
// after the word at `position`, with the names of the check's cell, its variables and tasks.
Json completion(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding);

// textDocument/hover: an actuator's, sensor's or state's definition as its files write it, a
// task's or a variable's line; with a learned model, what it learned of the name's pairs (K, v, u).
// Null when the position is on no such name.
Json hover(const Analysis& analysis, const TextDocument& document, const Position& position,
           PositionEncoding encoding, const LearnedModel* model);

// textDocument/definition: the Locations of find_definition(); null when none.
Json definition(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding);

// textDocument/references: every place of the name in the document (not in comments or strings),
// and its definitions when `include_declaration`.
Json references(const Analysis& analysis, const TextDocument& document, const Position& position,
                PositionEncoding encoding, bool include_declaration);

// textDocument/documentSymbol: the program's tasks (with their parameters) and the states it
// teaches (TEACH, DEFINE), as DocumentSymbols in source order.
Json document_symbols(const Analysis& analysis, PositionEncoding encoding);

}  // namespace slp::lsp
