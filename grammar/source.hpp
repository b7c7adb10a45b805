#pragma once
// Source text and positions in it. Every AST node and definition record carries a SourceRange.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

struct SourcePosition {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in bytes
};

struct SourceRange {
  std::shared_ptr<const std::string> file;  // the file's name as given by the user
  SourcePosition begin;
  SourcePosition end;  // one past the last character

  std::string_view file_name() const {
    return file ? std::string_view(*file) : std::string_view("<unknown>");
  }
};

// A file's name and text, with the line starts indexed so a diagnostic can quote a line.
class SourceFile {
 public:
  SourceFile(std::string name, std::string text);

  const std::shared_ptr<const std::string>& name() const { return name_; }
  const std::string& text() const { return text_; }
  int line_count() const { return static_cast<int>(line_starts_.size()); }
  // The text of line `line` (1-based) without its line break; empty when out of range.
  std::string_view line(int line) const;
  // The position of byte `offset` of the text.
  SourcePosition position(std::size_t offset) const;
  SourceRange range(std::size_t begin_offset, std::size_t end_offset) const;

 private:
  std::shared_ptr<const std::string> name_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

// The files a run has read, so that diagnostics pointing into any of them can quote their lines.
class SourceMap {
 public:
  const SourceFile& add(std::string name, std::string text);
  const SourceFile* find(std::string_view name) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

}  // namespace slp
