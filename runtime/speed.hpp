#pragma once
// Sensitivity, confidence, normalised velocity and fine-motion speed (model.md §3).

#include "runtime/correction.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// F_i = 1 / (1 + A_i) from the tolerance A (mm, degrees).
Vector6 sensitivity(const Vector6& tolerance);
// A_i = (1 − F_i) / F_i.
Vector6 tolerance_from_sensitivity(const Vector6& sensitivity);
// T_i = 1 / (1 + P_i) from the error covariance of the state's most recently used pair; a state
// never servoed has confidence 1 (call with P = 0).
Vector6 confidence(const Vector6& covariance);
// N_i = (1 − F_i) · T_i, each in [0, 1].
Vector6 normalised_velocity(const Vector6& sensitivity, const Vector6& confidence);
// s = 100 · |N ⊙ d| / |d| percent, clamped to [1, 100]. A zero departure has no fine phase
// (model.md §4); its speed is 100.
double fine_motion_speed(const Vector6& normalised_velocity, const Correction& departure);

}  // namespace slp
