#include "grammar/source.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <mutex>
#include <unordered_set>

namespace slp {

namespace {

struct NameHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view name) const { return std::hash<std::string_view>{}(name); }
};

// The names a process has read; elements of an unordered_set keep their address. Shared by the
// threads of a seed study, hence the lock; a run reads a handful of files, so it is never contended.
const std::string* intern(std::string_view name) {
  static std::mutex mutex;
  static auto* const names = new std::unordered_set<std::string, NameHash, std::equal_to<>>();  // never freed
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = names->find(name);
  if (found == names->end()) found = names->emplace(name).first;
  return &*found;
}

}  // namespace

FileName::FileName(std::string_view name) : name_(intern(name)) {}

FileName::FileName(const std::shared_ptr<const std::string>& name) : name_(name ? intern(*name) : nullptr) {}

SourceFile::SourceFile(std::string name, std::string text)
    : name_(name), owned_text_(std::move(text)), text_(owned_text_) {
  index_lines();
}

SourceFile::SourceFile(std::string name, std::string_view text, std::shared_ptr<const void> keeper)
    : name_(name), keeper_(std::move(keeper)), text_(text) {
  index_lines();
}

void SourceFile::index_lines() {
  line_starts_.push_back(0);
  const char* const begin = text_.data();
  const char* const end = begin + text_.size();
  for (const char* p = begin; const void* found = std::memchr(p, '\n', static_cast<std::size_t>(end - p));) {
    p = static_cast<const char*>(found) + 1;
    line_starts_.push_back(static_cast<std::size_t>(p - begin));
  }
}

std::string_view SourceFile::line(int line) const {
  if (line < 1 || line > line_count()) return {};
  const std::size_t begin = line_starts_[static_cast<std::size_t>(line - 1)];
  std::size_t end = line < line_count() ? line_starts_[static_cast<std::size_t>(line)] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return text_.substr(begin, end - begin);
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

const SourceFile& SourceMap::add(std::string name, std::string_view text,
                                 std::shared_ptr<const void> keeper) {
  files_.push_back(std::make_unique<SourceFile>(std::move(name), text, std::move(keeper)));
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
