#include "runtime/compound_sensor.hpp"

#include <algorithm>

namespace slp {
namespace {

// An attribute's axis as a six-vector: its translation direction in x y z, or its rotation axis in
// o a t; zero for an attribute that gives no correction.
Vector6 embedded_axis(const Attribute& a) {
  Vector6 e = Vector6::Zero();
  const AttributeCorrection& c = a.correction;
  if (c.q != Eigen::Vector3d::Zero()) {
    e.tail<3>() = c.q.normalized();
  } else if (c.p != Eigen::Vector3d::Zero()) {
    e.head<3>() = c.p.normalized();
  }
  return e;
}

}  // namespace

double size_slope(const Sensor& sensor, std::size_t attribute) {
  return (sensor.size(attribute, 1.0) - sensor.size(attribute, -1.0)) / 2.0;
}

Vector6 compound_noise(const Sensor& compound, const NamedTable<Sensor>& sensors,
                       const std::function<Vector6(std::size_t)>& part_noise) {
  Vector6 noise = Vector6::Zero();
  for (std::size_t i = 0; i < compound.attributes().size(); ++i) {
    const CompoundFormula& formula = compound.formulas()[i];
    double units_variance = 0.0;  // of the compound attribute's reading, its units²
    for (const std::size_t part_slot : compound.parts()) {
      const Sensor& part = sensors.at(part_slot);
      Vector6 w = Vector6::Zero();
      for (const CompoundTerm& term : formula.terms) {
        if (term.part != part_slot) continue;
        const double slope = size_slope(part, term.attribute);
        if (slope != 0.0) w += term.factor / slope * embedded_axis(part.attribute(term.attribute));
        if (part.attribute(term.attribute).range) units_variance += term.factor * term.factor / 12.0;
      }
      units_variance += w.cwiseProduct(w).dot(part_noise(part_slot));
    }
    const double slope = size_slope(compound, i);
    const double v = slope * slope * units_variance;  // mm² or deg² along the attribute's axis
    const Vector6 e = embedded_axis(compound.attribute(i));
    const Vector6 e2 = e.cwiseProduct(e);
    const double fourth = e2.squaredNorm();
    if (fourth == 0.0) continue;  // no correction: nothing to put the noise on
    noise = noise.cwiseMax(v / fourth * e2);
  }
  return noise;
}

}  // namespace slp
