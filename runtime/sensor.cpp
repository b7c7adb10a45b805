#include "runtime/sensor.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "names/names.hpp"
#include "runtime/definition_error.hpp"
#include "runtime/named_table.hpp"

namespace slp {
namespace {

// How far from 1 the length of a unit direction or axis may be (the files give 3 decimals).
constexpr double unit_length_tolerance = 1e-3;

std::string vector_text(const Eigen::Vector3d& v) { return fmt::format("({}, {}, {})", v.x(), v.y(), v.z()); }

void check_address(const std::string& sensor, int address) {
  if (address < 0 || address > 255) {
    throw DefinitionError(DefinitionKind::sensor, sensor,
                          fmt::format("sensor `{}`: bus address {} is outside 0 to 255", sensor, address));
  }
}

void check_correction(const std::string& sensor, const std::string& attribute, const AttributeCorrection& c) {
  const auto fail = [&](const std::string& what) {
    throw DefinitionError(DefinitionKind::attribute, attribute,
                          fmt::format("attribute `{}` of sensor `{}`: {}", attribute, sensor, what), sensor);
  };
  if (!c.p.allFinite() || !c.q.allFinite()) fail("the correction has a component that is not a number");
  const bool turns = c.q != Eigen::Vector3d::Zero();
  if (turns && std::abs(c.q.norm() - 1.0) > unit_length_tolerance) {
    fail(fmt::format("the rotation axis {} has length {:.4g}; it must be a unit vector", vector_text(c.q),
                     c.q.norm()));
  }
  if (!turns && c.p != Eigen::Vector3d::Zero() && std::abs(c.p.norm() - 1.0) > unit_length_tolerance) {
    fail(fmt::format("the translation direction {} has length {:.4g}; it must be a unit vector",
                     vector_text(c.p), c.p.norm()));
  }
}

}  // namespace

std::string_view to_string(SensorMounting mounting) {
  return mounting == SensorMounting::static_sensor ? "static" : "dynamic";
}

Sensor::Sensor(std::string name, SensorMounting mounting, int address, int activation,
               std::size_t attribute_count, const std::vector<std::string>& attribute_names,
               const std::vector<AttributeCorrection>& corrections, const Vector6& noise)
    : name_(std::move(name)), mounting_(mounting), address_(address), activation_(activation), noise_(noise) {
  check_address(name_, address);
  if (activation < 0) {
    throw DefinitionError(DefinitionKind::sensor, name_,
                          fmt::format("sensor `{}`: activation number {} is negative", name_, activation));
  }
  if (attribute_names.size() != attribute_count) {
    throw DefinitionError(
        DefinitionKind::sensor, name_,
        fmt::format("sensor `{}`: attribute count {} does not match the {} attribute names given", name_,
                    attribute_count, attribute_names.size()));
  }
  if (corrections.size() != attribute_count) {
    throw DefinitionError(
        DefinitionKind::sensor, name_,
        fmt::format("sensor `{}`: attribute count {} does not match the {} corrections given", name_,
                    attribute_count, corrections.size()));
  }
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(noise[i] >= 0.0)) {
      throw DefinitionError(
          DefinitionKind::sensor, name_,
          fmt::format("sensor `{}`: noise variance of component {} is {}; a variance cannot be "
                      "negative",
                      name_, component_names[i], noise[i]));
    }
  }
  for (std::size_t i = 0; i < attribute_count; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (same_name(attribute_names[j], attribute_names[i])) {
        throw DefinitionError(DefinitionKind::attribute, attribute_names[i],
                              fmt::format("sensor `{}`: attribute `{}` is defined twice (first as `{}`)",
                                          name_, attribute_names[i], attribute_names[j]),
                              name_);
      }
    }
    check_correction(name_, attribute_names[i], corrections[i]);
    attributes_.push_back(Attribute{attribute_names[i],
                                    corrections[i],
                                    {},
                                    std::nullopt,
                                    0.0,
                                    std::nullopt,
                                    std::nullopt,
                                    std::nullopt,
                                    {}});
  }
}

Sensor Sensor::compound(std::string name, SensorMounting mounting,
                        const std::vector<std::string>& attribute_names,
                        const std::vector<AttributeCorrection>& corrections,
                        std::vector<CompoundFormula> formulas, const Vector6& noise) {
  Sensor sensor(std::move(name), mounting, 0, 0, attribute_names.size(), attribute_names, corrections, noise);
  if (formulas.size() != attribute_names.size()) {
    throw DefinitionError(DefinitionKind::sensor, sensor.name_,
                          fmt::format("compound sensor `{}`: {} attributes but {} formulas", sensor.name_,
                                      attribute_names.size(), formulas.size()));
  }
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    if (formulas[i].terms.empty()) {
      throw DefinitionError(DefinitionKind::attribute, attribute_names[i],
                            fmt::format("compound attribute `{}` of `{}` reads no sensor: it is a constant",
                                        attribute_names[i], sensor.name_),
                            sensor.name_);
    }
    for (const CompoundTerm& term : formulas[i].terms) {
      if (std::find(sensor.parts_.begin(), sensor.parts_.end(), term.part) == sensor.parts_.end())
        sensor.parts_.push_back(term.part);
    }
  }
  sensor.address_ = -1;
  sensor.activation_ = -1;
  sensor.formulas_ = std::move(formulas);
  return sensor;
}

std::optional<std::size_t> Sensor::attribute_index(std::string_view attribute) const {
  for (std::size_t i = 0; i < attributes_.size(); ++i) {
    if (same_name(attributes_[i].name, attribute)) return i;
  }
  return std::nullopt;
}

Attribute& Sensor::find_attribute(std::string_view attribute) {
  if (const auto index = attribute_index(attribute)) return attributes_[*index];
  throw DefinitionError(DefinitionKind::attribute, std::string(attribute),
                        fmt::format("sensor `{}` has no attribute `{}`", name_, attribute), name_);
}

void Sensor::set_size_function(SizeFunction size, std::string text) {
  size_ = std::move(size);
  size_text_ = std::move(text);
}

void Sensor::set_size_function(std::string_view attribute, SizeFunction size, std::string text) {
  Attribute& a = find_attribute(attribute);
  a.size = std::move(size);
  a.size_text = std::move(text);
}

void Sensor::set_range(std::string_view attribute, double low, double high) {
  Attribute& a = find_attribute(attribute);
  if (!(low <= high)) {
    throw DefinitionError(DefinitionKind::attribute, a.name,
                          fmt::format("attribute `{}` of sensor `{}`: range {} to {} is empty; the low end "
                                      "must not exceed the high end",
                                      a.name, name_, low, high),
                          name_);
  }
  a.range = ReadingRange{low, high};
}

void Sensor::set_met_band(std::string_view attribute, double band) {
  Attribute& a = find_attribute(attribute);
  if (!(band >= 0.0)) {
    throw DefinitionError(
        DefinitionKind::attribute, a.name,
        fmt::format("attribute `{}` of sensor `{}`: met band {} is negative", a.name, name_, band), name_);
  }
  a.met_band = band;
}

void Sensor::set_gate(std::string_view attribute, double probability) {
  Attribute& a = find_attribute(attribute);
  if (!(probability > 0.0 && probability < 1.0)) {
    throw DefinitionError(DefinitionKind::attribute, a.name,
                          fmt::format("attribute `{}` of sensor `{}`: the gate {} is not a probability more "
                                      "than 0 and less than 1",
                                      a.name, name_, probability),
                          name_);
  }
  a.gate = probability;
}

void Sensor::set_mask(std::string_view attribute, const Vector6& mask) {
  Attribute& a = find_attribute(attribute);
  bool any = false;
  for (int i = 0; i < 6; ++i) {
    if (mask[i] != 0.0 && mask[i] != 1.0) {
      throw DefinitionError(DefinitionKind::attribute, a.name,
                            fmt::format("attribute `{}` of sensor `{}`: a mask is 1 or 0 in each component, "
                                        "not {} in {}",
                                        a.name, name_, mask[i], component_names[static_cast<std::size_t>(i)]),
                            name_);
    }
    any = any || mask[i] == 1.0;
  }
  if (!any) {
    throw DefinitionError(
        DefinitionKind::attribute, a.name,
        fmt::format("attribute `{}` of sensor `{}`: the mask lets it correct no component", a.name, name_),
        name_);
  }
  a.mask = mask;
}

void Sensor::set_free_reading(std::string_view attribute, double value) {
  Attribute& a = find_attribute(attribute);
  if (a.range && !(value >= a.range->low && value <= a.range->high)) {
    throw DefinitionError(
        DefinitionKind::attribute, a.name,
        fmt::format("attribute `{}` of sensor `{}`: the free-space reading {} is outside its "
                    "range {} to {}",
                    a.name, name_, value, a.range->low, a.range->high),
        name_);
  }
  a.free_reading = value;
}

void Sensor::set_noise(const Vector6& noise) {
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(noise[i] >= 0.0)) {
      throw DefinitionError(DefinitionKind::sensor, name_,
                            fmt::format("sensor `{}`: noise variance of component {} is {}; a variance "
                                        "cannot be negative",
                                        name_, component_names[i], noise[i]));
    }
  }
  noise_ = noise;
}

double Sensor::size(std::size_t attribute, double error) const {
  const Attribute& a = attributes_[attribute];
  if (a.size) return a.size(error);
  if (size_) return size_(error);
  return error;
}

}  // namespace slp
