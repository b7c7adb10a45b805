#include "grammar/program_builder.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "grammar/program_messages.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

template <typename T>
void truncate(std::vector<T>& items, std::size_t size) {
  if (items.size() > size) items.erase(items.begin() + static_cast<std::ptrdiff_t>(size), items.end());
}

}  // namespace

ProgramBuilder::ProgramBuilder(const SourceFile& source, std::uint32_t first_name_id)
    : source_(source), text_(source.text()), next_name_id_(first_name_id) {}

std::size_t ProgramBuilder::trim_back(std::size_t offset) const {
  while (offset > 0 && (text_[offset - 1] == ' ' || text_[offset - 1] == '\t')) --offset;
  return offset;
}

SourcePosition ProgramBuilder::position_elsewhere(std::size_t offset) {
  offset = std::min(offset, text_.size());
  if (offset > scanned_) {  // ahead: count the line breaks up to it
    const char* p = text_.data() + scanned_;
    const char* const end = text_.data() + offset;
    while (const void* found = std::memchr(p, '\n', static_cast<std::size_t>(end - p))) {
      p = static_cast<const char*>(found) + 1;
      line_starts_.push_back(static_cast<std::size_t>(p - text_.data()));
    }
    // On to the end of this line: the positions asked for next are mostly on it.
    const void* line_end = std::memchr(end, '\n', text_.size() - offset);
    scanned_ =
        line_end ? static_cast<std::size_t>(static_cast<const char*>(line_end) - text_.data()) : text_.size();
    return {static_cast<int>(line_starts_.size()), static_cast<int>(offset - line_starts_.back()) + 1};
  }
  // Behind the last line (where a block statement began): look its line up.
  const auto after = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line_index = static_cast<std::size_t>(after - line_starts_.begin()) - 1;
  return {static_cast<int>(line_index) + 1, static_cast<int>(offset - line_starts_[line_index]) + 1};
}

SourceRange ProgramBuilder::range(std::size_t begin, std::size_t end) {
  SourceRange r{source_.name(), position(begin), {}};
  r.end = position(end);
  return r;
}

void ProgramBuilder::push_name(std::size_t begin, std::size_t end) {
  // Built in place on the stack: a Name is moved only into the node that keeps it.
  Name& name = names.emplace_back();
  const std::string_view spelling = text_.substr(begin, end - begin);
  name.spelling.append(spelling);  // both empty: append is the short way to fill them
  name.key.append(spelling);
  for (char& c : name.key) c = fold_letter(c);
  name.range = range(begin, end);
  name.id = next_name_id_++;
}

Expression& ProgramBuilder::push_expression(SourceRange range) {
  Expression& e = expressions.emplace_back();
  e.range = range;
  return e;
}

void ProgramBuilder::report(std::size_t begin, std::size_t end, std::string message) {
  diagnostics_.push_back(make_error(range(begin, end), std::move(message)));
}

void ProgramBuilder::report_at(SourceRange range, std::string message) {
  diagnostics_.push_back(make_error(std::move(range), std::move(message)));
}

void ProgramBuilder::report_expected(std::string_view message, std::string_view keyword, std::size_t offset,
                                     std::string_view word) {
  const std::string_view previous = program_messages::previous_token(text_, offset);
  if (!word.empty() && same_name(previous, word)) {
    // `TEACH AS (...)`: the name was left out and the keyword after it was read as the name.
    const auto begin = static_cast<std::size_t>(previous.data() - text_.data());
    report(begin, begin + previous.size(), fmt::format("expected a name before `{}`", word));
    return;
  }
  const program_messages::TokenSpan span = program_messages::token_at(text_, offset);
  if (span.end > span.begin && static_cast<unsigned char>(text_[span.begin]) >= 0x80 &&
      report_not_ascii(span.begin)) {
    return;
  }
  report(span.begin, span.end, program_messages::fill(message, keyword, text_, offset));
  const std::string_view found = text_.substr(span.begin, span.end - span.begin);
  if (found.empty() || !std::isalpha(static_cast<unsigned char>(found.front()))) return;
  if (const std::string_view nearest = program_messages::nearest_expected_keyword(message, found);
      !nearest.empty()) {
    diagnostics_.back().notes.push_back(
        make_note(diagnostics_.back().range, fmt::format("did you mean `{}`?", nearest)));
  }
}

bool ProgramBuilder::report_not_ascii(std::size_t at) {
  // language.md, *Names*: outside strings and comments a program is ASCII. The parser stops at the
  // first other character; say what it is rather than what the rule expected in its place.
  const program_messages::NotAscii found = program_messages::describe_not_ascii(text_, at);
  if (found.message.empty()) return false;
  report(found.begin, found.end, found.message);
  return true;
}

void ProgramBuilder::report_not_a_statement(std::size_t offset) {
  report_expected(program_messages::expected<program_rules::statement>, {}, offset);
  const program_messages::TokenSpan span = program_messages::token_at(text_, offset);
  const std::string_view word = text_.substr(span.begin, span.end - span.begin);
  if (word.empty() || word.size() > 40 || !(std::isalpha(static_cast<unsigned char>(word.front())))) return;
  const program_messages::TokenSpan next = program_messages::token_at(text_, span.end);
  if (next.end == next.begin + 1 && text_[next.begin] == '=') {
    diagnostics_.back().notes.push_back(
        make_note(diagnostics_.back().range, fmt::format("write `LET {} = ...` to assign a variable", word)));
    return;
  }
  const std::string_view nearest = program_messages::nearest_statement_keyword(word);
  if (!nearest.empty()) {
    diagnostics_.back().notes.push_back(
        make_note(diagnostics_.back().range, fmt::format("did you mean `{}`?", nearest)));
  }
}

void ProgramBuilder::add_note(std::size_t diagnostic, std::string message) {
  Diagnostic& d = diagnostics_.at(diagnostic);
  d.notes.push_back(make_note(d.range, std::move(message)));
}

void ProgramBuilder::open_frame(std::size_t begin) {
  frames_.push_back(Frame{begin, expressions.size(), names.size(), conditions.size(), strings.size(),
                          print_items.size(), marks.size(), fault_kinds.size(), handlers.size(),
                          statements.size(), body_marks.size(), done_blocks.size(), 0});
}

void ProgramBuilder::restore_frame() {
  const Frame f = frames_.back();
  frames_.pop_back();
  truncate(expressions, f.expressions);
  truncate(names, f.names);
  truncate(conditions, f.conditions);
  truncate(strings, f.strings);
  truncate(print_items, f.print_items);
  truncate(marks, f.marks);
  truncate(fault_kinds, f.fault_kinds);
  truncate(handlers, f.handlers);
  truncate(statements, f.statements);
  truncate(body_marks, f.body_marks);
  truncate(done_blocks, f.done_blocks);
}

namespace {

Block take_statements(std::vector<Statement>& statements, std::size_t mark) {
  if (mark == 0) return std::exchange(statements, {});  // the whole stack: no statement moves
  Block block;
  block.reserve(statements.size() - mark);
  for (std::size_t i = mark; i < statements.size(); ++i) block.push_back(std::move(statements[i]));
  truncate(statements, mark);
  return block;
}

}  // namespace

void ProgramBuilder::close_body() {
  done_blocks.push_back(take_statements(statements, body_marks.back()));
  body_marks.pop_back();
}

Block ProgramBuilder::take_program() { return take_statements(statements, 0); }

Expression ProgramBuilder::pop_expression() {
  Expression e = std::move(expressions.back());
  expressions.pop_back();
  return e;
}

Name ProgramBuilder::pop_name() {
  Name n = std::move(names.back());
  names.pop_back();
  return n;
}

StringLiteral ProgramBuilder::pop_string() {
  StringLiteral s = std::move(strings.back());
  strings.pop_back();
  return s;
}

std::vector<Diagnostic> ProgramBuilder::take_diagnostics() {
  // Most errors are found in source order; a few (a TASK inside a block) only at the block's end.
  std::stable_sort(diagnostics_.begin(), diagnostics_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.range.begin.line != b.range.begin.line ? a.range.begin.line < b.range.begin.line
                                                    : a.range.begin.column < b.range.begin.column;
  });
  return std::move(diagnostics_);
}

}  // namespace slp
