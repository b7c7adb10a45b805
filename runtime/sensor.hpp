#pragma once
// A sensor of the cell and its attributes (concepts.md, files.md "Sensor file").

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "runtime/vector6.hpp"

namespace slp {

// Turns an attribute error (sensor units) into a move size (mm or degrees), keeping its sign.
using SizeFunction = std::function<double(double)>;

// The correction `(p), (q)` of an attribute, sensor frame (files.md): q = 0: move along the unit
// vector p; p = 0: turn about the unit axis q through the sensor origin; both non-zero: turn about
// the axis q through the point p (mm); both zero: the attribute gives no correction.
struct AttributeCorrection {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // unit direction, or a point in mm
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  // unit rotation axis
};

// A permitted reading range, sensor units, bounds included.
struct ReadingRange {
  double low = 0.0;
  double high = 0.0;
};

struct Attribute {
  std::string name;
  AttributeCorrection correction;
  SizeFunction size;                  // empty: the sensor's size function
  std::optional<ReadingRange> range;  // none: any reading is permitted
  double met_band = 0.0;              // sensor units: |error| <= met_band counts as achieved (model.md §5)
  // What it reads in free space, away from its part (the simulated cell's, simulation.md); none:
  // the middle of its range, centred on the part.
  std::optional<double> free_reading;
  // The `gate ...` extension line: in a fused servo a reading further from the other sensors'
  // than the χ²₁ quantile of this probability is rejected (docs/model.md, "Several sensors on one
  // state"); none: no gate.
  std::optional<double> gate;
  // The `mask ...` extension line: 1 in each world component (x y z o a t, the frame of the state's
  // pose) the attribute may correct, 0 in the others (docs/definitions.md, "Extension lines"); none:
  // every component. world_correction.hpp's masked() applies it.
  std::optional<Vector6> mask;
  std::string size_text;  // its `size` line's expression as written, for people (`slp config`); empty: none
};

// One term of a compound attribute (docs/definitions.md, "Compound sensors"): `factor` times
// attribute `attribute` of the simple sensor at `part` (its slot in the installed task's sensors).
struct CompoundTerm {
  std::size_t part = 0;
  std::size_t attribute = 0;
  double factor = 1.0;
};

// A compound attribute's reading: Σ factor · part reading + constant, over simple sensors' attributes
// only (a compound of compounds is expanded when it is built), one term per part attribute.
struct CompoundFormula {
  std::vector<CompoundTerm> terms;
  double constant = 0.0;
};

enum class SensorMounting {
  static_sensor,   // fixed in the world: related by a `world SENSOR` block
  dynamic_sensor,  // rides on an actuator: related by `ACTUATOR SENSOR` blocks
};

std::string_view to_string(SensorMounting mounting);  // "static" or "dynamic"

// A validated sensor definition. The constructor and the setters throw DefinitionError naming
// the sensor (or attribute) and the offending value.
class Sensor {
 public:
  // `attribute_count` is the count the definition declares; it must equal the number of names
  // and of corrections. `noise` is the measurement-noise variance in the sensor frame (mm², deg²).
  Sensor(std::string name, SensorMounting mounting, int address, int activation, std::size_t attribute_count,
         const std::vector<std::string>& attribute_names, const std::vector<AttributeCorrection>& corrections,
         const Vector6& noise);

  // A compound sensor (thesis §8.2.2; docs/definitions.md, "Compound sensors"): no slave of its own
  // (address and activation -1), one formula per attribute, mounted as and in the frame of its
  // first part (`mounting`). `noise` is its derived measurement noise (compound_sensor.hpp).
  // Throws DefinitionError as the constructor above, and for a formula without terms.
  static Sensor compound(std::string name, SensorMounting mounting,
                         const std::vector<std::string>& attribute_names,
                         const std::vector<AttributeCorrection>& corrections,
                         std::vector<CompoundFormula> formulas, const Vector6& noise);

  // The `size ...` extension lines: for every attribute, or for one (which overrides the former).
  // `text`: the expression as written, for people (`slp config`).
  void set_size_function(SizeFunction size, std::string text = {});
  void set_size_function(std::string_view attribute, SizeFunction size, std::string text = {});
  // The `range ...` and `met ...` extension lines.
  void set_range(std::string_view attribute, double low, double high);
  void set_met_band(std::string_view attribute, double band);
  // The `free ...` extension line; within the attribute's range when it has one (set the range first).
  void set_free_reading(std::string_view attribute, double value);
  // The `gate ...` extension line: a probability more than 0 and less than 1.
  void set_gate(std::string_view attribute, double probability);
  // The `mask ...` extension line: 1 or 0 per world component, at least one 1.
  void set_mask(std::string_view attribute, const Vector6& mask);
  // A compound sensor's derived noise (compound_noise), set once its size lines are: not negative.
  void set_noise(const Vector6& noise);

  const std::string& name() const { return name_; }
  SensorMounting mounting() const { return mounting_; }
  bool is_static() const { return mounting_ == SensorMounting::static_sensor; }
  int address() const { return address_; }
  int activation() const { return activation_; }
  const std::vector<Attribute>& attributes() const { return attributes_; }
  const Attribute& attribute(std::size_t index) const { return attributes_.at(index); }
  // The index of an attribute by name (ignoring case), if it exists.
  std::optional<std::size_t> attribute_index(std::string_view attribute) const;
  const Vector6& noise() const { return noise_; }
  // Whether it is a compound sensor; its formulas by attribute (empty for a simple sensor) and its
  // parts' slots, each once, in the order its formulas first name them.
  bool is_compound() const { return !formulas_.empty(); }
  const std::vector<CompoundFormula>& formulas() const { return formulas_; }
  const std::vector<std::size_t>& parts() const { return parts_; }
  // The sensor-wide `size` line's expression as written; empty: none.
  const std::string& size_text() const { return size_text_; }

  // model.md §2.2: m = size(e), the attribute's function, else the sensor's, else the identity.
  double size(std::size_t attribute, double error) const;

  // Its place in the installed task's sensors (NamedTable::add sets it): what the engine keeps its
  // own state of the sensor by, so that no map is searched per reading.
  std::size_t slot() const { return slot_; }
  void set_slot(std::size_t slot) { slot_ = slot; }

 private:
  Attribute& find_attribute(std::string_view attribute);

  std::string name_;
  std::size_t slot_ = static_cast<std::size_t>(-1);
  SensorMounting mounting_;
  int address_;
  int activation_;
  std::vector<Attribute> attributes_;
  Vector6 noise_;
  std::vector<CompoundFormula> formulas_;
  std::vector<std::size_t> parts_;
  SizeFunction size_;
  std::string size_text_;
};

}  // namespace slp
