#pragma once
// The items of a definition file as the grammar's actions collect them, before the counts, sizes
// and names are checked (definition_build.hpp). Internal to grammar/; no PEGTL here.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/definition_records.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

struct RawWhole {
  std::string text;     // as written, for messages
  long long value = 0;  // saturates at the largest long long
  SourceRange range;
};

struct RawVector {
  std::vector<double> values;  // as many as were written
  SourceRange range;
};

struct RawSensor {
  DefinitionName name;
  std::optional<DefinitionName> kind_word;  // itask only
  RawWhole address;
  RawWhole activation;
  RawWhole attribute_count;
  std::vector<DefinitionName> attribute_names;
  std::vector<RawVector> vectors;  // the corrections' vectors, then the noise
  std::vector<SizeFunctionRecord> size_functions;
  std::vector<RangeRecord> ranges;
  std::vector<MetRecord> met_bands;
  std::vector<FreeReadingRecord> free_readings;
  std::vector<GateRecord> gates;
  std::vector<MaskRecord> masks;
  SourceRange range;
  bool complete = false;  // false when a syntax error cut the description short
};

struct RawActuator {
  DefinitionName name;
  RawWhole address;
  AccuracyRecord resolution;
  AccuracyRecord repeatability;
  std::vector<ReachRecord> reach;
  SourceRange range;
  bool complete = false;
};

struct RawRelationship {
  DefinitionName first;
  DefinitionName second;
  std::vector<double> numbers;  // 16 when complete
  SourceRange header_range;
  SourceRange matrix_range;
  bool complete = false;
};

struct RawIo {
  bool output = false;
  DefinitionName channel;
  DefinitionName device;
  RawWhole address;
  RawWhole bit;
  SourceRange range;
  bool complete = false;
};

struct RawCompound {
  DefinitionName sensor;
  DefinitionName attribute;
  std::string expression;
  SourceRange expression_range;
  std::vector<RawVector> vectors;                  // the correction pair
  std::vector<SizeFunctionRecord> size_functions;  // the extension lines after it
  std::vector<RangeRecord> ranges;
  std::vector<MetRecord> met_bands;
  std::vector<FreeReadingRecord> free_readings;
  std::vector<MaskRecord> masks;
  SourceRange range;
  bool complete = false;
};

struct RawState {
  DefinitionName name;
  RawVector departure;
  RawVector system_noise;
  RawVector tolerance;
  SourceRange range;
  bool complete = false;
};

struct RawPosition {
  DefinitionName name;
  RawVector pose;
  SourceRange range;
  bool complete = false;
};

struct RawDefinitions {
  std::optional<RawWhole> sensor_count;    // itask
  std::optional<RawWhole> actuator_count;  // itask
  std::vector<RawSensor> sensors;
  std::vector<RawActuator> actuators;
  std::vector<RawRelationship> relationships;
  std::vector<RawIo> io;
  std::vector<RawCompound> compounds;
  std::vector<RawState> states;
  std::vector<RawPosition> positions;
  // A syntax error made parsing skip part of a section, so its counts are not to be trusted.
  bool sensors_skipped = false;
  bool actuators_skipped = false;
  bool relationships_skipped = false;
};

// The state of one parse: what was collected, the syntax errors so far, and the scratch the
// actions pass from an inner rule to the rule that owns it.
struct Collector {
  explicit Collector(const SourceFile& source) : file(source) {}

  const SourceFile& file;
  RawDefinitions raw;
  std::vector<Diagnostic> diagnostics;

  std::string subject;             // the item being read, for `{name}` in messages
  std::size_t matrix_entries = 0;  // of the relationship being read, for `{row}`/`{column}`
  bool gave_up = false;            // a skip after an error ran to the end of the file

  DefinitionName last_name;
  double last_number = 0;
  SourceRange last_number_range;
  RawWhole last_whole;
  std::vector<double> components;  // of the vector being read
  RawVector last_vector;
  std::optional<DefinitionName> line_attribute;  // of the extension line being read
  std::vector<DefinitionName> line_components;   // of the `mask` line being read
  std::string line_expression;                   // of the `size` line being read
  SourceRange line_expression_range;
  double line_low = 0;                  // of the `range` line being read
  bool extensions_to_compound = false;  // extension lines follow a compound line, not a sensor

  std::size_t offset(const char* at) const { return static_cast<std::size_t>(at - file.text().data()); }
  SourceRange range(const char* begin, const char* end) const {
    return file.range(offset(begin), offset(end));
  }
  DefinitionName make_name(std::string_view spelling, const char* begin) const;
  // Records a syntax error at `at`; a message starting with "expected" gets what was found there.
  void syntax_error(const char* at, std::string message);
  // Records that a number does not fit a double; the parse goes on.
  void number_out_of_range(std::string_view text, const SourceRange& where);
};

}  // namespace slp
