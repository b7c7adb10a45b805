// Fuzz target: the record reader of `slp run --replay` (language/cell_record.hpp). A record that
// parses is written out and read back (the two must be the same bytes), and served to an exact
// and a readings replay of the lay-up cell until it departs.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "language/cell_record.hpp"
#include "language/recorded_cell.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  slp::fuzz::layup_cell();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slp;
  SourceMap sources;
  const SourceFile& source = sources.add("fuzz.rec", std::string(reinterpret_cast<const char*>(data), size));
  CellRecordRead read = parse_cell_record(source);
  if (!read.record) return 0;
  const std::string written = format_cell_record(*read.record);
  const CellRecordRead again = parse_cell_record(sources.add("fuzz.rec (written)", written));
  if (!again.record || format_cell_record(*again.record) != written) {
    std::fprintf(stderr, "fuzz: a record does not read back as written\n");
    std::abort();
  }
  // Each exchange asked back of a replay, as a run that asks exactly the record's would.
  const auto record = std::make_shared<const CellRecord>(std::move(*read.record));
  const InstalledTask& task = *fuzz::layup_cell().cell.task;
  for (const ReplayMatch match : {ReplayMatch::exact, ReplayMatch::readings}) {
    ReplayCell replay(record, "fuzz.rec", match, task);
    try {
      for (const RecordedExchange& e : record->exchanges()) {
        if (e.kind == ExchangeKind::reading) (void)replay.read(record->sensor_request(e));
        if (e.kind == ExchangeKind::command) (void)replay.command(record->actuator_request(e));
        if (e.kind == ExchangeKind::call && replay.simulation()) (void)replay.call(record->call(e));
      }
    } catch (const ReplayError&) {
    }
  }
  return 0;
}
