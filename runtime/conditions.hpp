#pragma once
// Several conditions in one servo (model.md §6): when their corrections are independent, and where
// their tolerance boxes meet when they are not. Pure functions on six-vectors, allocation-free.

#include <cstddef>
#include <span>

#include "runtime/vector6.hpp"

namespace slp {

// Whether the unit world corrections (size 1) of the conditions are pairwise orthogonal (their
// dot products vanish to 1e-9 of the product of their lengths): the conditions are then
// independent and move together by the sum of their weighted corrections.
bool pairwise_orthogonal(std::span<const Vector6> unit_corrections);

// The components a unit correction touches: 1 where |component| > 1e-9, else 0 (model.md §2, H).
Vector6 touched_components(const Vector6& unit_correction);

// The result of intersecting the tolerance boxes of non-orthogonal conditions.
struct BoxIntersection {
  bool meets = true;
  Vector6 centre = Vector6::Zero();  // the move to the centre of the intersection (when it meets)
  int component = -1;                // when not: the first component whose boxes do not meet,
  std::size_t lowest = 0;            // the condition asking for the least there
  std::size_t highest = 0;           // and the one asking for the most
  double spread = 0.0;               // max − min of what they ask for (mm or degrees)
};

// model.md §6, non-orthogonal case. `moves[n]` = K ⊙ cₙ is the move that would satisfy condition n
// alone (so Xₙ = X + moves[n]); `touched[n]` the components condition n constrains (1 or 0). In
// component i the boxes of half-width tolerance_i around the Xₙ of the conditions that constrain
// i meet iff max − min < 2 tolerance_i; the move goes to the centre (max + min) / 2 of their
// intersection (the midpoint for two conditions). A component no condition constrains is not
// moved. The spec's test over all conditions in every component is this test when the conditions
// share their components; restricting it to the conditions that constrain a component keeps a
// condition from vetoing motion along axes it cannot see.
BoxIntersection intersect_tolerance_boxes(std::span<const Vector6> moves, std::span<const Vector6> touched,
                                          const Vector6& tolerance);

}  // namespace slp
