#include "grammar/definition_build.hpp"

#include <algorithm>
#include <climits>
#include <map>
#include <string>

#include <fmt/format.h>

namespace slp {

namespace {

constexpr long long max_address = 255;  // files.md: a bus address is 0-255

// `3 sensors`, the count as written (a count too large for a long long is not shown as its largest).
std::string plural(const RawWhole& count, std::string_view noun) {
  return fmt::format("{} {}{}", count.text, noun, count.value == 1 ? "" : "s");
}

std::string spellings(const std::vector<DefinitionName>& names) {
  std::string out;
  for (const DefinitionName& n : names) out += (out.empty() ? "" : ", ") + n.spelling;
  return out.empty() ? "none" : out;
}

int to_int(long long value) { return static_cast<int>(std::min<long long>(value, INT_MAX)); }

// Remembers the first range of each key, so that a second use can point back at it.
class FirstSeen {
 public:
  // The range of the first use of `key`, or nullptr when this is the first (now remembered).
  const SourceRange* check(const std::string& key, const SourceRange& range) {
    const auto [it, inserted] = first_.emplace(key, range);
    return inserted ? nullptr : &it->second;
  }

 private:
  std::map<std::string, SourceRange> first_;
};

void report_again(std::vector<Diagnostic>& diagnostics, const SourceRange& range, std::string message,
                  const SourceRange& first, std::string note) {
  Diagnostic error = make_error(range, std::move(message));
  error.notes.push_back(make_note(first, std::move(note)));
  diagnostics.push_back(std::move(error));
}

template <std::size_t N>
std::array<double, N> components(const RawVector& raw, const std::string& what,
                                 std::vector<Diagnostic>& diagnostics) {
  std::array<double, N> values{};
  if (raw.values.size() != N) {
    diagnostics.push_back(make_error(
        raw.range, fmt::format("{} needs {} components, this one has {}", what, N, raw.values.size())));
  }
  std::copy_n(raw.values.begin(), std::min(N, raw.values.size()), values.begin());
  return values;
}

Vector6Record vector6(const RawVector& raw, const std::string& what, std::vector<Diagnostic>& diagnostics) {
  return {components<6>(raw, what, diagnostics), raw.range};
}

Vector3Record vector3(const RawVector& raw, const std::string& what, std::vector<Diagnostic>& diagnostics) {
  return {components<3>(raw, what, diagnostics), raw.range};
}

void check_address(const RawWhole& address, std::string_view device, std::vector<Diagnostic>& diagnostics) {
  if (address.value > max_address) {
    diagnostics.push_back(make_error(
        address.range,
        fmt::format("the bus address of {} is {}, outside 0 to {}", device, address.text, max_address)));
  }
}

const DefinitionName* find(const std::vector<DefinitionName>& names, const std::string& key) {
  const auto it =
      std::find_if(names.begin(), names.end(), [&](const DefinitionName& n) { return n.key == key; });
  return it == names.end() ? nullptr : &*it;
}

void check_extension_lines(const RawSensor& raw, SensorRecord& sensor, std::vector<Diagnostic>& diagnostics) {
  const std::string& sensor_name = raw.name.spelling;
  const auto known = [&](const DefinitionName& attribute) {
    if (find(raw.attribute_names, attribute.key)) return true;
    diagnostics.push_back(make_error(
        attribute.range, fmt::format("sensor `{}` has no attribute `{}` (its attributes: {})", sensor_name,
                                     attribute.spelling, spellings(raw.attribute_names))));
    return false;
  };

  FirstSeen sizes;
  for (const SizeFunctionRecord& size : raw.size_functions) {
    if (size.attribute && !known(*size.attribute)) continue;
    const std::string key = size.attribute ? size.attribute->key : std::string();
    if (const SourceRange* first = sizes.check(key, size.range)) {
      report_again(diagnostics, size.range,
                   size.attribute
                       ? fmt::format("sensor `{}` has a second size function for attribute `{}`", sensor_name,
                                     size.attribute->spelling)
                       : fmt::format("sensor `{}` has a second sensor-wide size function", sensor_name),
                   *first, "the first is here");
    }
    sensor.size_functions.push_back(size);
  }

  FirstSeen ranges;
  for (const RangeRecord& range : raw.ranges) {
    if (!known(range.attribute)) continue;
    if (const SourceRange* first = ranges.check(range.attribute.key, range.range)) {
      report_again(diagnostics, range.range,
                   fmt::format("sensor `{}` has a second range for attribute `{}`", sensor_name,
                               range.attribute.spelling),
                   *first, "the first is here");
    }
    if (range.low > range.high) {
      diagnostics.push_back(make_error(
          range.range,
          fmt::format("the range of attribute `{}` of sensor `{}` is empty: its low end {} is above its "
                      "high end {}",
                      range.attribute.spelling, sensor_name, range.low, range.high)));
    }
    sensor.ranges.push_back(range);
  }

  FirstSeen bands;
  for (const MetRecord& met : raw.met_bands) {
    if (!known(met.attribute)) continue;
    if (const SourceRange* first = bands.check(met.attribute.key, met.range)) {
      report_again(diagnostics, met.range,
                   fmt::format("sensor `{}` has a second `met` band for attribute `{}`", sensor_name,
                               met.attribute.spelling),
                   *first, "the first is here");
    }
    if (met.band < 0) {
      diagnostics.push_back(
          make_error(met.range, fmt::format("the `met` band of attribute `{}` of sensor `{}` must "
                                            "not be negative, found {}",
                                            met.attribute.spelling, sensor_name, met.band)));
    }
    sensor.met_bands.push_back(met);
  }

  FirstSeen free_readings;
  for (const FreeReadingRecord& free : raw.free_readings) {
    if (!known(free.attribute)) continue;
    if (const SourceRange* first = free_readings.check(free.attribute.key, free.range)) {
      report_again(diagnostics, free.range,
                   fmt::format("sensor `{}` has a second free-space reading for attribute `{}`", sensor_name,
                               free.attribute.spelling),
                   *first, "the first is here");
    }
    sensor.free_readings.push_back(free);
  }

  FirstSeen gates;
  for (const GateRecord& gate : raw.gates) {
    if (!known(gate.attribute)) continue;
    if (const SourceRange* first = gates.check(gate.attribute.key, gate.range)) {
      report_again(diagnostics, gate.range,
                   fmt::format("sensor `{}` has a second gate for attribute `{}`", sensor_name,
                               gate.attribute.spelling),
                   *first, "the first is here");
    }
    if (!(gate.probability > 0.0 && gate.probability < 1.0)) {
      diagnostics.push_back(
          make_error(gate.range,
                     fmt::format("the gate of attribute `{}` of sensor `{}` is a probability more than 0 and "
                                 "less than 1, not {}",
                                 gate.attribute.spelling, sensor_name, gate.probability)));
      continue;
    }
    sensor.gates.push_back(gate);
  }

  // `mask ATTR: x y`: at least one component, each of x y z o a t, once (docs/definitions.md).
  FirstSeen masks;
  for (const MaskRecord& raw_mask : raw.masks) {
    if (!known(raw_mask.attribute)) continue;
    if (const SourceRange* first = masks.check(raw_mask.attribute.key, raw_mask.range)) {
      report_again(diagnostics, raw_mask.range,
                   fmt::format("sensor `{}` has a second mask for attribute `{}`", sensor_name,
                               raw_mask.attribute.spelling),
                   *first, "the first is here");
    }
    MaskRecord mask = raw_mask;
    bool valid = true;
    if (mask.components.empty()) {
      diagnostics.push_back(make_error(
          mask.range, fmt::format("the mask of attribute `{}` of sensor `{}` names no component: give the "
                                  "components it may correct, of x y z o a t",
                                  mask.attribute.spelling, sensor_name)));
      valid = false;
    }
    constexpr std::string_view components = "xyzoat";
    for (std::size_t n = 0; n < mask.components.size(); ++n) {
      const DefinitionName& c = mask.components[n];
      const std::size_t i = c.key.size() == 1 ? components.find(c.key[0]) : std::string_view::npos;
      if (i == std::string_view::npos) {
        diagnostics.push_back(make_error(
            c.range, fmt::format("`{}` is not a component: the mask of attribute `{}` of sensor `{}` names "
                                 "components of x y z o a t",
                                 c.spelling, mask.attribute.spelling, sensor_name)));
        valid = false;
        continue;
      }
      if (mask.keeps[i]) {
        const auto first = std::find_if(mask.components.begin(), mask.components.begin() + n,
                                        [&](const DefinitionName& before) { return before.key == c.key; });
        report_again(diagnostics, c.range,
                     fmt::format("the mask of attribute `{}` of sensor `{}` names `{}` twice",
                                 mask.attribute.spelling, sensor_name, c.spelling),
                     first->range, "the first is here");
        valid = false;
      }
      mask.keeps[i] = true;
    }
    if (valid) sensor.masks.push_back(std::move(mask));
  }
}

// docs/definitions.md, "Digital I/O": each channel once on its device, each bit once on its slave,
// the device no sensor, an actuator's channel not named like a component of its pose.
void build_io_channels(const RawDefinitions& raw, const std::vector<DefinitionName>& sensor_names,
                       const std::vector<DefinitionName>& actuator_names, InstalledTaskRecord& task,
                       std::vector<Diagnostic>& diagnostics) {
  constexpr long long max_bit = 255;
  FirstSeen channels;
  FirstSeen bits;
  for (const RawIo& r : raw.io) {
    if (!r.complete) continue;
    const std::string what =
        fmt::format("{} `{}` of `{}`", r.output ? "output" : "input", r.channel.spelling, r.device.spelling);
    if (const DefinitionName* sensor = find(sensor_names, r.device.key)) {
      report_again(diagnostics, r.device.range,
                   fmt::format("`{}` is a sensor: the device of {} is an I/O device or an actuator",
                               r.device.spelling, what),
                   sensor->range, "the sensor is described here");
    }
    if (find(actuator_names, r.device.key) && r.channel.key.size() == 1 &&
        std::string_view("xyzoat").find(r.channel.key[0]) != std::string_view::npos) {
      diagnostics.push_back(
          make_error(r.channel.range,
                     fmt::format("a channel of actuator `{0}` may not be called `{1}`: `{1} OF {0}` is a "
                                 "component of its pose",
                                 r.device.spelling, r.channel.spelling)));
    }
    if (const SourceRange* first = channels.check(r.device.key + " " + r.channel.key, r.channel.range)) {
      report_again(diagnostics, r.channel.range,
                   fmt::format("`{}` has a second channel named `{}`", r.device.spelling, r.channel.spelling),
                   *first, "the first is here");
    }
    check_address(r.address, what, diagnostics);
    if (r.bit.value > max_bit) {
      diagnostics.push_back(make_error(
          r.bit.range, fmt::format("the bit of {} is {}, outside 0 to {}", what, r.bit.text, max_bit)));
    } else if (r.address.value <= max_address) {
      if (const SourceRange* first =
              bits.check(fmt::format("{} {}", r.address.value, r.bit.value), r.bit.range)) {
        report_again(
            diagnostics, r.bit.range,
            fmt::format("bit {} at address {} is used twice: {} shares it", r.bit.text, r.address.text, what),
            *first, "the first channel on it is here");
      }
    }
    task.io_channels.push_back(IoRecord{r.output, r.channel, r.device, to_int(r.address.value),
                                        r.address.range, to_int(r.bit.value), r.bit.range, r.range});
  }
}

// docs/definitions.md, "Compound sensors": the lines of one compound sensor gathered in order, its
// name not a sensor's or an actuator's, each attribute once, its correction a pair of 3-vectors, and
// its extension lines checked as a sensor's (no `free`: a compound reads its parts).
void build_compounds(const RawDefinitions& raw, const std::vector<DefinitionName>& sensor_names,
                     const std::vector<DefinitionName>& actuator_names, InstalledTaskRecord& task,
                     std::vector<Diagnostic>& diagnostics) {
  std::map<std::string, std::size_t> by_key;  // into task.compounds
  std::vector<RawSensor> extension_holders;   // per compound: its attribute names and extension lines
  for (const RawCompound& r : raw.compounds) {
    if (!r.complete) continue;
    auto [found, inserted] = by_key.emplace(r.sensor.key, task.compounds.size());
    if (inserted) {
      if (const DefinitionName* sensor = find(sensor_names, r.sensor.key)) {
        report_again(diagnostics, r.sensor.range,
                     fmt::format("compound sensor `{}` has the name of a sensor", r.sensor.spelling),
                     sensor->range, "the sensor is described here");
      } else if (const DefinitionName* actuator = find(actuator_names, r.sensor.key)) {
        report_again(diagnostics, r.sensor.range,
                     fmt::format("compound sensor `{}` has the name of an actuator", r.sensor.spelling),
                     actuator->range, "the actuator is described here");
      }
      task.compounds.push_back(CompoundRecord{r.sensor, {}, {}, {}, {}, {}});
      extension_holders.emplace_back();
      extension_holders.back().name = r.sensor;
    }
    CompoundRecord& compound = task.compounds[found->second];
    RawSensor& holder = extension_holders[found->second];
    if (const DefinitionName* first = find(holder.attribute_names, r.attribute.key)) {
      report_again(diagnostics, r.attribute.range,
                   fmt::format("compound sensor `{}` defines attribute `{}` twice", compound.name.spelling,
                               r.attribute.spelling),
                   first->range, "the first is here");
      continue;
    }
    holder.attribute_names.push_back(r.attribute);
    const std::string what =
        fmt::format("the correction of `{} OF {}`", r.attribute.spelling, r.sensor.spelling);
    CompoundAttributeRecord attribute;
    attribute.name = r.attribute;
    attribute.expression_text = r.expression;
    attribute.expression_range = r.expression_range;
    attribute.translation = vector3(r.vectors.at(0), "the translation of " + what, diagnostics);
    attribute.rotation_axis = vector3(r.vectors.at(1), "the rotation axis of " + what, diagnostics);
    attribute.range = r.range;
    compound.attributes.push_back(std::move(attribute));
    for (const SizeFunctionRecord& line : r.size_functions) holder.size_functions.push_back(line);
    for (const RangeRecord& line : r.ranges) holder.ranges.push_back(line);
    for (const MetRecord& line : r.met_bands) holder.met_bands.push_back(line);
    for (const MaskRecord& line : r.masks) holder.masks.push_back(line);
    for (const FreeReadingRecord& line : r.free_readings) {
      diagnostics.push_back(make_error(
          line.range, fmt::format("compound sensor `{}` reads its parts: give the free-space reading to the "
                                  "part's attribute, not to `{}`",
                                  r.sensor.spelling, line.attribute.spelling)));
    }
  }
  for (std::size_t i = 0; i < task.compounds.size(); ++i) {
    SensorRecord checked;
    check_extension_lines(extension_holders[i], checked, diagnostics);
    task.compounds[i].size_functions = std::move(checked.size_functions);
    task.compounds[i].ranges = std::move(checked.ranges);
    task.compounds[i].met_bands = std::move(checked.met_bands);
    task.compounds[i].masks = std::move(checked.masks);
  }
}

}  // namespace

SensorRecord build_sensor(const RawSensor& raw, bool in_installed_task,
                          std::vector<Diagnostic>& diagnostics) {
  SensorRecord sensor;
  sensor.name = raw.name;
  sensor.range = raw.range;
  const std::string& name = raw.name.spelling;

  if (in_installed_task && raw.kind_word) {
    sensor.kind_range = raw.kind_word->range;
    if (raw.kind_word->key == "static") {
      sensor.kind = SensorKind::static_sensor;
    } else if (raw.kind_word->key == "dynamic") {
      sensor.kind = SensorKind::dynamic_sensor;
    } else {
      diagnostics.push_back(make_error(
          raw.kind_word->range, fmt::format("expected `static` or `dynamic` for sensor `{}`, found `{}`",
                                            name, raw.kind_word->spelling)));
    }
  }

  check_address(raw.address, fmt::format("sensor `{}`", name), diagnostics);
  sensor.address = to_int(raw.address.value);
  sensor.address_range = raw.address.range;
  if (raw.activation.value > INT_MAX) {
    diagnostics.push_back(make_error(
        raw.activation.range, fmt::format("the activation number of sensor `{}` is {}, above the largest, {}",
                                          name, raw.activation.text, INT_MAX)));
  }
  sensor.activation = to_int(raw.activation.value);
  sensor.attribute_count = to_int(raw.attribute_count.value);

  // files.md: the attribute count must equal the number of names and of corrections.
  const long long count = raw.attribute_count.value;
  const std::vector<DefinitionName>& names = raw.attribute_names;
  if (static_cast<long long>(names.size()) != count) {
    diagnostics.push_back(make_error(raw.attribute_count.range,
                                     fmt::format("sensor `{}` declares {} but names {}", name,
                                                 plural(raw.attribute_count, "attribute"), names.size())));
  }
  FirstSeen attribute_names;
  for (const DefinitionName& attribute : names) {
    if (const SourceRange* first = attribute_names.check(attribute.key, attribute.range)) {
      report_again(diagnostics, attribute.range,
                   fmt::format("sensor `{}` names attribute `{}` twice", name, attribute.spelling), *first,
                   "the first is here");
    }
  }

  // The corrections are pairs of 3-vectors and the noise a 6-vector after them. An even number
  // of vectors ending in a 3-vector is read as corrections with the noise left out.
  const std::vector<RawVector>& vectors = raw.vectors;
  const bool noise_missing = !vectors.empty() && vectors.size() % 2 == 0 && vectors.back().values.size() == 3;
  const std::size_t correction_vectors =
      noise_missing || vectors.empty() ? vectors.size() : vectors.size() - 1;
  if (noise_missing) {
    SourceRange after = vectors.back().range;
    after.begin = after.end;
    diagnostics.push_back(make_error(
        after,
        fmt::format("expected the measurement noise of sensor `{}` (6 numbers in parentheses) after its "
                    "corrections",
                    name)));
  } else if (!vectors.empty()) {
    sensor.noise =
        vector6(vectors.back(), fmt::format("the measurement noise of sensor `{}`", name), diagnostics);
  }
  const auto correction = [&](std::size_t i) {
    return i < names.size() ? fmt::format("the correction of attribute `{}`", names[i].spelling)
                            : fmt::format("correction {} of sensor `{}`", i + 1, name);
  };
  const std::size_t pairs = correction_vectors / 2;
  const bool lone = correction_vectors % 2 == 1;
  if (lone) {
    diagnostics.push_back(make_error(vectors[correction_vectors - 1].range,
                                     fmt::format("{} has a translation but no rotation axis: a correction is "
                                                 "`(translation), (rotation axis)`",
                                                 correction(pairs))));
  }
  const std::size_t given = pairs + (lone ? 1 : 0);
  if (static_cast<long long>(given) != count) {
    diagnostics.push_back(make_error(
        raw.attribute_count.range,
        fmt::format("sensor `{}` declares {} but gives {}", name, plural(raw.attribute_count, "attribute"),
                    plural({std::to_string(given), static_cast<long long>(given), {}}, "correction"))));
  }
  for (std::size_t i = 0; i < pairs; ++i) {
    const RawVector& p = vectors[2 * i];
    const RawVector& q = vectors[2 * i + 1];
    AttributeRecord attribute;
    attribute.translation = vector3(p, "the translation of " + correction(i), diagnostics);
    attribute.rotation_axis = vector3(q, "the rotation axis of " + correction(i), diagnostics);
    attribute.range = p.range;
    attribute.range.end = q.range.end;
    if (i < names.size()) {
      attribute.name = names[i];
      sensor.attributes.push_back(std::move(attribute));
    }
  }

  check_extension_lines(raw, sensor, diagnostics);
  return sensor;
}

ActuatorRecord build_actuator(const RawActuator& raw, std::vector<Diagnostic>& diagnostics) {
  check_address(raw.address, fmt::format("actuator `{}`", raw.name.spelling), diagnostics);
  ActuatorRecord actuator{
      raw.name, to_int(raw.address.value), raw.address.range, raw.resolution, raw.repeatability, raw.range,
      {}};
  // docs/definitions.md, "Reach": one line an axis, x, y or z, its low end at most its high end.
  FirstSeen axes;
  for (const ReachRecord& reach : raw.reach) {
    if (reach.axis.key != "x" && reach.axis.key != "y" && reach.axis.key != "z") {
      diagnostics.push_back(make_error(
          reach.axis.range, fmt::format("the reach of actuator `{}` is given in `x`, `y` or `z`, not `{}`",
                                        raw.name.spelling, reach.axis.spelling)));
      continue;
    }
    if (const SourceRange* first = axes.check(reach.axis.key, reach.range)) {
      report_again(
          diagnostics, reach.range,
          fmt::format("actuator `{}` has a second reach in {}", raw.name.spelling, reach.axis.spelling),
          *first, "the first is here");
      continue;
    }
    if (reach.low > reach.high) {
      diagnostics.push_back(make_error(
          reach.range, fmt::format("the reach of actuator `{}` in {} is empty: its low end {} is above its "
                                   "high end {}",
                                   raw.name.spelling, reach.axis.spelling, reach.low, reach.high)));
      continue;
    }
    actuator.reach.push_back(reach);
  }
  return actuator;
}

InstalledTaskRecord build_installed_task(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics) {
  InstalledTaskRecord task;

  // Names for lookups include devices a syntax error cut short: their names were read.
  std::vector<DefinitionName> sensor_names;
  std::vector<DefinitionName> actuator_names;
  for (const RawSensor& r : raw.sensors) sensor_names.push_back(r.name);
  for (const RawActuator& r : raw.actuators) actuator_names.push_back(r.name);

  FirstSeen devices;  // sensors and actuators share one name space in a program's statements
  for (const RawSensor& r : raw.sensors) {
    if (!r.complete) continue;
    if (const SourceRange* first = devices.check(r.name.key, r.name.range)) {
      report_again(diagnostics, r.name.range, fmt::format("sensor `{}` is described twice", r.name.spelling),
                   *first, "the first description is here");
    }
    task.sensors.push_back(build_sensor(r, true, diagnostics));
  }
  if (raw.sensor_count && !raw.sensors_skipped &&
      raw.sensor_count->value != static_cast<long long>(raw.sensors.size())) {
    diagnostics.push_back(make_error(raw.sensor_count->range,
                                     fmt::format("the installed task declares {} but describes {}",
                                                 plural(*raw.sensor_count, "sensor"), raw.sensors.size())));
  }

  for (const RawActuator& r : raw.actuators) {
    if (!r.complete) continue;
    if (r.name.key == "world") {
      diagnostics.push_back(make_error(
          r.name.range,
          "an actuator may not be called `world`: relationship headers use it for the world frame"));
    }
    if (const SourceRange* first = devices.check(r.name.key, r.name.range)) {
      const bool is_sensor = find(sensor_names, r.name.key) != nullptr;
      report_again(diagnostics, r.name.range,
                   is_sensor ? fmt::format("actuator `{}` has the name of a sensor", r.name.spelling)
                             : fmt::format("actuator `{}` is described twice", r.name.spelling),
                   *first, is_sensor ? "the sensor is described here" : "the first description is here");
    }
    task.actuators.push_back(build_actuator(r, diagnostics));
  }
  if (raw.actuator_count && !raw.actuators_skipped &&
      raw.actuator_count->value != static_cast<long long>(raw.actuators.size())) {
    diagnostics.push_back(
        make_error(raw.actuator_count->range,
                   fmt::format("the installed task declares {} but describes {}",
                               plural(*raw.actuator_count, "actuator"), raw.actuators.size())));
  }

  const auto sensor_kind = [&](const std::string& key) {
    for (const SensorRecord& s : task.sensors) {
      if (s.name.key == key) return s.kind;
    }
    return SensorKind::unspecified;
  };
  FirstSeen blocks;
  for (const RawRelationship& r : raw.relationships) {
    if (!r.complete) continue;
    RelationshipRecord relationship;
    relationship.first = r.first;
    relationship.second = r.second;
    relationship.to_world = r.first.key == "world";
    for (std::size_t i = 0; i < 16 && i < r.numbers.size(); ++i)
      relationship.matrix[i / 4][i % 4] = r.numbers[i];
    relationship.header_range = r.header_range;
    relationship.matrix_range = r.matrix_range;
    const std::string header = r.first.spelling + " " + r.second.spelling;

    if (!relationship.to_world && !find(actuator_names, r.first.key)) {
      diagnostics.push_back(make_error(
          r.first.range, fmt::format("unknown actuator `{}` in relationship header `{}` (the actuators: "
                                     "{})",
                                     r.first.spelling, header, spellings(actuator_names))));
    }
    if (!find(sensor_names, r.second.key)) {
      diagnostics.push_back(make_error(
          r.second.range, fmt::format("unknown sensor `{}` in relationship header `{}` (the sensors: {})",
                                      r.second.spelling, header, spellings(sensor_names))));
    }
    // files.md: `ACTUATOR SENSOR` for a dynamic sensor, `world SENSOR` for a static one.
    const SensorKind kind = sensor_kind(r.second.key);
    if (relationship.to_world && kind == SensorKind::dynamic_sensor) {
      diagnostics.push_back(make_error(
          r.header_range,
          fmt::format("sensor `{0}` is dynamic: it relates to an actuator (`ACTUATOR {0}`), not to "
                      "`world`",
                      r.second.spelling)));
    } else if (!relationship.to_world && kind == SensorKind::static_sensor) {
      diagnostics.push_back(
          make_error(r.header_range,
                     fmt::format("sensor `{0}` is static: it relates to the world (`world {0}`), not to an "
                                 "actuator",
                                 r.second.spelling)));
    }
    if (const SourceRange* first = blocks.check(r.first.key + " " + r.second.key, r.header_range)) {
      report_again(diagnostics, r.header_range, fmt::format("a second relationship block for `{}`", header),
                   *first, "the first is here");
    }
    task.relationships.push_back(std::move(relationship));
  }

  build_io_channels(raw, sensor_names, actuator_names, task, diagnostics);
  build_compounds(raw, sensor_names, actuator_names, task, diagnostics);

  // A static sensor without its `world` block could never be used.
  if (!raw.relationships_skipped) {
    for (const SensorRecord& s : task.sensors) {
      if (s.kind != SensorKind::static_sensor) continue;
      const bool related =
          std::any_of(task.relationships.begin(), task.relationships.end(),
                      [&](const auto& r) { return r.to_world && r.second.key == s.name.key; });
      if (!related) {
        diagnostics.push_back(make_error(
            s.name.range,
            fmt::format("static sensor `{0}` has no `world {0}` relationship block", s.name.spelling)));
      }
    }
  }
  return task;
}

StateFileRecord build_state_file(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics) {
  StateFileRecord file;
  FirstSeen names;
  for (const RawState& r : raw.states) {
    if (!r.complete) continue;
    const std::string& name = r.name.spelling;
    if (const SourceRange* first = names.check(r.name.key, r.name.range)) {
      report_again(diagnostics, r.name.range, fmt::format("state `{}` is defined twice", name), *first,
                   "the first definition is here");
    }
    StateRecord state;
    state.name = r.name;
    state.departure =
        vector6(r.departure, fmt::format("the departure vector of state `{}`", name), diagnostics);
    state.system_noise =
        vector6(r.system_noise, fmt::format("the system noise vector of state `{}`", name), diagnostics);
    state.tolerance =
        vector6(r.tolerance, fmt::format("the tolerance vector of state `{}`", name), diagnostics);
    state.range = r.range;
    file.states.push_back(std::move(state));
  }
  return file;
}

PositionsFileRecord build_positions_file(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics) {
  PositionsFileRecord file;
  FirstSeen names;
  for (const RawPosition& r : raw.positions) {
    if (!r.complete) continue;
    if (const SourceRange* first = names.check(r.name.key, r.name.range)) {
      report_again(diagnostics, r.name.range, fmt::format("`{}` is given coordinates twice", r.name.spelling),
                   *first, "the first is here");
    }
    PositionRecord position;
    position.name = r.name;
    position.pose = vector6(r.pose, fmt::format("the pose of `{}`", r.name.spelling), diagnostics);
    position.range = r.range;
    file.positions.push_back(std::move(position));
  }
  return file;
}

}  // namespace slp
