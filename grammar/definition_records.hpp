#pragma once
// What the definition files say (files.md), as plain records with the source range of every
// item, so that later checks (the runtime's frame validation, the interpreter's name
// resolution) can point into the file. No PEGTL here; the parsers are in definition_parse.hpp.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "grammar/source.hpp"

namespace slp {

// A sensor, actuator, attribute or state name: case-insensitive (language.md, lexical rules).
struct DefinitionName {
  std::string spelling;  // as written, for messages
  std::string key;       // lower case, for lookup
  SourceRange range;
};

// Six components, ordered (x, y, z, o, a, t); mm and degrees (or the sensor's units for noise).
struct Vector6Record {
  std::array<double, 6> values{};
  SourceRange range;  // from `(` to `)`
};

// Three components, x y z; mm for a translation, unitless for a rotation axis.
struct Vector3Record {
  std::array<double, 3> values{};
  SourceRange range;
};

struct AttributeRecord {
  DefinitionName name;
  Vector3Record translation;    // p of the correction pair `(p), (q)`, mm
  Vector3Record rotation_axis;  // q of the correction pair
  SourceRange range;            // the correction pair
};

enum class SensorKind { unspecified, static_sensor, dynamic_sensor };  // `.sen` files don't say

// `size EXPR` or `size ATTR: EXPR`: the expression in `error` is kept as text; the interpreter
// parses it with the program grammar (grammar/parse.hpp, parse_expression).
struct SizeFunctionRecord {
  std::optional<DefinitionName> attribute;  // none: the sensor-wide size function
  std::string expression_text;              // without the trailing comment and blanks
  SourceRange expression_range;             // of expression_text
  SourceRange range;                        // the whole line
};

// `range ATTR: LOW to HIGH`: the permitted reading range, sensor units.
struct RangeRecord {
  DefinitionName attribute;
  double low = 0;
  double high = 0;
  SourceRange range;
};

// `met ATTR: BAND`: achieved within ±band sensor units.
struct MetRecord {
  DefinitionName attribute;
  double band = 0;
  SourceRange range;
};

// `free ATTR: VALUE`: what the attribute reads in free space, away from its part (simulation.md).
struct FreeReadingRecord {
  DefinitionName attribute;
  double value = 0;
  SourceRange range;
};

// `gate ATTR: P`: in a fused servo, a reading further from the other sensors' than the χ²₁
// quantile of P is rejected (docs/model.md, "Several sensors on one state").
struct GateRecord {
  DefinitionName attribute;
  double probability = 0;
  SourceRange range;
};

// `mask ATTR: x y`: the world components the attribute may correct (docs/definitions.md,
// "Extension lines"); `components` as written, `keeps` what the builder made of them.
struct MaskRecord {
  DefinitionName attribute;
  std::vector<DefinitionName> components;
  std::array<bool, 6> keeps{};
  SourceRange range;
};

struct SensorRecord {
  DefinitionName name;
  SensorKind kind = SensorKind::unspecified;
  SourceRange kind_range;  // the `static`/`dynamic` word; empty for a `.sen` file
  int address = 0;         // bus address, 0-255
  SourceRange address_range;
  int activation = 0;  // activation number
  int attribute_count = 0;
  std::vector<AttributeRecord> attributes;  // in the order the slave sends them
  Vector6Record noise;                      // measurement noise variance, sensor frame
  std::vector<SizeFunctionRecord> size_functions;
  std::vector<RangeRecord> ranges;
  std::vector<MetRecord> met_bands;
  std::vector<FreeReadingRecord> free_readings;
  std::vector<GateRecord> gates;
  std::vector<MaskRecord> masks;
  SourceRange range;  // the whole description
};

// A translational and a rotational figure: mm and degrees.
struct AccuracyRecord {
  double translational = 0;  // mm
  double rotational = 0;     // degrees
  SourceRange range;
};

// `reach AXIS: LOW to HIGH`: the actuator's poses stay within LOW to HIGH mm in x, y or z.
struct ReachRecord {
  DefinitionName axis;  // `x`, `y` or `z` when valid
  double low = 0;
  double high = 0;
  SourceRange range;
};

struct ActuatorRecord {
  DefinitionName name;
  int address = 0;  // bus address, 0-255
  SourceRange address_range;
  AccuracyRecord resolution;
  AccuracyRecord repeatability;
  SourceRange range;
  std::vector<ReachRecord> reach;  // at most one a valid axis
};

// `ACTUATOR SENSOR` or `world SENSOR` and a 4x4 homogeneous transform taking sensor coordinates
// to the actuator's (or the world's) coordinates; mm.
struct RelationshipRecord {
  DefinitionName first;                           // the actuator, or `world`
  DefinitionName second;                          // the sensor
  bool to_world = false;                          // `first` is the word `world`
  std::array<std::array<double, 4>, 4> matrix{};  // row-major
  SourceRange header_range;                       // the two names
  SourceRange matrix_range;                       // first to last number
};

// `output CHANNEL of DEVICE at ADDRESS bit BIT` or `input ...` (docs/definitions.md, "Digital I/O").
struct IoRecord {
  bool output = false;
  DefinitionName channel;
  DefinitionName device;
  int address = 0;  // bus address, 0-255
  SourceRange address_range;
  int bit = 0;  // 0-255
  SourceRange bit_range;
  SourceRange range;  // the whole line
};

// One line `compound SENSOR: ATTR = EXPRESSION` and its correction pair (docs/definitions.md,
// "Compound sensors"): the expression is kept as text, read with the program grammar's expression
// parser when the cell is built (as a size function is).
struct CompoundAttributeRecord {
  DefinitionName name;
  std::string expression_text;  // without the trailing comment and blanks
  SourceRange expression_range;
  Vector3Record translation;    // p of the correction pair, as a sensor's
  Vector3Record rotation_axis;  // q
  SourceRange range;            // the whole line and its correction
};

// A compound sensor: its lines in order, and the extension lines that follow them.
struct CompoundRecord {
  DefinitionName name;  // as its first line spells it
  std::vector<CompoundAttributeRecord> attributes;
  std::vector<SizeFunctionRecord> size_functions;
  std::vector<RangeRecord> ranges;
  std::vector<MetRecord> met_bands;
  std::vector<MaskRecord> masks;
};

struct InstalledTaskRecord {
  std::vector<SensorRecord> sensors;
  std::vector<ActuatorRecord> actuators;
  std::vector<RelationshipRecord> relationships;
  std::vector<IoRecord> io_channels;
  std::vector<CompoundRecord> compounds;
};

struct StateRecord {
  DefinitionName name;
  Vector6Record departure;     // mm and degrees
  Vector6Record system_noise;  // variance per cycle
  Vector6Record tolerance;     // mm and degrees
  SourceRange range;
};

struct StateFileRecord {
  std::vector<StateRecord> states;
};

// `NAME (x, y, z, o, a, t)`: taught coordinates of a state, ZYZ Euler angles; mm and degrees.
struct PositionRecord {
  DefinitionName name;
  Vector6Record pose;
  SourceRange range;
};

struct PositionsFileRecord {
  std::vector<PositionRecord> positions;
};

}  // namespace slp
