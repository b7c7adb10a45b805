#include "interpreter/define_dialogue.hpp"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>

namespace slp {

namespace {

// Accepts a whole number from 0 to 255, the reason otherwise.
std::optional<std::string> byte(const std::string& answer) {
  if (answer.find_first_not_of("0123456789") != std::string::npos || answer.size() > 3 ||
      std::stoi(answer) > 255) {
    return "`" + answer + "` is no whole number from 0 to 255";
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("a wrong answer of a person is asked again with the reason", "[define]") {
  std::istringstream in("300\nx\n83\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "terminal", true);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.ask({"the bus address", {}, {}}, byte) == "83");
  CHECK(out.str() ==
        "the bus address: error: `300` is no whole number from 0 to 255\n"
        "the bus address: error: `x` is no whole number from 0 to 255\n"
        "the bus address: ");
}

TEST_CASE("Enter takes the default, which is shown in brackets", "[define]") {
  std::istringstream in("\n  \t\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "answers", false);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.ask({"the number of attributes", "1", {}}, byte) == "1");
  CHECK(dialogue.ask({"the size function", "", "none"}, [](const std::string&) { return std::nullopt; }) ==
        "");
  CHECK(out.str() == "the number of attributes [1]:\nthe size function [none]:\n");
}

TEST_CASE("an empty answer without a default is asked again", "[define]") {
  std::istringstream in("\n7\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "terminal", true);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.ask({"the activation number", {}, {}}, byte) == "7");
  CHECK(out.str().find("error: an answer is needed (there is no default)") != std::string::npos);
}

TEST_CASE("a script's wrong answer is an error naming its line, with the line and a caret", "[define]") {
  std::istringstream in("puma\n300\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "answers.txt", false);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.ask({"the name", {}, {}}, [](const std::string&) { return std::nullopt; }) == "puma");
  CHECK_THROWS_WITH(dialogue.ask({"the bus address", {}, {}}, byte),
                    "answers.txt:2:1: error: `300` is no whole number from 0 to 255\n"
                    "300\n"
                    "^~~");
  CHECK(out.str() == "the name: puma\nthe bus address: 300\n");
}

TEST_CASE("the end of the answers mid-dialogue ends it", "[define]") {
  std::istringstream in("puma\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "answers.txt", false);
  Dialogue dialogue(answers, out);
  dialogue.ask({"the name", {}, {}}, [](const std::string&) { return std::nullopt; });
  CHECK_THROWS_WITH(
      dialogue.ask({"the bus address", {}, {}}, byte),
      "answers.txt:2: error: the answers end before the definition is complete: no answer to \"the "
      "bus address\"; nothing was written");
}

TEST_CASE("an answer longer than the limit is refused and the rest of its line skipped", "[define]") {
  std::istringstream in(std::string(longest_answer + 10, '1') + "\n42\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "terminal", true);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.ask({"the bus address", {}, {}}, byte) == "42");
  CHECK(out.str().find("error: the answer is longer than the limit of 4096 bytes") != std::string::npos);
}

TEST_CASE("a script's non-ASCII and control characters are quoted escaped", "[define]") {
  std::istringstream in("l\xC3\xA4nge\x01\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "answers.txt", false);
  Dialogue dialogue(answers, out);
  CHECK_THROWS_WITH(
      dialogue.ask({"the bus address", {}, {}}, byte),
      "answers.txt:1:1: error: an answer holds no control characters, found `l\xC3\xA4nge\\x01`\n"
      "l\xC3\xA4nge\\x01\n"
      "^~~~~~~~~");
  CHECK(out.str() == "the bus address: l\xC3\xA4nge\\x01\n");
}

TEST_CASE("yes-or-no and choice questions take their words in any case", "[define]") {
  std::istringstream in("maybe\nYES\n\nx\nS\n");
  std::ostringstream out;
  StreamAnswers answers(in, out, "terminal", true);
  Dialogue dialogue(answers, out);
  CHECK(dialogue.confirm({"extension lines?", "n", {}}));
  CHECK_FALSE(dialogue.confirm({"extension lines?", "n", {}}));
  CHECK(dialogue.choose({"the correction", "t", {}}, {"t", "r", "s", "n"}) == "s");
  CHECK(out.str().find("error: answer `y` (yes) or `n` (no), not `maybe`") != std::string::npos);
  CHECK(out.str().find("error: answer `t`, `r`, `s` or `n`, not `x`") != std::string::npos);
}

TEST_CASE("a check of several answers tells a person and fails a script", "[define]") {
  std::istringstream in("1\n");
  std::ostringstream out;
  StreamAnswers person(in, out, "terminal", true);
  Dialogue asked_again(person, out);
  asked_again.reject("the rotation part is not orthonormal");
  CHECK(out.str() == "error: the rotation part is not orthonormal\n");
  StreamAnswers script(in, out, "answers.txt", false);
  Dialogue ended(script, out);
  ended.ask({"row 4", {}, {}}, [](const std::string&) { return std::nullopt; });
  CHECK_THROWS_WITH(ended.reject("the rotation part is not orthonormal"),
                    Catch::StartsWith("answers.txt:1:1: error: the rotation part is not orthonormal"));
}

}  // namespace slp
