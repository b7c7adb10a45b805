#include "language/cell_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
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
constexpr std::size_t max_name_bytes = 4096;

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
  return command_request_numbers(static_cast<int>(r.command));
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

// ---------------------------------------------------------------------------------------------
// The exchanges' encoding (docs/commands.md, *Record and replay*): after the text header, one
// frame an exchange. Whole numbers are variable-length (LEB128); a number is such a whole number
// `h`: even, the integer zigzag(h / 2) (a code, a count, a camera's pixel: one or two bytes); 1,
// the eight bytes of an IEEE double follow, little-endian (every other value, bit for bit).

// The largest magnitude written as an integer: every integer up to it is a double exactly.
constexpr double largest_exact_integer = 9007199254740992.0;  // 2^53

// Encodes a frame into `out` through a pointer, in room made once a frame (the most a frame of its
// kind can take): a feedback iteration's exchanges allocate nothing, clear no bytes, and check no
// capacity number by number.
class FrameWriter {
 public:
  FrameWriter(FrameBuffer& out, std::size_t most) : out_(out), at_(out.room(most)) {}
  ~FrameWriter() { out_.commit(at_); }
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  void byte(unsigned char b) { *at_++ = static_cast<char>(b); }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      *at_++ = static_cast<char>((v & 0x7f) | 0x80);
      v >>= 7;
    }
    *at_++ = static_cast<char>(v);
  }
  void number(double value) {
    // A whole number within 2^53, not -0 (the cast is taken only where it is defined).
    if (std::abs(value) <= largest_exact_integer) {
      const auto i = static_cast<std::int64_t>(value);
      if (static_cast<double>(i) == value && !(i == 0 && std::signbit(value))) {
        const std::uint64_t zigzag =
            (static_cast<std::uint64_t>(i) << 1) ^ static_cast<std::uint64_t>(i >> 63);
        varint(zigzag << 1);
        return;
      }
    }
    *at_++ = 1;
    const auto bits = std::bit_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) *at_++ = static_cast<char>((bits >> (8 * i)) & 0xff);
  }
  void numbers(std::span<const double> values) {
    const std::size_t n = trimmed(values);
    varint(n);
    for (std::size_t i = 0; i < n; ++i) number(values[i]);
  }
  void name(std::string_view text) {
    varint(text.size());
    if (text.empty()) return;  // an empty view's data() may be null, which memcpy must not get
    std::memcpy(at_, text.data(), text.size());
    at_ += text.size();
  }

  // The most bytes a frame of `numbers` numbers and names of `name_bytes` bytes together takes.
  static constexpr std::size_t most(std::size_t numbers, std::size_t names, std::size_t name_bytes) {
    return 1 + 3 * 10 + numbers * 9 + names * 10 + name_bytes;
  }

 private:
  FrameBuffer& out_;
  char* at_;
};

void frame_reading(FrameBuffer& out, const SensorRequest& request, const SensorReply& reply) {
  FrameWriter w(out, FrameWriter::most(reading_reply_numbers, 0, 0));
  w.byte('r');
  w.varint(static_cast<std::uint32_t>(request.address));
  w.varint(static_cast<std::uint32_t>(request.activation));
  // The numbers terminator, count, values, trimmed (as FrameWriter::numbers does), without a copy.
  const double terminator = reply.terminator;
  const double count = static_cast<double>(reply.count);
  const std::size_t values = trimmed(reply.values);
  const std::size_t n = values > 0 ? 2 + values : count != 0.0 ? 2 : terminator != 0.0 ? 1 : 0;
  w.varint(n);
  if (n >= 1) w.number(terminator);
  if (n >= 2) w.number(count);
  for (std::size_t i = 0; i < values; ++i) w.number(reply.values[i]);
}

void frame_command(FrameBuffer& out, const ActuatorRequest& request, const ActuatorReply& reply) {
  const std::string_view state = request.state.substr(0, max_name_bytes);
  FrameWriter w(out, FrameWriter::most(6 + command_reply_numbers, 1, state.size()));
  w.byte('c');
  w.varint(static_cast<std::uint32_t>(request.address));
  w.varint(static_cast<std::uint32_t>(request.command));
  if (command_names_state(static_cast<int>(request.command))) w.name(state);
  std::array<double, 6> numbers{};
  const std::size_t n = command_numbers(request, numbers);
  w.numbers(std::span<const double>(numbers.data(), n));
  const Vector6& pose = reply.pose.vector();
  const std::array<double, command_reply_numbers> answer{static_cast<double>(reply.code),
                                                         static_cast<double>(reply.level),
                                                         pose[0],
                                                         pose[1],
                                                         pose[2],
                                                         pose[3],
                                                         pose[4],
                                                         pose[5]};
  w.numbers(answer);
}

void frame_call(FrameBuffer& out, const SimulationCall& call, const SimulationAnswer& answer) {
  std::size_t name_bytes = 0;
  for (const std::string_view name : call.names) name_bytes += std::min(name.size(), max_name_bytes);
  FrameWriter w(out, FrameWriter::most(simulation_call_values + simulation_answer_values,
                                       simulation_call_names, name_bytes));
  w.byte('s');
  w.varint(static_cast<std::uint32_t>(call.operation));
  std::size_t names = call.names.size();
  while (names > 0 && call.names[names - 1].empty()) --names;
  w.varint(names);
  for (std::size_t i = 0; i < names; ++i) w.name(call.names[i].substr(0, max_name_bytes));
  w.numbers(call.values);
  w.numbers(answer.values);
}

void frame_end(FrameBuffer& out, std::size_t exchanges) {
  FrameWriter w(out, FrameWriter::most(0, 0, 0));
  w.byte('E');
  w.varint(exchanges);
}

// `"name"`: a quote or a backslash, a control byte or DEL as `\xHH`; other bytes as they are.
void append_quoted(std::string& line, std::string_view name) {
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

void format_header(std::string& text, const CellRecordHeader& h) {
  text += fmt::format("slp-record {}\n", cell_record_version);
  text +=
      "# Every request a run sent its cell and the cell's reply, in order (docs/commands.md, *Record "
      "and replay*).\n";
  std::string line = "slp";
  append_quoted(line, h.slp_version);
  text += line + '\n';
  line = "program";
  append_quoted(line, h.program);
  text += line + '\n';
  text += fmt::format("seed {}\ncycles {}\nweighting {}\ncell {}\nexchanges\n", h.seed, h.cycles, h.weighting,
                      h.cell);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The record as a value

void CellRecord::add(const SensorRequest& request, const SensorReply& reply, std::uint64_t offset) {
  RecordedExchange e;
  e.kind = ExchangeKind::reading;
  e.address = request.address;
  e.code = request.activation;
  e.offset = offset;
  e.first_number = static_cast<std::uint32_t>(numbers_.size());
  numbers_.push_back(reply.terminator);
  numbers_.push_back(static_cast<double>(reply.count));
  numbers_.insert(numbers_.end(), reply.values.begin(), reply.values.end());
  e.reply_numbers = reading_reply_numbers;
  exchanges_.push_back(e);
}

void CellRecord::add(const ActuatorRequest& request, const ActuatorReply& reply, std::uint64_t offset) {
  RecordedExchange e;
  e.kind = ExchangeKind::command;
  e.address = request.address;
  e.code = static_cast<int>(request.command);
  e.offset = offset;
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

void CellRecord::add(const SimulationCall& call, const SimulationAnswer& answer, std::uint64_t offset) {
  RecordedExchange e;
  e.kind = ExchangeKind::call;
  e.code = static_cast<int>(call.operation);
  e.offset = offset;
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
  FrameBuffer frames;
  for (const RecordedExchange& e : record.exchanges()) {
    switch (e.kind) {
      case ExchangeKind::reading:
        frame_reading(frames, record.sensor_request(e), record.sensor_reply(e));
        break;
      case ExchangeKind::command:
        frame_command(frames, record.actuator_request(e), record.actuator_reply(e));
        break;
      case ExchangeKind::call:
        frame_call(frames, record.call(e), record.answer(e));
        break;
    }
  }
  if (record.complete) frame_end(frames, record.exchanges().size());
  text.append(frames.view());
  return text;
}

// ---------------------------------------------------------------------------------------------
// The writer

char* FrameBuffer::room(std::size_t most) {
  if (capacity_ - size_ < most) {
    const std::size_t capacity = std::max(2 * capacity_, size_ + most);
    auto data = std::make_unique_for_overwrite<char[]>(capacity);
    if (size_ > 0) std::memcpy(data.get(), data_.get(), size_);
    data_ = std::move(data);
    capacity_ = capacity;
  }
  return data_.get() + size_;
}

void CellRecordWriter::begin(std::string_view cell) {
  if (begun_) return;
  header_.cell = std::string(cell);
  std::string text;
  format_header(text, header_);
  out_ << text;
  begun_ = true;
}

void CellRecordWriter::flush() {
  const std::string_view frames = pending_.view();
  out_.write(frames.data(), static_cast<std::streamsize>(frames.size()));
  pending_.clear();
}

void CellRecordWriter::wrote() {
  ++exchanges_;
  if (pending_.size() >= pending_limit) flush();
}

void CellRecordWriter::write(const SensorRequest& request, const SensorReply& reply) {
  if (ended_) return;
  frame_reading(pending_, request, reply);
  wrote();
}

void CellRecordWriter::write(const ActuatorRequest& request, const ActuatorReply& reply) {
  if (ended_) return;
  frame_command(pending_, request, reply);
  wrote();
}

void CellRecordWriter::write(const SimulationCall& call, const SimulationAnswer& answer) {
  if (ended_) return;
  frame_call(pending_, call, answer);
  wrote();
}

void CellRecordWriter::end() {
  if (ended_) return;
  begin("none");
  frame_end(pending_, exchanges_);
  flush();
  ended_ = true;
}

// ---------------------------------------------------------------------------------------------
// The reader: the header as lines (errors at line and column), the exchanges as frames (errors at
// their byte)

class CellRecordParser {
 public:
  CellRecordParser(const SourceFile& source, std::string_view name)
      : source_(source), name_(name), text_(source.text()) {}

  CellRecordRead parse() {
    CellRecordRead read;
    CellRecord record;
    record.complete = false;
    try {
      const std::size_t frames = header(record.header);
      exchanges(record, frames, read);
    } catch (const HeaderFailure&) {
      read.diagnostics.push_back(std::move(error_));
      return read;
    } catch (const FrameFailure& f) {
      read.errors.push_back(fmt::format("{}: error: byte {} (exchange {}): {}", name_, f.offset,
                                        record.exchanges_.size() + 1, f.message));
      return read;
    }
    read.record = std::move(record);
    return read;
  }

 private:
  struct HeaderFailure {};
  struct FrameFailure {
    std::size_t offset;
    std::string message;
  };

  // ---- The header

  SourceRange range(std::size_t from, std::size_t to) const {
    return source_.range(begin_ + from, begin_ + to);
  }

  [[noreturn]] void fail(std::size_t from, std::size_t to, std::string message) {
    error_ = make_error(range(from, std::max(to, from + 1)), std::move(message));
    throw HeaderFailure{};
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

  void end_of_line() {
    skip_blanks();
    if (at_ != line_.size())
      fail(at_, line_.size(), fmt::format("unexpected `{}` at the end of the line", line_.substr(at_)));
  }

  std::uint64_t whole_number(std::uint64_t low, std::uint64_t high, std::string_view what) {
    skip_blanks();
    const std::size_t from = at_;
    const std::string_view word = next_word();
    if (word.empty())
      fail(from, from, fmt::format("expected the {} (a whole number), found the end of the line", what));
    std::uint64_t value = 0;
    const auto [stop, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || stop != word.data() + word.size() || value < low || value > high) {
      fail(from, at_,
           fmt::format("expected the {}, a whole number from {} to {}, found `{}`", what, low, high, word));
    }
    return value;
  }

  std::string quoted() {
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
    return text;
  }

  // Reads the header's lines up to `exchanges`; returns the offset of the first frame.
  std::size_t header(CellRecordHeader& h) {
    bool have_cell = false;
    std::size_t offset = 0;
    for (int line_number = 1;; ++line_number) {
      begin_ = offset;
      if (offset == text_.size()) {
        line_ = {};
        at_ = 0;
        if (line_number == 1) fail(0, 0, "the record is empty: no `slp-record 1` line");
        fail(0, 0,
             "the record ends in its header: no `exchanges` line (the run that wrote it stopped before it "
             "began)");
      }
      const std::size_t newline = text_.find('\n', offset);
      if (newline == std::string_view::npos) {
        line_ = text_.substr(offset, std::min<std::size_t>(text_.size() - offset, 200));
        at_ = 0;
        if (line_number == 1) first_line();
        fail(0, line_.size(),
             "the record ends in its header: no `exchanges` line (the run that wrote it stopped before it "
             "began)");
      }
      line_ = text_.substr(offset, newline - offset);
      at_ = 0;
      offset = newline + 1;
      if (line_number == 1) {
        first_line();
        continue;
      }
      skip_blanks();
      if (at_ == line_.size() || line_[at_] == '#') continue;
      const std::size_t word_begin = at_;
      const std::string_view word = next_word();
      if (word == "slp") {
        h.slp_version = quoted();
      } else if (word == "program") {
        h.program = quoted();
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
        have_cell = true;
      } else if (word == "exchanges") {
        end_of_line();
        if (!have_cell) fail(word_begin, at_, "the header has no `cell` line before its `exchanges` line");
        return offset;
      } else {
        fail(word_begin, at_,
             fmt::format("unknown header line `{}` (slp, program, seed, cycles, weighting, cell, exchanges)",
                         word));
      }
      end_of_line();
    }
  }

  void first_line() {
    const std::string_view word = next_word();
    if (word != "slp-record") {
      fail(0, std::min<std::size_t>(line_.size(), 80),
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

  // ---- The frames

  // A frame cut off by the end of the file: the run that wrote it was stopped as it wrote.
  struct Cut {};

  [[noreturn]] void bad(std::size_t offset, std::string message) {
    throw FrameFailure{offset, std::move(message)};
  }

  unsigned char byte() {
    if (at_ == text_.size()) throw Cut{};
    return static_cast<unsigned char>(text_[at_++]);
  }

  std::uint64_t varint(std::uint64_t most, std::string_view what) {
    const std::size_t from = at_;
    std::uint64_t value = 0;
    for (int shift = 0;; shift += 7) {
      const unsigned char b = byte();
      if (shift == 63 && b > 1) bad(from, fmt::format("the {} is longer than 64 bits", what));
      value |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) break;
    }
    if (value > most) bad(from, fmt::format("the {} is {}, more than {}", what, value, most));
    return value;
  }

  double number() {
    const std::size_t from = at_;
    const std::uint64_t h = varint(std::numeric_limits<std::uint64_t>::max(), "number");
    if (h == 1) {
      std::uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(byte()) << (8 * i);
      return std::bit_cast<double>(bits);
    }
    if (h & 1)
      bad(from, fmt::format("a number begins with {}: neither a whole number (even) nor a double (1)", h));
    const std::uint64_t zigzag = h >> 1;
    const auto i = static_cast<std::int64_t>((zigzag >> 1) ^ (~(zigzag & 1) + 1));
    if (static_cast<double>(std::llabs(i)) > largest_exact_integer) bad(from, "a whole number beyond 2^53");
    return static_cast<double>(i);
  }

  void numbers(std::span<double> out, std::string_view what) {
    const std::size_t n = varint(out.size(), fmt::format("count of the numbers of {}", what));
    std::fill(out.begin(), out.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) out[i] = number();
  }

  std::string name() {
    const std::size_t n = varint(max_name_bytes, "length of a name");
    if (text_.size() - at_ < n) throw Cut{};
    std::string text(text_.substr(at_, n));
    at_ += n;
    return text;
  }

  int small(std::uint64_t most, std::string_view what) { return static_cast<int>(varint(most, what)); }

  // The exchanges from `first` to the end frame; a record with no end, or cut short in a frame,
  // keeps the whole exchanges before it, with a warning.
  void exchanges(CellRecord& record, std::size_t first, CellRecordRead& read) {
    at_ = first;
    for (;;) {
      const std::size_t frame = at_;
      if (at_ == text_.size()) {
        read.warnings.push_back(fmt::format(
            "{}: warning: the record has no end (the run that wrote it did not finish): its {} exchanges are "
            "replayed, and the replay stops where they end",
            name_, record.exchanges_.size()));
        return;
      }
      try {
        if (exchange(record, frame)) return;
      } catch (const Cut&) {
        read.warnings.push_back(fmt::format(
            "{}: warning: the record is cut short in its exchange {} at byte {} (the run that wrote it was "
            "stopped as it wrote): its {} whole exchanges are replayed, and the replay stops where they end",
            name_, record.exchanges_.size() + 1, frame, record.exchanges_.size()));
        return;
      }
    }
  }

  // One frame, by its first byte: an exchange added to `record`, or the end (true).
  bool exchange(CellRecord& record, std::size_t frame) {
    const unsigned char kind = byte();
    if (kind == 'E') {
      end_of_record(record, frame);
      return true;
    }
    if (kind == 'r') {
      reading(record, frame);
    } else if (kind == 'c') {
      command(record, frame);
    } else if (kind == 's') {
      simulation_call(record, frame);
    } else {
      bad(frame, fmt::format("an exchange begins with byte 0x{:02x}, not `r` (a reading), `c` (a command), "
                             "`s` (a call of the simulator) or `E` (the end)",
                             kind));
    }
    return false;
  }

  // `E`: the count of the exchanges before it, and nothing after it.
  void end_of_record(CellRecord& record, std::size_t frame) {
    const std::size_t count = varint(std::numeric_limits<std::uint64_t>::max(), "count of the end");
    if (count != record.exchanges_.size()) {
      bad(frame, fmt::format("the end says the record holds {} exchanges, but {} come before it: the record "
                             "is damaged",
                             count, record.exchanges_.size()));
    }
    if (at_ != text_.size()) bad(at_, fmt::format("{} bytes follow the record's end", text_.size() - at_));
    record.complete = true;
  }

  // `r`: a sensor's request and its reply.
  void reading(CellRecord& record, std::size_t frame) {
    SensorRequest request;
    request.address = small(255, "sensor's address");
    request.activation = small(std::numeric_limits<int>::max(), "activation");
    std::array<double, reading_reply_numbers> n{};
    numbers(n, "a sensor's reply");
    SensorReply reply;
    reply.terminator = whole(frame, n[0], "terminator");
    if (!(n[1] >= 0 && n[1] <= 1e9)) bad(frame, "the reply's count is no count");
    reply.count = static_cast<std::size_t>(whole(frame, n[1], "count"));
    std::copy(n.begin() + 2, n.end(), reply.values.begin());
    record.add(request, reply, frame);
  }

  // `c`: an actuator's command, its numbers as its code has them, and the reply.
  void command(CellRecord& record, std::size_t frame) {
    ActuatorRequest request;
    request.address = small(255, "actuator's address");
    const int code = small(255, "command");
    request.command = static_cast<ActuatorCommand>(code);
    std::string state;
    if (command_names_state(code)) state = name();
    request.state = state;
    std::array<double, 6> n{};
    numbers(std::span<double>(n.data(), command_request_numbers(code)), "a command");
    command_numbers(request, n, frame);
    std::array<double, command_reply_numbers> r{};
    numbers(r, "an actuator's reply");
    ActuatorReply reply;
    reply.code = whole(frame, r[0], "reply code");
    reply.level = whole(frame, r[1], "level");
    reply.pose = Pose(r[2], r[3], r[4], r[5], r[6], r[7]);
    record.add(request, reply, frame);
  }

  // Where a command's numbers go in its request, by its code (a table).
  void command_numbers(ActuatorRequest& request, const std::array<double, 6>& n, std::size_t frame) {
    const Vector6 six{n[0], n[1], n[2], n[3], n[4], n[5]};
    switch (request.command) {
      case ActuatorCommand::set_speed:
      case ActuatorCommand::set_acceleration:
        request.value = n[0];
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
        request.channel = whole(frame, n[0], "channel");
        request.value = n[1];
        break;
      case ActuatorCommand::read_level:
        request.channel = whole(frame, n[0], "channel");
        break;
      default:
        break;
    }
  }

  // `s`: a call of the simulator, its names and numbers, and the answer.
  void simulation_call(CellRecord& record, std::size_t frame) {
    SimulationCall call;
    call.operation = static_cast<SimulationOperation>(small(255, "operation"));
    std::array<std::string, simulation_call_names> names;
    const std::size_t count = varint(simulation_call_names, "count of a call's names");
    for (std::size_t i = 0; i < count; ++i) names[i] = name();
    for (std::size_t i = 0; i < names.size(); ++i) call.names[i] = names[i];
    numbers(call.values, "a call of the simulator");
    SimulationAnswer answer;
    numbers(answer.values, "the simulator's answer");
    record.add(call, answer, frame);
  }

  int whole(std::size_t frame, double value, std::string_view what) {
    if (!(value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max() &&
          value == std::floor(value))) {
      bad(frame, fmt::format("the {} is no whole number", what));
    }
    return static_cast<int>(value);
  }

  const SourceFile& source_;
  std::string name_;
  std::string_view text_;
  std::string_view line_;
  std::size_t begin_ = 0;  // of the line in the text
  std::size_t at_ = 0;     // in the line (the header), in the text (the frames)
  Diagnostic error_;
};

CellRecordRead parse_cell_record(const SourceFile& source) {
  return CellRecordParser(source, *source.name()).parse();
}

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
  for (const std::string& message : read.errors) err << message << '\n';
  for (const std::string& message : read.warnings) err << message << '\n';
  if (!read.record) return nullptr;
  return std::make_shared<const CellRecord>(std::move(*read.record));
}

}  // namespace slp
