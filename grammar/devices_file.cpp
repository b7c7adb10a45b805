#include "grammar/devices_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>
#include <vector>

#include "names/names.hpp"

namespace slp {

namespace {

// A word of a line and where it is in the text.
struct Word {
  std::string_view text;
  std::size_t offset = 0;
};

// The words of the line from `begin` to `end` (its line break not included), up to a `#`.
std::vector<Word> words_of(std::string_view text, std::size_t begin, std::size_t end) {
  std::vector<Word> words;
  std::size_t at = begin;
  while (at < end) {
    while (at < end && (text[at] == ' ' || text[at] == '\t' || text[at] == '\r')) ++at;
    if (at >= end || text[at] == '#') break;
    const std::size_t start = at;
    while (at < end && text[at] != ' ' && text[at] != '\t' && text[at] != '\r' && text[at] != '#') ++at;
    words.push_back({text.substr(start, at - start), start});
  }
  return words;
}

class Parser {
 public:
  explicit Parser(const SourceFile& source) : source_(source) {}

  DefinitionResult<DevicesFileRecord> run() {
    const std::string_view text = source_.text();
    std::size_t begin = 0;
    while (begin < text.size()) {
      std::size_t end = text.find('\n', begin);
      if (end == std::string_view::npos) end = text.size();
      line(words_of(text, begin, end), end);
      begin = end + 1;
    }
    DefinitionResult<DevicesFileRecord> result;
    result.diagnostics = std::move(diagnostics_);
    if (!has_errors(result.diagnostics)) result.record = std::move(record_);
    return result;
  }

 private:
  SourceRange range(const Word& word) const {
    return source_.range(word.offset, word.offset + word.text.size());
  }
  void error(SourceRange where, std::string message) {
    diagnostics_.push_back(make_error(where, std::move(message)));
  }
  // The value after `setting` (words[at]), or an error at the line's end when there is none.
  const Word* value(const std::vector<Word>& words, std::size_t at, std::string_view setting,
                    std::string_view takes, std::size_t line_end) {
    if (at < words.size()) return &words[at];
    error(source_.range(line_end, line_end), fmt::format("{} needs {}", setting, takes));
    return nullptr;
  }
  // Words after a complete setting are an error.
  bool ends(const std::vector<Word>& words, std::size_t at, std::string_view setting) {
    if (at >= words.size()) return true;
    error(range(words[at]), fmt::format("`{}` after {}: one setting a line", words[at].text, setting));
    return false;
  }
  // A setting given twice: the second is the error, the first a note.
  template <class T>
  bool first_time(std::optional<T>& field, std::optional<SourceRange>& first, const Word& keyword,
                  std::string_view setting) {
    if (!field) {
      first = range(keyword);
      return true;
    }
    Diagnostic d = make_error(range(keyword), fmt::format("{} is set twice", setting));
    d.notes.push_back(make_note(*first, "first set here"));
    diagnostics_.push_back(std::move(d));
    return false;
  }

  // The second word of a two-word keyword (TIME LIMIT, SPEED FLOOR, MAXIMUM AGE), or an error:
  // `needs` at the line's end when there is none, else at the word that is not it.
  bool second_word(const std::vector<Word>& words, std::string_view first, std::string_view second,
                   std::string_view needs, std::size_t line_end) {
    if (words.size() >= 2 && same_name(words[1].text, second)) return true;
    if (words.size() < 2) {
      error(source_.range(line_end, line_end), std::string(needs));
    } else {
      error(range(words[1]), fmt::format("{} {}, not {} `{}`", first, second, first, words[1].text));
    }
    return false;
  }

  void line(const std::vector<Word>& words, std::size_t line_end) {
    if (words.empty()) return;
    const Word& keyword = words[0];
    if (same_name(keyword.text, "DOMAIN")) return domain(words, line_end);
    if (same_name(keyword.text, "PARTITION")) return partition(words, line_end);
    if (same_name(keyword.text, "NETWORK")) return network(words, line_end);
    if (same_name(keyword.text, "TIME")) return time_limit(words, line_end);
    if (same_name(keyword.text, "SPEED")) return speed_floor(words, line_end);
    if (same_name(keyword.text, "MAXIMUM")) return maximum_age(words, line_end);
    static constexpr std::string_view settings[] = {"DOMAIN", "PARTITION", "NETWORK",
                                                    "TIME",   "SPEED",     "MAXIMUM"};
    const std::string_view known = nearest_keyword(keyword.text, settings);
    const std::string hint =
        known.empty()
            ? std::string()
            : fmt::format(" (did you mean `{}`?)", known == "TIME"      ? std::string_view("TIME LIMIT")
                                                   : known == "SPEED"   ? std::string_view("SPEED FLOOR")
                                                   : known == "MAXIMUM" ? std::string_view("MAXIMUM AGE")
                                                                        : known);
    error(range(keyword), fmt::format("unknown setting `{}`{}; a devices file sets DOMAIN, PARTITION, "
                                      "NETWORK, TIME LIMIT, SPEED FLOOR and MAXIMUM AGE",
                                      keyword.text, hint));
  }

  // A number above 0 and at most `high` at words[at], or an error there (nullopt).
  std::optional<double> positive(const Word& v, std::string_view setting, double high,
                                 std::string_view unit) {
    double value = 0.0;
    const char* end = v.text.data() + v.text.size();
    const auto [stop, failed] = std::from_chars(v.text.data(), end, value);
    if (failed != std::errc() || stop != end || !(value > 0.0 && value <= high)) {
      error(range(v),
            fmt::format("{} takes {} above 0 and at most {}, not `{}`", setting, unit, high, v.text));
      return std::nullopt;
    }
    return value;
  }
  // The keyword words[0..last] as one range, for "set twice".
  static Word keyword_through(const std::vector<Word>& words, std::size_t last) {
    Word keyword = words[0];
    keyword.text = std::string_view(
        words[0].text.data(),
        static_cast<std::size_t>(words[last].text.data() + words[last].text.size() - words[0].text.data()));
    return keyword;
  }

  // SPEED FLOOR v [MM PER SECOND]
  void speed_floor(const std::vector<Word>& words, std::size_t line_end) {
    if (!second_word(words, "SPEED", "FLOOR", "SPEED needs FLOOR and mm per second: SPEED FLOOR 25",
                     line_end))
      return;
    const Word* v = value(words, 2, "SPEED FLOOR", "mm per second", line_end);
    if (!v) return;
    const std::optional<double> floor = positive(*v, "SPEED FLOOR", max_speed_floor, "mm per second");
    if (!floor) return;
    std::size_t next = 3;
    if (next + 2 < words.size() && same_name(words[next].text, "MM") &&
        same_name(words[next + 1].text, "PER") && same_name(words[next + 2].text, "SECOND")) {
      next += 3;
    } else if (next < words.size() && same_name(words[next].text, "MM/S")) {
      ++next;
    }
    if (!ends(words, next, "SPEED FLOOR")) return;
    if (first_time(record_.speed_floor, speed_floor_at_, keyword_through(words, 1), "SPEED FLOOR"))
      record_.speed_floor = *floor;
  }

  // MAXIMUM AGE [OF sensor] s [SECONDS]
  void maximum_age(const std::vector<Word>& words, std::size_t line_end) {
    if (!second_word(words, "MAXIMUM", "AGE",
                     "MAXIMUM needs AGE and seconds: MAXIMUM AGE 0.1, or MAXIMUM AGE OF force 0.02",
                     line_end))
      return;
    std::size_t at = 2;
    const Word* sensor = nullptr;
    if (at < words.size() && same_name(words[at].text, "OF")) {
      sensor = value(words, at + 1, "MAXIMUM AGE OF", "a sensor's name and seconds", line_end);
      if (!sensor) return;
      at += 2;
    }
    const std::string setting =
        sensor ? fmt::format("MAXIMUM AGE OF {}", sensor->text) : std::string("MAXIMUM AGE");
    const Word* v = value(words, at, setting, "seconds", line_end);
    if (!v) return;
    const std::optional<double> seconds = positive(*v, setting, max_time_limit_s, "seconds");
    if (!seconds) return;
    std::size_t next = at + 1;
    if (next < words.size() &&
        (same_name(words[next].text, "SECONDS") || same_name(words[next].text, "SECOND")))
      ++next;
    if (!ends(words, next, setting)) return;
    if (!sensor) {
      if (first_time(record_.max_age_s, max_age_at_, keyword_through(words, 1), "MAXIMUM AGE"))
        record_.max_age_s = *seconds;
      return;
    }
    for (const DevicesFileRecord::SensorAge& earlier : record_.sensor_max_ages) {
      if (earlier.sensor == sensor->text) {
        Diagnostic d =
            make_error(range(*sensor), fmt::format("the maximum age of `{}` is set twice", sensor->text));
        d.notes.push_back(make_note(earlier.where, "first set here"));
        diagnostics_.push_back(std::move(d));
        return;
      }
    }
    record_.sensor_max_ages.push_back({std::string(sensor->text), *seconds, range(*sensor)});
  }

  void domain(const std::vector<Word>& words, std::size_t line_end) {
    const Word* v = value(words, 1, "DOMAIN", "a whole number from 0 to 232", line_end);
    if (!v) return;
    std::uint32_t n = 0;
    const char* end = v->text.data() + v->text.size();
    const auto [stop, failed] = std::from_chars(v->text.data(), end, n);
    if (failed != std::errc() || stop != end || n > max_domain) {
      error(range(*v),
            fmt::format("DOMAIN takes a whole number from 0 to {}, not `{}`", max_domain, v->text));
      return;
    }
    if (!ends(words, 2, "DOMAIN")) return;
    if (first_time(record_.domain, domain_at_, words[0], "DOMAIN")) record_.domain = n;
  }

  void partition(const std::vector<Word>& words, std::size_t line_end) {
    const Word* v = value(words, 1, "PARTITION", "a name", line_end);
    if (!v) return;
    if (!valid_partition_name(v->text)) {
      error(range(*v), fmt::format("PARTITION takes a name of at most {} letters, digits, `_`, `-` and `.`, "
                                   "not `{}`",
                                   max_partition_length, v->text));
      return;
    }
    if (!ends(words, 2, "PARTITION")) return;
    if (first_time(record_.partition, partition_at_, words[0], "PARTITION"))
      record_.partition = std::string(v->text);
  }

  void network(const std::vector<Word>& words, std::size_t line_end) {
    const Word* v = value(words, 1, "NETWORK", "LOOPBACK or CONFIGURED", line_end);
    if (!v) return;
    bool loopback = true;
    if (same_name(v->text, "LOOPBACK")) {
      loopback = true;
    } else if (same_name(v->text, "CONFIGURED")) {
      loopback = false;
    } else {
      error(range(*v), fmt::format("NETWORK takes LOOPBACK (127.0.0.1 only) or CONFIGURED (Cyclone DDS's own "
                                   "configuration), not `{}`",
                                   v->text));
      return;
    }
    if (!ends(words, 2, "NETWORK")) return;
    if (first_time(record_.loopback, network_at_, words[0], "NETWORK")) record_.loopback = loopback;
  }

  void time_limit(const std::vector<Word>& words, std::size_t line_end) {
    if (!second_word(words, "TIME", "LIMIT",
                     "TIME needs LIMIT and a command class (or START): TIME LIMIT READING 2", line_end))
      return;
    const Word* kind =
        value(words, 2, "TIME LIMIT", "a command class: READING, COMMAND or MOTION (or START)", line_end);
    if (!kind) return;
    std::optional<double>* field = nullptr;
    std::optional<SourceRange>* first = nullptr;
    std::string setting;
    if (same_name(kind->text, "READING")) {
      field = &record_.reading_s, first = &reading_at_, setting = "TIME LIMIT READING";
    } else if (same_name(kind->text, "COMMAND")) {
      field = &record_.command_s, first = &command_at_, setting = "TIME LIMIT COMMAND";
    } else if (same_name(kind->text, "MOTION")) {
      field = &record_.motion_s, first = &motion_at_, setting = "TIME LIMIT MOTION";
    } else if (same_name(kind->text, "START")) {
      field = &record_.start_s, first = &start_at_, setting = "TIME LIMIT START";
    } else {
      error(range(*kind),
            fmt::format("TIME LIMIT is for READING, COMMAND, MOTION or START, not `{}`", kind->text));
      return;
    }
    const Word* v = value(words, 3, setting, "seconds", line_end);
    if (!v) return;
    double seconds = 0.0;
    const char* end = v->text.data() + v->text.size();
    const auto [stop, failed] = std::from_chars(v->text.data(), end, seconds);
    if (failed != std::errc() || stop != end || !(seconds > 0.0 && seconds <= max_time_limit_s)) {
      error(range(*v), fmt::format("{} takes seconds above 0 and at most {}, not `{}`", setting,
                                   max_time_limit_s, v->text));
      return;
    }
    std::size_t next = 4;
    if (next < words.size() &&
        (same_name(words[next].text, "SECONDS") || same_name(words[next].text, "SECOND")))
      ++next;
    if (!ends(words, next, setting)) return;
    Word keyword = words[0];
    keyword.text = std::string_view(
        words[0].text.data(),
        static_cast<std::size_t>(kind->text.data() + kind->text.size() - words[0].text.data()));
    if (first_time(*field, *first, keyword, setting)) *field = seconds;
  }

  const SourceFile& source_;
  DevicesFileRecord record_;
  std::vector<Diagnostic> diagnostics_;
  std::optional<SourceRange> domain_at_, partition_at_, network_at_, reading_at_, command_at_, motion_at_,
      start_at_, speed_floor_at_, max_age_at_;
};

}  // namespace

DefinitionResult<DevicesFileRecord> parse_devices_file(const SourceFile& source) {
  return Parser(source).run();
}

}  // namespace slp
