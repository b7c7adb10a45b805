#include "grammar/source.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <limits>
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

std::string_view without_byte_order_mark(std::string_view text) {
  constexpr std::string_view byte_order_mark = "\xEF\xBB\xBF";
  if (text.starts_with(byte_order_mark)) text.remove_prefix(byte_order_mark.size());
  return text;
}

}  // namespace

FileName::FileName(std::string_view name) : name_(intern(name)) {}

FileName::FileName(const std::shared_ptr<const std::string>& name) : name_(name ? intern(*name) : nullptr) {}

Utf8Character utf8_character_at(std::string_view text, std::size_t at) {
  // The well-formed sequences of the Unicode Standard, table 3-7.
  if (at >= text.size()) return {};
  const auto byte = [&](std::size_t i) -> unsigned {
    return at + i < text.size() ? static_cast<unsigned char>(text[at + i]) : 0u;
  };
  const unsigned first = byte(0);
  if (first < 0x80) return {first, 1};
  const auto continuation = [&](std::size_t i, unsigned low = 0x80, unsigned high = 0xBF) {
    return byte(i) >= low && byte(i) <= high;
  };
  if (first >= 0xC2 && first <= 0xDF && continuation(1)) {
    return {static_cast<char32_t>(((first & 0x1F) << 6) | (byte(1) & 0x3F)), 2};
  }
  if (first >= 0xE0 && first <= 0xEF) {
    const unsigned low = first == 0xE0 ? 0xA0 : 0x80, high = first == 0xED ? 0x9F : 0xBF;
    if (continuation(1, low, high) && continuation(2)) {
      return {static_cast<char32_t>(((first & 0x0F) << 12) | ((byte(1) & 0x3F) << 6) | (byte(2) & 0x3F)), 3};
    }
  }
  if (first >= 0xF0 && first <= 0xF4) {
    const unsigned low = first == 0xF0 ? 0x90 : 0x80, high = first == 0xF4 ? 0x8F : 0xBF;
    if (continuation(1, low, high) && continuation(2) && continuation(3)) {
      return {static_cast<char32_t>(((first & 0x07) << 18) | ((byte(1) & 0x3F) << 12) |
                                    ((byte(2) & 0x3F) << 6) | (byte(3) & 0x3F)),
              4};
    }
  }
  return {};
}

SourceFile::SourceFile(std::string name, std::string text)
    : name_(name), owned_text_(std::move(text)), text_(without_byte_order_mark(owned_text_)) {}

SourceFile::SourceFile(std::string name, std::string_view text, std::shared_ptr<const void> keeper)
    : name_(name), keeper_(std::move(keeper)), text_(without_byte_order_mark(text)) {}

int SourceFile::index_lines(int lines, std::size_t offset) const {
  const std::lock_guard<std::mutex> lock(index_mutex_);
  const char* const begin = text_.data();
  offset = std::min(offset, text_.size());
  while (indexed_ < text_.size() && (static_cast<int>(line_starts_.size()) < lines || indexed_ < offset)) {
    const void* found = std::memchr(begin + indexed_, '\n', text_.size() - indexed_);
    indexed_ = found ? static_cast<std::size_t>(static_cast<const char*>(found) - begin) + 1 : text_.size();
    if (found) line_starts_.push_back(indexed_);
  }
  return static_cast<int>(line_starts_.size());
}

int SourceFile::line_count() const { return index_lines(std::numeric_limits<int>::max()); }

std::string_view SourceFile::line(int line) const {
  if (!has_line(line)) return {};
  const std::lock_guard<std::mutex> lock(index_mutex_);
  const auto known = static_cast<int>(line_starts_.size());
  const std::size_t begin = line_starts_[static_cast<std::size_t>(line - 1)];
  std::size_t end = line < known ? line_starts_[static_cast<std::size_t>(line)] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return text_.substr(begin, end - begin);
}

SourcePosition SourceFile::position(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  index_lines(0, offset);
  const std::lock_guard<std::mutex> lock(index_mutex_);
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
