#pragma once
// What the fuzz targets share: the lay-up cell of the repository's definitions/layup, read once
// per process (every input is checked or run against the same cell), and a stream that discards
// what it is given (the targets exercise the printing of diagnostics, not the terminal).

#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/definition_files.hpp"

namespace slp::fuzz {

// The lay-up cell's three definition files in the source tree (SLP_SOURCE_DIR, set by CMake).
inline DefinitionPaths layup_paths() {
  const std::string folder = std::string(SLP_SOURCE_DIR) + "/definitions/layup/";
  return {folder + "layup.itask", folder + "layup.states", folder + "layup.pos"};
}

// The lay-up cell's records and built cell. Aborts when they do not load cleanly: a fuzz target
// against a broken cell would find nothing.
struct LayupCell {
  SourceMap sources;
  DefinitionRecords records;
  CellDefinitions cell;
};
const LayupCell& layup_cell();

class NullBuffer final : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// An ostream that accepts everything and keeps nothing.
class NullStream final : public std::ostream {
 public:
  NullStream() : std::ostream(&buffer_) {}

 private:
  NullBuffer buffer_;
};

// Renders every diagnostic as `slp check` prints them, text and JSON, into nothing.
void print_everything(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources);

}  // namespace slp::fuzz
