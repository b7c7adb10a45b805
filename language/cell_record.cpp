#include "language/cell_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>
#include <span>

#include "language/diagnostic_output.hpp"
#include "runtime/file_system.hpp"

namespace slp {

namespace {

// ---------------------------------------------------------------------------------------------
// Which numbers an exchange carries (docs/commands.md, *Record and replay*)

constexpr std::size_t reading_reply_numbers = 2 + max_sensor_attributes;  // terminator, count, values
constexpr std::size_t command_reply_numbers = 8;                          // code, level, pose

// How many numbers a command's request carries: the value of 1 and 2, the pose of 3, 9 and 10, the
// correction of 5 and 6, the channel (and level) of 14 and 15.
std::size_t command_request_numbers(int command) {
  switch (static_cast<ActuatorCommand>(command)) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      return 1;
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      return 6;
    case ActuatorCommand::set_output:
      return 2;
    case ActuatorCommand::read_level:
      return 1;
    default:
      return 0;
  }
}

// Whether a command's request names a state (3, 4, 6, 8, 9, 10).
bool command_names_state(int command) {
  switch (static_cast<ActuatorCommand>(command)) {
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::define_state:
    case ActuatorCommand::shift_state:
    case ActuatorCommand::report_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return true;
    default:
      return false;
  }
}

// The request's numbers in record order.
std::size_t command_numbers(const ActuatorRequest& r, std::array<double, 6>& out) {
  const auto command = static_cast<int>(r.command);
  switch (r.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      out[0] = r.value;
      break;
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      for (int i = 0; i < 6; ++i) out[i] = r.pose.vector()[i];
      break;
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      for (int i = 0; i < 6; ++i) out[i] = r.correction.vector()[i];
      break;
    case ActuatorCommand::set_output:
      out[0] = r.channel;
      out[1] = r.value;
      break;
    case ActuatorCommand::read_level:
      out[0] = r.channel;
      break;
    default:
      break;
  }
  return command_request_numbers(command);
}

// Trailing numbers that are exactly +0 are not written; a reader pads with +0.
std::size_t trimmed(std::span<const double> numbers) {
  std::size_t n = numbers.size();
  while (n > 0 && std::bit_cast<std::uint64_t>(numbers[n - 1]) == 0) --n;
  return n;
}

bool same_number(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

void append_number(std::string& line, double value) {
  line += ' ';
  if (std::isnan(value)) {
    line += "nan";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
}

void append_numbers(std::string& line, std::span<const double> numbers) {
  const std::size_t n = trimmed(numbers);
  for (std::size_t i = 0; i < n; ++i) append_number(line, numbers[i]);
}

void append_int(std::string& line, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line += ' ';
  line.append(buffer, result.ptr);
}

// `"name"`: a quote or a backslash, a control byte or DEL as `\xHH`; other bytes as they are.
void append_name(std::string& line, std::string_view name) {
  line += " \"";
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\' || byte < 0x20 || byte == 0x7f) {
      line += fmt::format("\\x{:02x}", byte);
    } else {
      line += c;
    }
  }
  line += '"';
}

void format_reading(std::string& line, const SensorRequest& request, const SensorReply& reply) {
  line.clear();
  line.push_back('r');
  append_int(line, request.address);
  append_int(line, request.activation);
  line.push_back(' ');
  line.push_back(':');
  std::array<double, reading_reply_numbers> numbers{};
  numbers[0] = reply.terminator;
  numbers[1] = static_cast<double>(reply.count);
  std::copy(reply.values.begin(), reply.values.end(), numbers.begin() + 2);
  append_numbers(line, numbers);
}

void format_command(std::string& line, const ActuatorRequest& request, const ActuatorReply& reply) {
  line.clear();
  line.push_back('c');
  append_int(line, request.address);
  append_int(line, static_cast<int>(request.command));
  if (command_names_state(static_cast<int>(request.command))) append_name(line, request.state);
  std::array<double, 6> numbers{};
  const std::size_t n = command_numbers(request, numbers);
  append_numbers(line, std::span<const double>(numbers.data(), n));
  line.push_back(' ');
  line.push_back(':');
  const std::array<double, command_reply_numbers> answer{
      static_cast<double>(reply.code), static_cast<double>(reply.level),
      reply.pose.vector()[0],          reply.pose.vector()[1],
      reply.pose.vector()[2],          reply.pose.vector()[3],
      reply.pose.vector()[4],          reply.pose.vector()[5]};
  append_numbers(line, answer);
}

void format_call(std::string& line, const SimulationCall& call, const SimulationAnswer& answer) {
  line.clear();
  line.push_back('s');
  append_int(line, static_cast<int>(call.operation));
  std::size_t names = call.names.size();
  while (names > 0 && call.names[names - 1].empty()) --names;
  for (std::size_t i = 0; i < names; ++i) append_name(line, call.names[i]);
  append_numbers(line, call.values);
  line.push_back(' ');
  line.push_back(':');
  append_numbers(line, answer.values);
}

void format_header(std::string& text, const CellRecordHeader& h) {
  text += fmt::format("slp-record {}\n", cell_record_version);
  text +=
      "# Every request a run sent its cell and the cell's reply, in order (docs/commands.md, *Record "
      "and replay*).\n";
  std::string line = "slp";
  append_name(line, h.slp_version);
  text += line + '\n';
  line = "program";
  append_name(line, h.program);
  text += line + '\n';
  text += fmt::format("seed {}\ncycles {}\nweighting {}\ncell {}\n", h.seed, h.cycles, h.weighting, h.cell);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The record as a value

void CellRecord::add(const SensorRequest& request, const SensorReply& reply, int line) {
  RecordedExchange e;
  e.kind = ExchangeKind::reading;
  e.address = request.address;
  e.code = request.activation;
  e.line = line;
  e.first_number = static_cast<std::uint32_t>(numbers_.size());
  numbers_.push_back(reply.terminator);
  numbers_.push_back(static_cast<double>(reply.count));
  numbers_.insert(numbers_.end(), reply.values.begin(), reply.values.end());
  e.reply_numbers = reading_reply_numbers;
  exchanges_.push_back(e);
}

void CellRecord::add(const ActuatorRequest& request, const ActuatorReply& reply, int line) {
  RecordedExchange e;
  e.kind = ExchangeKind::command;
  e.address = request.address;
  e.code = static_cast<int>(request.command);
  e.line = line;
  e.first_number = static_cast<std::uint32_t>(numbers_.size());
  std::array<double, 6> numbers{};
  const std::size_t n = command_numbers(request, numbers);
  numbers_.insert(numbers_.end(), numbers.begin(), numbers.begin() + static_cast<std::ptrdiff_t>(n));
  e.request_numbers = static_cast<std::uint16_t>(n);
  numbers_.push_back(reply.code);
  numbers_.push_back(reply.level);
  for (int i = 0; i < 6; ++i) numbers_.push_back(reply.pose.vector()[i]);
  e.reply_numbers = command_reply_numbers;
  e.first_name = static_cast<std::uint32_t>(names_.size());
  if (command_names_state(e.code)) {
    names_.emplace_back(request.state);
    e.names = 1;
  }
  exchanges_.push_back(e);
}

void CellRecord::add(const SimulationCall& call, const SimulationAnswer& answer, int line) {
  RecordedExchange e;
  e.kind = ExchangeKind::call;
  e.code = static_cast<int>(call.operation);
  e.line = line;
  e.first_number = static_cast<std::uint32_t>(numbers_.size());
  numbers_.insert(numbers_.end(), call.values.begin(), call.values.end());
  e.request_numbers = simulation_call_values;
  numbers_.insert(numbers_.end(), answer.values.begin(), answer.values.end());
  e.reply_numbers = simulation_answer_values;
  e.first_name = static_cast<std::uint32_t>(names_.size());
  for (const std::string_view name : call.names) names_.emplace_back(name);
  e.names = simulation_call_names;
  exchanges_.push_back(e);
}

SensorRequest CellRecord::sensor_request(const RecordedExchange& e) const {
  return SensorRequest{e.address, e.code};
}

SensorReply CellRecord::sensor_reply(const RecordedExchange& e) const {
  SensorReply reply;
  const double* n = numbers_.data() + e.first_number + e.request_numbers;
  reply.terminator = static_cast<int>(n[0]);
  reply.count = static_cast<std::size_t>(n[1]);
  std::copy(n + 2, n + 2 + max_sensor_attributes, reply.values.begin());
  return reply;
}

ActuatorRequest CellRecord::actuator_request(const RecordedExchange& e) const {
  ActuatorRequest r;
  r.address = e.address;
  r.command = static_cast<ActuatorCommand>(e.code);
  const double* n = numbers_.data() + e.first_number;
  Vector6 six = Vector6::Zero();
  if (e.request_numbers == 6) {
    for (int i = 0; i < 6; ++i) six[i] = n[i];
  }
  switch (r.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      r.value = n[0];
      break;
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      r.pose = Pose(six);
      break;
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      r.correction = Correction(six);
      break;
    case ActuatorCommand::set_output:
      r.channel = static_cast<int>(n[0]);
      r.value = n[1];
      break;
    case ActuatorCommand::read_level:
      r.channel = static_cast<int>(n[0]);
      break;
    default:
      break;
  }
  if (e.names > 0) r.state = names_[e.first_name];
  return r;
}

ActuatorReply CellRecord::actuator_reply(const RecordedExchange& e) const {
  const double* n = numbers_.data() + e.first_number + e.request_numbers;
  ActuatorReply reply;
  reply.code = static_cast<int>(n[0]);
  reply.level = static_cast<int>(n[1]);
  reply.pose = Pose(n[2], n[3], n[4], n[5], n[6], n[7]);
  return reply;
}

SimulationCall CellRecord::call(const RecordedExchange& e) const {
  SimulationCall call;
  call.operation = static_cast<SimulationOperation>(e.code);
  for (std::size_t i = 0; i < e.names && i < simulation_call_names; ++i)
    call.names[i] = names_[e.first_name + i];
  std::copy_n(numbers_.data() + e.first_number, simulation_call_values, call.values.begin());
  return call;
}

SimulationAnswer CellRecord::answer(const RecordedExchange& e) const {
  SimulationAnswer answer;
  std::copy_n(numbers_.data() + e.first_number + e.request_numbers, simulation_answer_values,
              answer.values.begin());
  return answer;
}

bool CellRecord::same_request(const RecordedExchange& e, const SensorRequest& request) const {
  return e.kind == ExchangeKind::reading && e.address == request.address && e.code == request.activation;
}

bool CellRecord::same_request(const RecordedExchange& e, const ActuatorRequest& request) const {
  if (e.kind != ExchangeKind::command || e.address != request.address ||
      e.code != static_cast<int>(request.command)) {
    return false;
  }
  if (e.names > 0 && names_[e.first_name] != request.state) return false;
  std::array<double, 6> numbers{};
  const std::size_t n = command_numbers(request, numbers);
  for (std::size_t i = 0; i < n; ++i) {
    if (!same_number(numbers[i], numbers_[e.first_number + i])) return false;
  }
  return true;
}

bool CellRecord::same_request(const RecordedExchange& e, const SimulationCall& call) const {
  if (e.kind != ExchangeKind::call || e.code != static_cast<int>(call.operation)) return false;
  for (std::size_t i = 0; i < simulation_call_names; ++i) {
    if (names_[e.first_name + i] != call.names[i]) return false;
  }
  for (std::size_t i = 0; i < simulation_call_values; ++i) {
    if (!same_number(numbers_[e.first_number + i], call.values[i])) return false;
  }
  return true;
}

std::string format_cell_record(const CellRecord& record) {
  std::string text;
  format_header(text, record.header);
  std::string line;
  for (const RecordedExchange& e : record.exchanges()) {
    switch (e.kind) {
      case ExchangeKind::reading:
        format_reading(line, record.sensor_request(e), record.sensor_reply(e));
        break;
      case ExchangeKind::command:
        format_command(line, record.actuator_request(e), record.actuator_reply(e));
        break;
      case ExchangeKind::call:
        format_call(line, record.call(e), record.answer(e));
        break;
    }
    text += line;
    text += '\n';
  }
  if (record.complete) text += fmt::format("end {}\n", record.exchanges().size());
  return text;
}

// ---------------------------------------------------------------------------------------------
// The writer

void CellRecordWriter::begin(std::string_view cell) {
  if (begun_) return;
  header_.cell = std::string(cell);
  std::string text;
  format_header(text, header_);
  out_ << text;
  begun_ = true;
}

void CellRecordWriter::put(std::string_view line) {
  if (ended_) return;
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  out_.put('\n');
  ++exchanges_;
}

void CellRecordWriter::write(const SensorRequest& request, const SensorReply& reply) {
  format_reading(line_, request, reply);
  put(line_);
}

void CellRecordWriter::write(const ActuatorRequest& request, const ActuatorReply& reply) {
  format_command(line_, request, reply);
  put(line_);
}

void CellRecordWriter::write(const SimulationCall& call, const SimulationAnswer& answer) {
  format_call(line_, call, answer);
  put(line_);
}

void CellRecordWriter::end() {
  if (ended_) return;
  begin("none");
  out_ << fmt::format("end {}\n", exchanges_);
  ended_ = true;
}

// ---------------------------------------------------------------------------------------------
// The reader

class CellRecordParser {
 public:
  explicit CellRecordParser(const SourceFile& source) : source_(source), text_(source.text()) {}

  CellRecordRead parse() {
    CellRecordRead read;
    CellRecord record;
    record.complete = false;
    bool have_cell = false;
    bool in_header = true;
    bool ended = false;
    int line_number = 0;
    std::size_t offset = 0;
    while (offset < text_.size()) {
      const std::size_t newline = text_.find('\n', offset);
      const bool whole = newline != std::string_view::npos;
      const std::size_t end = whole ? newline : text_.size();
      ++line_number;
      begin_ = offset;
      line_ = text_.substr(offset, end - offset);
      if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
      at_ = 0;
      offset = whole ? newline + 1 : text_.size();
      if (!whole && !ended) {
        // A run killed as it wrote leaves a last line cut anywhere, a number too: not read.
        read.diagnostics.push_back(
            make_warning(range(0, line_.size()),
                         "the record's last line is cut short (the run that wrote it was stopped "
                         "as it wrote): it is not replayed"));
        break;
      }
      try {
        if (line_number == 1) {
          first_line();
          continue;
        }
        skip_blanks();
        if (at_ == line_.size() || line_[at_] == '#') continue;
        if (ended) fail(at_, line_.size(), "nothing may follow the record's `end` line");
        const std::size_t word_begin = at_;
        const std::string_view word = next_word();
        if (word == "r" || word == "c" || word == "s") {
          if (!have_cell) {
            fail(word_begin, at_,
                 "an exchange before the header's `cell` line (the header says `cell simulated`, `cell "
                 "real` or `cell none` before the first exchange)");
          }
          in_header = false;
          if (word == "r") reading(record, line_number);
          if (word == "c") command(record, line_number);
          if (word == "s") call(record, line_number);
        } else if (word == "end") {
          skip_blanks();
          const std::size_t count_begin = at_;
          const std::uint64_t count = whole_number(0, std::numeric_limits<std::uint32_t>::max(), "count");
          if (count != record.exchanges_.size()) {
            fail(count_begin, at_,
                 fmt::format("the `end` line says the record holds {} exchanges, but {} come before it: "
                             "lines are missing or were added",
                             count, record.exchanges_.size()));
          }
          end_of_line();
          ended = true;
          record.complete = true;
        } else if (in_header && header_line(word, word_begin, record.header)) {
          if (word == "cell") have_cell = true;
        } else {
          fail(word_begin, at_,
               in_header
                   ? fmt::format("unknown header line `{}` (slp, program, seed, cycles, weighting, "
                                 "cell; or an exchange: r, c, s)",
                                 word)
                   : fmt::format("unknown line `{}`: an exchange is `r` (a reading), `c` (a command) or "
                                 "`s` (a call of the simulator); the record ends with `end N`",
                                 word));
        }
      } catch (const Failure&) {
        read.diagnostics.push_back(std::move(error_));
        return read;
      }
    }
    if (line_number == 0) {
      read.diagnostics.push_back(
          make_error(source_.range(0, 0), "the record is empty: no `slp-record 1` line"));
      return read;
    }
    if (!have_cell) {
      read.diagnostics.push_back(make_error(source_.range(0, 0), "the record has no `cell` line"));
      return read;
    }
    if (!ended) {
      read.diagnostics.push_back(make_warning(
          source_.range(text_.size(), text_.size()),
          fmt::format("the record has no `end` line (the run that wrote it did not finish): its {} "
                      "exchanges are replayed, and the replay stops where they end",
                      record.exchanges_.size())));
    }
    read.record = std::move(record);
    return read;
  }

 private:
  struct Failure {};

  SourceRange range(std::size_t from, std::size_t to) const {
    return source_.range(begin_ + from, begin_ + to);
  }

  [[noreturn]] void fail(std::size_t from, std::size_t to, std::string message) {
    error_ = make_error(range(from, std::max(to, from + 1)), std::move(message));
    throw Failure{};
  }

  void skip_blanks() {
    while (at_ < line_.size() && (line_[at_] == ' ' || line_[at_] == '\t')) ++at_;
  }

  std::string_view next_word() {
    skip_blanks();
    const std::size_t from = at_;
    while (at_ < line_.size() && line_[at_] != ' ' && line_[at_] != '\t') ++at_;
    return line_.substr(from, at_ - from);
  }

  bool at_end() {
    skip_blanks();
    return at_ == line_.size();
  }

  void end_of_line() {
    if (!at_end())
      fail(at_, line_.size(), fmt::format("unexpected `{}` at the end of the line", line_.substr(at_)));
  }

  std::uint64_t whole_number(std::uint64_t low, std::uint64_t high, std::string_view what) {
    const std::size_t from = at_;
    const std::string_view word = next_word();
    if (word.empty())
      fail(from, from, fmt::format("expected the {} (a whole number), found the end of the line", what));
    std::uint64_t value = 0;
    const auto [stop, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || stop != word.data() + word.size() || value < low || value > high) {
      fail(from + (at_ - from - word.size()), at_,
           fmt::format("expected the {}, a whole number from {} to {}, found `{}`", what, low, high, word));
    }
    return value;
  }

  // A number as the writer writes it (std::to_chars' shortest form; `nan`, `inf`, `-inf`).
  double number() {
    const std::size_t from = at_;
    const std::string_view word = next_word();
    double value = 0.0;
    const auto [stop, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (word.empty() || error != std::errc() || stop != word.data() + word.size()) {
      fail(from + (at_ - from - word.size()), at_, fmt::format("expected a number, found `{}`", word));
    }
    return value;
  }

  bool at_name() {
    skip_blanks();
    return at_ < line_.size() && line_[at_] == '"';
  }

  std::string name() {
    skip_blanks();
    const std::size_t from = at_;
    if (at_ == line_.size() || line_[at_] != '"') fail(at_, at_, "expected a name in quotes");
    ++at_;
    std::string text;
    for (;;) {
      if (at_ == line_.size()) fail(from, at_, "the name has no closing quote");
      const char c = line_[at_];
      if (c == '"') {
        ++at_;
        break;
      }
      if (c == '\\') {
        unsigned value = 0;
        const std::string_view hex = line_.substr(at_ + 1, 3);
        if (hex.size() < 3 || hex[0] != 'x' ||
            std::from_chars(hex.data() + 1, hex.data() + 3, value, 16).ptr != hex.data() + 3) {
          fail(at_, at_ + 1, "a backslash in a name begins `\\xHH`, two hexadecimal digits");
        }
        text += static_cast<char>(value);
        at_ += 4;
        continue;
      }
      text += c;
      ++at_;
    }
    if (text.size() > 4096) fail(from, at_, "a name of more than 4096 bytes");
    if (at_ < line_.size() && line_[at_] != ' ' && line_[at_] != '\t')
      fail(at_, at_, "expected a blank after the name");
    return text;
  }

  // Numbers up to the colon (`stop_at_colon`) or the end of the line, at most `most`; read into
  // `out`, the rest +0.
  void numbers(std::span<double> out, bool stop_at_colon, std::string_view what) {
    std::fill(out.begin(), out.end(), 0.0);
    std::size_t n = 0;
    for (;;) {
      skip_blanks();
      if (at_ == line_.size()) {
        if (stop_at_colon) fail(at_, at_, "expected ` : ` and the reply, found the end of the line");
        return;
      }
      if (line_[at_] == ':' && (at_ + 1 == line_.size() || line_[at_ + 1] == ' ')) {
        if (!stop_at_colon) fail(at_, at_ + 1, "a second `:` on the line");
        ++at_;
        return;
      }
      const std::size_t from = at_;
      const double value = number();
      if (n == out.size()) {
        fail(from, at_,
             fmt::format("{} carries at most {} number{}", what, out.size(), out.size() == 1 ? "" : "s"));
      }
      out[n++] = value;
    }
  }

  void first_line() {
    const std::string_view word = next_word();
    if (word != "slp-record") {
      fail(0, line_.size(),
           "not an slp record: its first line is not `slp-record 1` (`slp run --record FILE` writes one)");
    }
    skip_blanks();
    const std::size_t from = at_;
    const std::uint64_t version =
        whole_number(1, std::numeric_limits<std::uint32_t>::max(), "format version");
    if (version > static_cast<std::uint64_t>(cell_record_version)) {
      fail(from, at_,
           fmt::format("the record's format version is {}; this slp reads version {} (a newer slp wrote it)",
                       version, cell_record_version));
    }
    end_of_line();
  }

  bool header_line(std::string_view word, std::size_t word_begin, CellRecordHeader& h) {
    if (word == "slp") {
      h.slp_version = name();
    } else if (word == "program") {
      h.program = name();
    } else if (word == "seed") {
      h.seed = whole_number(0, std::numeric_limits<std::uint64_t>::max(), "seed");
    } else if (word == "cycles") {
      h.cycles = static_cast<int>(whole_number(1, std::numeric_limits<int>::max(), "number of cycles"));
    } else if (word == "weighting") {
      h.weighting = std::string(next_word());
    } else if (word == "cell") {
      skip_blanks();
      const std::size_t from = at_;
      const std::string_view kind = next_word();
      if (kind != "simulated" && kind != "real" && kind != "none") {
        fail(from, at_, fmt::format("the cell is `simulated`, `real` or `none`, not `{}`", kind));
      }
      h.cell = std::string(kind);
    } else {
      (void)word_begin;
      return false;
    }
    end_of_line();
    return true;
  }

  void reading(CellRecord& record, int line) {
    SensorRequest request;
    request.address = static_cast<int>(whole_number(0, 255, "sensor's address"));
    request.activation = static_cast<int>(whole_number(0, std::numeric_limits<int>::max(), "activation"));
    skip_blanks();
    if (at_ == line_.size() || line_[at_] != ':')
      fail(at_, at_, "expected ` : ` and the reply after the activation");
    ++at_;
    std::array<double, reading_reply_numbers> reply_numbers{};
    numbers(reply_numbers, false, "a sensor's reply (terminator, count, values)");
    SensorReply reply;
    reply.terminator = checked_int(reply_numbers[0], "terminator");
    const double count = reply_numbers[1];
    if (!(count >= 0 && count <= 1e9 && count == std::floor(count)))
      fail(0, line_.size(), "the reply's count is no count");
    reply.count = static_cast<std::size_t>(count);
    std::copy(reply_numbers.begin() + 2, reply_numbers.end(), reply.values.begin());
    record.add(request, reply, line);
  }

  int checked_int(double value, std::string_view what) {
    if (!(value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max() &&
          value == std::floor(value))) {
      fail(0, line_.size(), fmt::format("the {} is no whole number", what));
    }
    return static_cast<int>(value);
  }

  void command(CellRecord& record, int line) {
    ActuatorRequest request;
    request.address = static_cast<int>(whole_number(0, 255, "actuator's address"));
    const int code = static_cast<int>(whole_number(1, 255, "command"));
    request.command = static_cast<ActuatorCommand>(code);
    std::string state;
    if (command_names_state(code)) state = name();
    request.state = state;
    std::array<double, 6> numbers_in{};
    numbers(std::span<double>(numbers_in.data(), command_request_numbers(code)), true,
            fmt::format("command {} ({})", code, to_string(request.command)));
    Vector6 six;
    for (int i = 0; i < 6; ++i) six[i] = numbers_in[i];
    switch (request.command) {
      case ActuatorCommand::set_speed:
      case ActuatorCommand::set_acceleration:
        request.value = numbers_in[0];
        break;
      case ActuatorCommand::move_to_state:
      case ActuatorCommand::move_to_state_joint:
      case ActuatorCommand::move_to_state_line:
        request.pose = Pose(six);
        break;
      case ActuatorCommand::move_by:
      case ActuatorCommand::shift_state:
        request.correction = Correction(six);
        break;
      case ActuatorCommand::set_output:
        request.channel = checked_int(numbers_in[0], "channel");
        request.value = numbers_in[1];
        break;
      case ActuatorCommand::read_level:
        request.channel = checked_int(numbers_in[0], "channel");
        break;
      default:
        break;
    }
    std::array<double, command_reply_numbers> reply_numbers{};
    numbers(reply_numbers, false, "an actuator's reply (code, level, pose)");
    ActuatorReply reply;
    reply.code = checked_int(reply_numbers[0], "reply code");
    reply.level = checked_int(reply_numbers[1], "level");
    reply.pose = Pose(reply_numbers[2], reply_numbers[3], reply_numbers[4], reply_numbers[5],
                      reply_numbers[6], reply_numbers[7]);
    record.add(request, reply, line);
  }

  void call(CellRecord& record, int line) {
    SimulationCall call;
    call.operation = static_cast<SimulationOperation>(whole_number(1, 255, "operation"));
    std::array<std::string, simulation_call_names> names;
    std::size_t n = 0;
    while (at_name()) {
      if (n == names.size()) fail(at_, at_ + 1, fmt::format("a call carries at most {} names", names.size()));
      names[n++] = name();
    }
    for (std::size_t i = 0; i < names.size(); ++i) call.names[i] = names[i];
    numbers(call.values, true, "a call of the simulator");
    SimulationAnswer answer;
    numbers(answer.values, false, "the simulator's answer");
    record.add(call, answer, line);
  }

  const SourceFile& source_;
  std::string_view text_;
  std::string_view line_;
  std::size_t begin_ = 0;  // of the line in the text
  std::size_t at_ = 0;     // in the line
  Diagnostic error_;
};

CellRecordRead parse_cell_record(const SourceFile& source) { return CellRecordParser(source).parse(); }

std::shared_ptr<const CellRecord> read_cell_record_file(const std::string& path, std::ostream& err) {
  const FileText file = read_input_file(path, max_record_bytes);
  if (!file.text) {
    err << fmt::format("{}: error: --replay: cannot read the record: {}\n", path, file.error);
    return nullptr;
  }
  SourceMap sources;
  const SourceFile& source = sources.add(path, *file.text);
  CellRecordRead read = parse_cell_record(source);
  print_diagnostics(read.diagnostics, sources, err);
  if (!read.record) return nullptr;
  return std::make_shared<const CellRecord>(std::move(*read.record));
}

}  // namespace slp
