#pragma once
// A small strict JSON reader for tests: the machine-readable outputs are validated by parsing
// them, not by comparing text. Throws std::runtime_error at the first character that is not JSON.

#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace slp::test {

struct JsonValue;
using JsonArray = std::vector<JsonValue>;
using JsonObject = std::map<std::string, JsonValue>;

struct JsonValue {
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<JsonArray>,
               std::shared_ptr<JsonObject>>
      value;

  bool is_null() const { return std::holds_alternative<std::nullptr_t>(value); }
  double number() const { return std::get<double>(value); }
  const std::string& string() const { return std::get<std::string>(value); }
  const JsonArray& array() const { return *std::get<std::shared_ptr<JsonArray>>(value); }
  const JsonObject& object() const { return *std::get<std::shared_ptr<JsonObject>>(value); }
  const JsonValue& operator[](const std::string& key) const {
    const auto& o = object();
    const auto found = o.find(key);
    if (found == o.end()) throw std::runtime_error("no member `" + key + "`");
    return found->second;
  }
  const JsonValue& operator[](std::size_t i) const { return array().at(i); }
};

class JsonReader {
 public:
  explicit JsonReader(std::string_view text) : text_(text) {}

  JsonValue document() {
    JsonValue v = value();
    blank();
    if (at_ != text_.size()) fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(at_));
  }
  void blank() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  bool take(char c) {
    blank();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected `") + c + "`");
  }
  bool word(std::string_view w) {
    if (text_.substr(at_, w.size()) != w) return false;
    at_ += w.size();
    return true;
  }

  std::string string_literal() {
    expect('"');
    std::string s;
    while (at_ < text_.size() && text_[at_] != '"') {
      char c = text_[at_++];
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c == '\\') {
        if (at_ >= text_.size()) fail("unfinished escape");
        const char e = text_[at_++];
        switch (e) {
          case 'n':
            c = '\n';
            break;
          case 't':
            c = '\t';
            break;
          case 'r':
            c = '\r';
            break;
          case '"':
          case '\\':
          case '/':
            c = e;
            break;
          case 'u':
            if (at_ + 4 > text_.size()) fail("short \\u escape");
            c = static_cast<char>(std::stoi(std::string(text_.substr(at_, 4)), nullptr, 16));
            at_ += 4;
            break;
          default:
            fail("unknown escape");
        }
      }
      s += c;
    }
    expect('"');
    return s;
  }

  JsonValue value() {
    blank();
    if (at_ >= text_.size()) fail("expected a value");
    const char c = text_[at_];
    if (c == '{') {
      ++at_;
      auto object = std::make_shared<JsonObject>();
      if (!take('}')) {
        do {
          blank();
          std::string key = string_literal();
          expect(':');
          (*object)[key] = value();
        } while (take(','));
        expect('}');
      }
      return {object};
    }
    if (c == '[') {
      ++at_;
      auto array = std::make_shared<JsonArray>();
      if (!take(']')) {
        do array->push_back(value());
        while (take(','));
        expect(']');
      }
      return {array};
    }
    if (c == '"') return {string_literal()};
    if (word("null")) return {nullptr};
    if (word("true")) return {true};
    if (word("false")) return {false};
    std::size_t used = 0;
    const std::string rest(text_.substr(at_, 64));
    double number = 0;
    try {
      number = std::stod(rest, &used);
    } catch (const std::exception&) {
      fail("expected a value");
    }
    at_ += used;
    return {number};
  }

  std::string_view text_;
  std::size_t at_ = 0;
};

inline JsonValue parse_json(std::string_view text) { return JsonReader(text).document(); }

}  // namespace slp::test
