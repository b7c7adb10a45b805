#include "interpreter/define_dialogue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/file_io.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

std::string prompt_for(const Question& question) {
  if (!question.default_answer) return fmt::format("{}: ", question.text);
  const std::string& shown =
      question.default_label.empty() ? *question.default_answer : question.default_label;
  return fmt::format("{} [{}]: ", question.text, shown);
}

}  // namespace

std::string_view trim_answer(std::string_view answer) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!answer.empty() && blank(answer.front())) answer.remove_prefix(1);
  while (!answer.empty() && blank(answer.back())) answer.remove_suffix(1);
  return answer;
}

StreamAnswers::StreamAnswers(std::istream& in, std::ostream& out, std::string name, bool interactive,
                             bool whole_input)
    : in_(in), out_(out), name_(std::move(name)), interactive_(interactive), whole_input_(whole_input) {}

std::optional<std::string> StreamAnswers::left_over() {
  if (!whole_input_ || interactive_) return std::nullopt;
  // Blank lines answer nothing; a script of endless ones (`yes ''`) is not read to its end.
  constexpr int most_blank_lines = 10'000;
  std::string line;
  for (int blank = 0; blank < most_blank_lines && read_line(in_, line, longest_answer); ++blank) {
    ++line_;
    last_ = line.substr(0, std::min(line.size(), longest_answer));
    text_ += last_;
    text_ += '\n';
    const std::string_view answer = trim_answer(last_);
    if (answer.empty()) continue;
    return describe_error(fmt::format(
        "the definition was complete before this answer (`{}`): an answer is left over; nothing was written",
        printable(answer)));
  }
  return std::nullopt;
}

std::optional<std::string> StreamAnswers::read(const std::string& prompt) {
  // A person sees the prompt before answering; a script's transcript shows each question with its
  // answer after it on one line, and no blank at the end of a line an Enter answered.
  std::string_view shown = prompt;
  if (interactive_) {
    out_ << prompt << std::flush;
  } else {
    while (!shown.empty() && shown.back() == ' ') shown.remove_suffix(1);
  }
  std::string line;
  if (!read_line(in_, line, longest_answer)) {
    if (!interactive_) out_ << shown << '\n';
    return std::nullopt;
  }
  ++line_;
  if (line.size() > longest_answer && interactive_) {
    // The rest of a person's line is no answer of its own (a script's ends the dialogue: its rest is
    // never read, which could be endless, /dev/zero).
    in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    in_.clear(in_.rdstate() & ~std::ios::failbit);
  }
  // The quoted line of an error is the answer as read, cut at the limit.
  last_ = line.substr(0, std::min(line.size(), longest_answer));
  text_ += last_;
  text_ += '\n';
  if (!interactive_) {
    const std::string_view answer = trim_answer(last_);
    out_ << shown << (answer.empty() ? "" : " ") << printable(answer) << '\n';
  }
  return line;
}

std::string StreamAnswers::describe_error(const std::string& reason) const {
  if (interactive_) return fmt::format("error: {}", message_text(reason));
  // An empty answer (a default taken) has nothing to point at: the line number says where.
  if (trim_answer(last_).empty()) return fmt::format("{}:{}: error: {}", name_, line_, message_text(reason));
  SourceMap sources;
  const SourceFile& file = sources.add(name_, text_);
  const int columns = static_cast<int>(last_.size());
  Diagnostic d = make_error(file.range(0, 0), reason);
  d.range.begin = {line_, 1};
  d.range.end = {line_, std::max(columns, 1) + 1};
  std::string text = render(d, sources);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::string StreamAnswers::describe_end(const std::string& question) const {
  return fmt::format(
      "{}:{}: error: the answers end before the definition is complete: no answer to \"{}\"; "
      "nothing was written",
      name_, line_ + 1, question);
}

std::string FunctionAnswers::describe_error(const std::string& reason) const {
  return fmt::format("error: {}", message_text(reason));
}

std::string FunctionAnswers::describe_end(const std::string&) const {
  return "the dialogue ended before the definition was complete; nothing was written";
}

std::string Dialogue::ask(const Question& question, const AnswerCheck& check) {
  for (;;) {
    const std::optional<std::string> line = answers_.read(prompt_for(question));
    if (!line) throw DialogueEnded(answers_.describe_end(question.text));
    std::optional<std::string> reason;
    std::string answer(trim_answer(*line));
    const bool control = std::any_of(answer.begin(), answer.end(), [](char c) {
      return (static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f;
    });
    if (line->size() > longest_answer) {
      reason = fmt::format("the answer is longer than the limit of {} bytes", longest_answer);
    } else if (control) {
      reason = fmt::format("an answer holds no control characters, found `{}`", answer);
    } else {
      if (answer.empty() && question.default_answer) answer = *question.default_answer;
      if (answer.empty() && !question.default_answer) {
        reason = "an answer is needed (there is no default)";
      } else {
        reason = check(answer);
      }
    }
    if (!reason) return answer;
    if (!answers_.interactive()) throw DialogueEnded(answers_.describe_error(*reason));
    out_ << answers_.describe_error(*reason) << '\n';
  }
}

bool Dialogue::confirm(const Question& question) {
  const std::string answer = fold_case(ask(question, [](const std::string& a) -> std::optional<std::string> {
    const std::string word = fold_case(a);
    if (word == "y" || word == "yes" || word == "n" || word == "no") return std::nullopt;
    return fmt::format("answer `y` (yes) or `n` (no), not `{}`", a);
  }));
  return answer == "y" || answer == "yes";
}

std::string Dialogue::choose(const Question& question, const std::vector<std::string>& choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += fmt::format("{}`{}`", i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ", choices[i]);
  }
  const std::string answer = ask(question, [&](const std::string& a) -> std::optional<std::string> {
    const std::string word = fold_case(a);
    for (const std::string& choice : choices) {
      if (fold_case(choice) == word) return std::nullopt;
    }
    return fmt::format("answer {}, not `{}`", list, a);
  });
  for (const std::string& choice : choices) {
    if (fold_case(choice) == fold_case(answer)) return choice;
  }
  return answer;
}

void Dialogue::reject(const std::string& reason, std::string_view again) {
  if (!answers_.interactive()) throw DialogueEnded(answers_.describe_error(reason));
  out_ << answers_.describe_error(again.empty() ? reason : fmt::format("{}; {}", reason, again)) << '\n';
}

void Dialogue::finish() {
  if (auto error = answers_.left_over()) throw DialogueEnded(*error);
}

}  // namespace slp
