#pragma once
// The question-and-answer engine of `slp define` (docs/commands.md, `slp define`): a question with
// its default, an answer checked as it is given, a wrong one asked again with the reason (a person
// at a terminal) or an error naming its line (answers from a file or a pipe). It knows nothing of
// definition files; define_command.hpp asks the questions.

#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace slp {

// The longest answer taken: a line of a definition is far shorter, and a longer one (a file fed by
// mistake, /dev/zero) is refused rather than kept.
inline constexpr std::size_t longest_answer = 4096;  // bytes

struct Question {
  std::string text;                           // "the bus address of actuator `puma` (0-255)"
  std::optional<std::string> default_answer;  // what Enter answers; none: an answer is needed
  std::string default_label;                  // shown for the default instead of it ("none"); empty: it
};

// Where the answers come from.
class AnswerSource {
 public:
  virtual ~AnswerSource() = default;
  // The next answer, after showing `prompt` where a person reads it; none at the end of the input.
  virtual std::optional<std::string> read(const std::string& prompt) = 0;
  // A person: a wrong answer is asked again. A script: a wrong answer ends the dialogue.
  virtual bool interactive() const = 0;
  // A script's error at its last answer, as `file:line:col: error: reason` with the line and a
  // caret; a person's as `error: reason`.
  virtual std::string describe_error(const std::string& reason) const = 0;
  // Said when the input ends before the dialogue does.
  virtual std::string describe_end(const std::string& question) const = 0;
  // When the answers are the whole input (a script given to `slp define`): the error to show when
  // an answer follows the last one asked for (blank lines are none), read before anything is
  // written; none otherwise, and for a person or a session's lines (the REPL's `:define`).
  virtual std::optional<std::string> left_over() { return std::nullopt; }
};

// Answers read line by line from a stream: a file or a pipe (a script: `interactive` false, the
// prompts echoed with each answer so that the output reads as a transcript), or a person's
// terminal without line editing, and the scripted person of the tests (`interactive` true).
class StreamAnswers final : public AnswerSource {
 public:
  // `whole_input`: the stream holds the answers and nothing else (left_over looks for more).
  StreamAnswers(std::istream& in, std::ostream& out, std::string name, bool interactive,
                bool whole_input = false);
  std::optional<std::string> read(const std::string& prompt) override;
  bool interactive() const override { return interactive_; }
  std::string describe_error(const std::string& reason) const override;
  std::string describe_end(const std::string& question) const override;
  std::optional<std::string> left_over() override;
  int line() const { return line_; }  // of the last answer, 1-based

 private:
  std::istream& in_;
  std::ostream& out_;
  std::string name_;
  bool interactive_;
  bool whole_input_;
  std::string text_;  // the answers read so far, for the quoted line of an error
  std::string last_;
  int line_ = 0;
};

// A person's answers from a function: libedit's line reader on a terminal (the REPL's, or the
// one define_command makes).
class FunctionAnswers final : public AnswerSource {
 public:
  using Reader = std::function<std::optional<std::string>(const std::string& prompt)>;
  explicit FunctionAnswers(Reader reader) : reader_(std::move(reader)) {}
  std::optional<std::string> read(const std::string& prompt) override { return reader_(prompt); }
  bool interactive() const override { return true; }
  std::string describe_error(const std::string& reason) const override;
  std::string describe_end(const std::string& question) const override;

 private:
  Reader reader_;
};

// The dialogue ended without a complete definition: the input ended (a script cut short, Ctrl-D)
// or a script's answer was wrong. The message says which, rendered; nothing has been written.
class DialogueEnded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Checks an answer (without its surrounding blanks): none when it is accepted, else the reason.
using AnswerCheck = std::function<std::optional<std::string>(const std::string& answer)>;

class Dialogue {
 public:
  Dialogue(AnswerSource& answers, std::ostream& out) : answers_(answers), out_(out) {}

  // Asks until `check` accepts an answer and returns it, blanks trimmed; an empty answer is the
  // default when there is one. A person is asked again with the reason; a script's wrong answer,
  // and the end of the input, throw DialogueEnded.
  std::string ask(const Question& question, const AnswerCheck& check);
  // A yes-or-no question: `y`, `yes`, `n`, `no` in any case.
  bool confirm(const Question& question);
  // One of `choices` (single words, compared ignoring case); returns the one given, as listed.
  std::string choose(const Question& question, const std::vector<std::string>& choices);
  // A check of several answers together (the rows of a matrix) failed: a person is told the reason
  // and `again` (what the caller asks again); a script's last answer is the error, and the
  // dialogue ends there.
  void reject(const std::string& reason, std::string_view again = {});
  // The definition is complete and about to be written: a script's answer left over after it
  // ends the dialogue (AnswerSource::left_over), so that nothing is written from answers that were
  // meant for other questions.
  void finish();
  // Says something to whoever answers (a heading, what was written).
  void say(const std::string& text) { out_ << text << '\n'; }

 private:
  AnswerSource& answers_;
  std::ostream& out_;
};

// `answer` without leading and trailing blanks (spaces, tabs, a carriage return).
std::string_view trim_answer(std::string_view answer);

}  // namespace slp
