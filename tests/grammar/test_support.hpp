#pragma once
// Helpers the grammar tests share.

#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

#include "grammar/definition_parse.hpp"
#include "grammar/diagnostic.hpp"

namespace slp::test {

// `line:column: message`, one diagnostic a line: what a failing assertion shows.
inline std::string listing(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    text += std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + ": " +
            d.message + "\n";
  }
  return text;
}

// `line:col: message` per diagnostic, then `  note line:col: message` per note.
inline std::string listing_with_notes(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    out += std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + ": " +
           d.message + "\n";
    for (const Diagnostic& n : d.notes) {
      out += "  note " + std::to_string(n.range.begin.line) + ":" + std::to_string(n.range.begin.column) +
             ": " + n.message + "\n";
    }
  }
  return out;
}

// The record of a definition file that must parse without a diagnostic.
template <class Record>
Record loaded(DefinitionResult<Record> result) {
  INFO(listing(result.diagnostics));
  REQUIRE(result.diagnostics.empty());
  REQUIRE(result.record);
  return std::move(*result.record);
}

}  // namespace slp::test
