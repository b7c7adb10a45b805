#pragma once
// A small JSON writer for the machine-readable outputs (check --format json, run --summary json).

#include <string>
#include <string_view>
#include <vector>

namespace slp {

// `s` as a JSON string literal, quotes included; always valid UTF-8: a byte of `s` that is no part
// of a well-formed UTF-8 sequence becomes the four characters `\xHH`.
std::string json_string(std::string_view s);

// A number as JSON: the shortest form that reads back exactly; `null` for NaN and infinities.
std::string json_number(double value);

// The same appended to `out`, for writers that build a line in one buffer (the events).
void append_json_string(std::string& out, std::string_view s);
void append_json_number(std::string& out, double value);
void append_json_integer(std::string& out, long long value);

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double number);
  JsonWriter& value(int number);
  JsonWriter& value(bool b);
  JsonWriter& null();

  const std::string& text() const { return text_; }

 private:
  void separate();

  std::string text_;
  std::vector<bool> first_in_level_;
  bool after_key_ = false;
};

}  // namespace slp
