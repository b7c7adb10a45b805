#pragma once
// Source text and positions in it. Every AST node and definition record carries a SourceRange.

#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

struct SourcePosition {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in bytes
};

// A file's name, interned: one copy of each name for the whole process, never freed, so that the
// ranges of a large program (hundreds of thousands) copy a pointer, not a reference count.
class FileName {
 public:
  FileName() = default;  // no file
  explicit FileName(std::string_view name);
  // For a name held by a shared pointer; a null pointer is no file.
  FileName(const std::shared_ptr<const std::string>& name);  // implicit, as the pointer was

  explicit operator bool() const { return name_ != nullptr; }
  const std::string& operator*() const { return *name_; }
  const std::string* operator->() const { return name_; }

 private:
  const std::string* name_ = nullptr;
};

struct SourceRange {
  FileName file;  // the file's name as given by the user
  SourcePosition begin;
  SourcePosition end;  // one past the last character

  std::string_view file_name() const {
    return file ? std::string_view(*file) : std::string_view("<unknown>");
  }
};

// A file's name and text. A UTF-8 byte-order mark at the start (what some Windows editors write)
// is no part of the text: the parsers, the positions and the quoted lines begin after it. Its lines are
// indexed as far as they are asked for (a diagnostic quoting line 8 of a 1 MB file scans eight lines): the
// parser counts lines on its own as it reads.
class SourceFile {
 public:
  SourceFile(std::string name, std::string text);
  // Text held elsewhere (a file mapped into memory), kept by `keeper` as long as the SourceFile.
  SourceFile(std::string name, std::string_view text, std::shared_ptr<const void> keeper);
  SourceFile(const SourceFile&) = delete;  // text() may view the file's own string
  SourceFile& operator=(const SourceFile&) = delete;

  FileName name() const { return name_; }
  std::string_view text() const { return text_; }
  int line_count() const;
  bool has_line(int line) const { return line >= 1 && index_lines(line + 1) >= line; }
  // The text of line `line` (1-based) without its line break; empty when out of range.
  std::string_view line(int line) const;
  // The position of byte `offset` of the text.
  SourcePosition position(std::size_t offset) const;
  SourceRange range(std::size_t begin_offset, std::size_t end_offset) const;

 private:
  // Indexes lines until `lines` are known or the text ends, and the line breaks before `offset`;
  // returns how many lines are known.
  int index_lines(int lines, std::size_t offset = 0) const;

  FileName name_;
  std::string owned_text_;
  std::shared_ptr<const void> keeper_;
  std::string_view text_;                            // owned_text_, or text kept by keeper_
  mutable std::mutex index_mutex_;                   // a seed study's threads share the files
  mutable std::vector<std::size_t> line_starts_{0};  // where each known line begins
  mutable std::size_t indexed_ = 0;                  // text before this is indexed
};

// One UTF-8 character of a text: its code point and its length in bytes; a length of 0 when the
// bytes at that place are no well-formed UTF-8 sequence (a stray continuation byte, a sequence cut
// short, an overlong form, a surrogate, a code point past U+10FFFF).
struct Utf8Character {
  char32_t code_point = 0;
  std::size_t length = 0;
};
Utf8Character utf8_character_at(std::string_view text, std::size_t at);

// The files a run has read, so that diagnostics pointing into any of them can quote their lines.
class SourceMap {
 public:
  const SourceFile& add(std::string name, std::string text);
  const SourceFile& add(std::string name, std::string_view text, std::shared_ptr<const void> keeper);
  const SourceFile* find(std::string_view name) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

}  // namespace slp
