#pragma once
// Compound sensors (thesis §8.2.2; docs/definitions.md, "Compound sensors"; docs/model.md,
// "Compound sensors"): a sensor whose attributes are sums of other sensors' attributes with constant
// factors, read from one reading of each part and used in exactly the same way as a simple sensor.
// The engine, the evaluator and the simulated cell compute it here; no slave ever sees it.

#include <cstddef>
#include <functional>

#include "runtime/device.hpp"
#include "runtime/named_table.hpp"
#include "runtime/sensor.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// The move per sensor unit of an attribute at zero error (mm or degrees per unit): the slope of its
// size function through 0, (size(1) − size(−1)) / 2, exact for a linear one (model.md §2.2).
double size_slope(const Sensor& sensor, std::size_t attribute);

// docs/model.md, "Compound sensors": the measurement noise of `compound` (its frame, mm² and deg²)
// from its parts' noises (`part_noise(slot)`, each in its part's frame). Each part's noise is read
// by its attributes as the simulated cell reads it, one draw a reading projected on each attribute's
// axis, so two attributes of one part are correlated through the components both look along, and
// parts are independent. A compound attribute reads Σ fᵢ rᵢ with rᵢ's noise −axisᵢ·n/sᵢ (sᵢ its
// slope), so its variance in its units is Σ_parts Σ_k w_k² σ_k² with w = Σ_{i of the part} fᵢ
// axisᵢ/sᵢ, plus Σ fᵢ²/12 for the rounding of ranged parts; times its own slope² it is the variance
// v of its move along its axis e. The compound's noise vector puts v on e's components as
// v·e_k²/Σe⁴ (so that Σ e_k² noise_k = v, as the servo's channel reads it); where two of its
// attributes share a component, the larger. The correlation of two compound attributes is not kept
// (a sensor's noise is diagonal in its frame).
Vector6 compound_noise(const Sensor& compound, const NamedTable<Sensor>& sensors,
                       const std::function<Vector6(std::size_t)>& part_noise);

// The reading of `compound` from its parts' replies (`part_reply(slot)`, each already checked for its
// terminator and count): every part attribute it uses is checked against the part's range first (a
// part out of range is the part's range fault, model.md §11), then each attribute is its formula.
template <class PartReply>
void combine_reading(const Sensor& compound, const NamedTable<Sensor>& sensors, PartReply&& part_reply,
                     SensorReply& out) {
  out = SensorReply{};
  out.count = compound.attributes().size();
  for (std::size_t i = 0; i < out.count; ++i) {
    const CompoundFormula& formula = compound.formulas()[i];
    double value = formula.constant;
    for (const CompoundTerm& term : formula.terms) {
      const Sensor& part = sensors.at(term.part);
      const double reading = part_reply(term.part).values[term.attribute];
      const Attribute& a = part.attribute(term.attribute);
      if (a.range) {
        check_reading_range(SensorIdentity{part.name(), part.address(), part.activation()}, a.name, reading,
                            a.range->low, a.range->high);
      }
      value += term.factor * reading;
    }
    out.values[i] = value;
  }
}

}  // namespace slp
