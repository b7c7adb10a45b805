#pragma once
// The record of a run (`slp run --record FILE`, docs/commands.md, *Record and replay*): every
// request the run sent its cell and the cell's reply, in order: sensor readings, actuator commands
// and the simulator's side channel. A header of text lines (version, program, seed, the cell),
// then one binary frame an exchange whose numbers keep every bit, so that `--replay FILE` serves
// the same bits back (binary: text cost half a run's time, docs/performance.md). This file is the
// format: the writer a run's outputs feed as it goes, the reader, and the record as a value.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "runtime/device.hpp"
#include "runtime/simulation_control.hpp"

namespace slp {

// The version the first line says (`slp-record 1`); a reader refuses a newer one.
inline constexpr int cell_record_version = 1;

// What the header says of the run that wrote the record (for people, and the replay's defaults).
struct CellRecordHeader {
  std::string slp_version;  // the slp that wrote it
  std::string program;      // as the run named it
  std::uint64_t seed = 1;
  int cycles = 1;
  std::string weighting;  // "adaptive", ...
  // "simulated": the cell had the simulator's side channel (in process, or `slp slave` on the bus);
  // "real": devices only; "none": the run stopped before it reached its cell.
  std::string cell = "simulated";
};

enum class ExchangeKind : std::uint8_t {
  reading,  // `r`: a sensor request and its reply
  command,  // `c`: an actuator command and its acknowledgement
  call,     // `s`: a call of the simulator's side channel and its answer
};

// One exchange, compactly: its numbers and names live in the record's pools.
struct RecordedExchange {
  ExchangeKind kind = ExchangeKind::reading;
  int address = 0;           // reading, command
  int code = 0;              // reading: the activation; command: the command's number; call: the operation's
  std::uint64_t offset = 0;  // the byte its frame begins at in the record file (0: made in memory)
  std::uint32_t first_number = 0;  // the request's numbers, then the reply's, in CellRecord::numbers
  std::uint16_t request_numbers = 0;
  std::uint16_t reply_numbers = 0;
  std::uint32_t first_name = 0;  // in CellRecord::names
  std::uint8_t names = 0;        // command: 1 for the state of 3, 4, 6, 8, 9, 10; call: up to 3
};

// A whole record as read (or built in memory). The requests and replies it gives back are views
// into it: the record outlives them.
class CellRecord {
 public:
  CellRecordHeader header;
  bool complete = true;  // it ends with its end frame (a run killed leaves none)

  void add(const SensorRequest& request, const SensorReply& reply, std::uint64_t offset = 0);
  void add(const ActuatorRequest& request, const ActuatorReply& reply, std::uint64_t offset = 0);
  void add(const SimulationCall& call, const SimulationAnswer& answer, std::uint64_t offset = 0);

  const std::vector<RecordedExchange>& exchanges() const { return exchanges_; }
  SensorRequest sensor_request(const RecordedExchange& e) const;
  SensorReply sensor_reply(const RecordedExchange& e) const;
  ActuatorRequest actuator_request(const RecordedExchange& e) const;
  ActuatorReply actuator_reply(const RecordedExchange& e) const;
  SimulationCall call(const RecordedExchange& e) const;
  SimulationAnswer answer(const RecordedExchange& e) const;

  // Whether `request` (or `call`) is the one `e` holds, bit for bit in every number its command
  // (operation) carries.
  bool same_request(const RecordedExchange& e, const SensorRequest& request) const;
  bool same_request(const RecordedExchange& e, const ActuatorRequest& request) const;
  bool same_request(const RecordedExchange& e, const SimulationCall& call) const;

 private:
  friend class CellRecordParser;
  std::vector<RecordedExchange> exchanges_;
  std::vector<double> numbers_;
  std::vector<std::string> names_;
};

// The record as written: the header, every exchange, the end (what the writer writes).
std::string format_cell_record(const CellRecord& record);

// Bytes appended to without being cleared first (the writer's frames).
class FrameBuffer {
 public:
  // Room for `most` bytes at the end, valid until the next call.
  char* room(std::size_t most);
  // The bytes up to `end` (in the room) are the buffer's.
  void commit(const char* end) { size_ = static_cast<std::size_t>(end - data_.get()); }
  std::string_view view() const { return {data_.get(), size_}; }
  std::size_t size() const { return size_; }
  void clear() { size_ = 0; }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
};

// Writes a record as the run goes: the header once the cell is known, then one frame an exchange,
// then the end. Failed writes are the stream's (OutputFile's) to report. A run killed leaves the
// frames written so far (all but the last 64 KiB at most), which `--replay` reads as a record cut short.
class CellRecordWriter {
 public:
  CellRecordWriter(std::ostream& out, CellRecordHeader header) : out_(out), header_(std::move(header)) {}

  // The header, its `cell` line `cell` ("simulated", "real"); once, before the first exchange.
  void begin(std::string_view cell);
  void write(const SensorRequest& request, const SensorReply& reply);
  void write(const ActuatorRequest& request, const ActuatorReply& reply);
  void write(const SimulationCall& call, const SimulationAnswer& answer);
  // The end (after the header, `cell none`, when no cell was begun); nothing is written after it.
  void end();
  std::size_t exchanges() const { return exchanges_; }

 private:
  void wrote();
  void flush();

  // Frames are gathered and handed to the stream 64 KiB at a time: a stream call an exchange cost
  // as much as encoding it.
  static constexpr std::size_t pending_limit = std::size_t(64) << 10;

  std::ostream& out_;
  CellRecordHeader header_;
  FrameBuffer pending_;  // the frames not yet handed to `out_` (its room kept: no allocation)
  std::size_t exchanges_ = 0;
  bool begun_ = false;
  bool ended_ = false;
};

// How a replay (`--replay FILE`) matches the run's requests with the record's
// (language/recorded_cell.hpp).
enum class ReplayMatch {
  // Every request, in order, must be the recorded one bit for bit; the reply is the recorded one.
  // A record of a simulated run replays it whole: the same output, trace and report.
  exact,
  // Only the readings are served (`--replay-match readings`): each sensor's in its order within
  // the stretch between two moves to a state, a move to a state going on to the record's next move
  // of that actuator to that state; commands 4, 7, 8 and 15 are answered the same way; every other
  // command is acknowledged. No simulator: no true errors, and time is the run's own clock.
  readings,
};

// What reading a record gives: the record, or why not: a header's error (`file:line:col`, into
// `source`) or an exchange's (`file: error: byte N (exchange K): ...`); and the warnings of a record
// without its end (a run killed as it wrote).
struct CellRecordRead {
  std::optional<CellRecord> record;
  std::vector<Diagnostic> diagnostics;  // the header's error
  std::vector<std::string> errors;      // an exchange's error, as printed
  std::vector<std::string> warnings;    // as printed
};

// Reads the text of `source` as a record. A damaged record is refused at its first wrong line or
// byte; one without its end (a run killed as it wrote) is read up to its last whole exchange.
CellRecordRead parse_cell_record(const SourceFile& source);

// The largest record `--replay` reads: a record is a run's every exchange, some 60 bytes each, so
// a long run's is larger than a program may be (docs/commands.md, *Record and replay*).
inline constexpr std::size_t max_record_bytes = std::size_t(1) << 30;

// `--replay FILE`: reads and parses the record at `path`, printing its diagnostics (and a record's
// warnings) on `err`. The record, or null after an error: the file cannot be read or is damaged.
std::shared_ptr<const CellRecord> read_cell_record_file(const std::string& path, std::ostream& err);

}  // namespace slp
