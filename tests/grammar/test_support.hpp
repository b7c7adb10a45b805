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

// The record of a definition file that must parse without a diagnostic.
template <class Record>
Record loaded(DefinitionResult<Record> result) {
  INFO(listing(result.diagnostics));
  REQUIRE(result.diagnostics.empty());
  REQUIRE(result.record);
  return std::move(*result.record);
}

}  // namespace slp::test
