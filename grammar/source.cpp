#include "grammar/source.hpp"

#include <algorithm>

namespace slp {

SourceFile::SourceFile(std::string name, std::string text)
    : name_(std::make_shared<const std::string>(std::move(name))), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

std::string_view SourceFile::line(int line) const {
  if (line < 1 || line > line_count()) return {};
  const std::size_t begin = line_starts_[static_cast<std::size_t>(line - 1)];
  std::size_t end = line < line_count() ? line_starts_[static_cast<std::size_t>(line)] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

SourcePosition SourceFile::position(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto after = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line_index = static_cast<std::size_t>(after - line_starts_.begin()) - 1;
  return {static_cast<int>(line_index) + 1, static_cast<int>(offset - line_starts_[line_index]) + 1};
}

SourceRange SourceFile::range(std::size_t begin_offset, std::size_t end_offset) const {
  return {name_, position(begin_offset), position(end_offset)};
}

const SourceFile& SourceMap::add(std::string name, std::string text) {
  files_.push_back(std::make_unique<SourceFile>(std::move(name), std::move(text)));
  return *files_.back();
}

const SourceFile* SourceMap::find(std::string_view name) const {
  // The newest file of a name wins: a REPL or a re-read file replaces the older text.
  for (auto it = files_.rbegin(); it != files_.rend(); ++it) {
    if (*(*it)->name() == name) return it->get();
  }
  return nullptr;
}

}  // namespace slp
