#include "runtime/speed.hpp"

#include <array>

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("sensitivity from tolerance reproduces the reference table", "[speed]") {
  // reference-values.md, "Sensitivity from tolerance", to the digits shown.
  const std::array<double, 8> tolerance{0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};
  const std::array<double, 8> expected{1.0, 0.909, 0.833, 0.667, 0.5, 0.333, 0.167, 0.0909};
  const std::array<double, 8> half_digit{0, 5e-4, 5e-4, 5e-4, 0, 5e-4, 5e-4, 5e-5};
  for (std::size_t i = 0; i < tolerance.size(); ++i) {
    const Vector6 F = sensitivity(Vector6::Constant(tolerance[i]));
    INFO("tolerance " << tolerance[i]);
    CHECK(F[0] == Approx(expected[i]).margin(half_digit[i]));
    CHECK(tolerance_from_sensitivity(F)[0] == Approx(tolerance[i]).margin(1e-12));
  }
}

TEST_CASE("the lay-up START state's sensitivity", "[speed]") {
  const Vector6 F = sensitivity(Vector6{0.1, 1, 1, 1, 1, 1});
  CHECK(F[0] == Approx(0.909).margin(5e-4));
  for (int i = 1; i < 6; ++i) CHECK(F[i] == 0.5);
}

TEST_CASE("confidence is 1 / (1 + P) and 1 for a state never servoed", "[speed]") {
  CHECK(confidence(Vector6::Zero()) == Vector6::Ones());
  CHECK(confidence(Vector6::Constant(3))[2] == 0.25);
}

TEST_CASE("normalised velocity is (1 - F) T", "[speed]") {
  const Vector6 N = normalised_velocity(Vector6::Constant(0.5), Vector6::Constant(0.8));
  CHECK(N[0] == Approx(0.4));
}

TEST_CASE("fine-motion speed uses the component-wise product so signs cannot cancel", "[speed]") {
  const Vector6 N{0.8, 0.2, 0, 0, 0, 0};
  // Departure (3, -4): |N ⊙ d| = |(2.4, -0.8)| = 2.5298, |d| = 5.
  CHECK(fine_motion_speed(N, Correction(Vector6{3, -4, 0, 0, 0, 0})) ==
        Approx(100 * std::sqrt(2.4 * 2.4 + 0.64) / 5));
  // The plain dot product would give |2.4 - 0.8|; a departure along z, where N = 0, is clamped to 1 %.
  CHECK(fine_motion_speed(N, Correction(Vector6{0, 0, 20, 0, 0, 0})) == 1.0);
  CHECK(fine_motion_speed(Vector6::Ones(), Correction(Vector6{0, 0, 20, 0, 0, 0})) == 100.0);
  CHECK(fine_motion_speed(N, Correction()) == 100.0);
}

TEST_CASE("the START approach: tight tolerance in x, and confidence, slow it down", "[speed]") {
  // START: tolerance (0.1, 1, 1, 1, 1, 1), departure (0, 0, 20, 0, 0, 0).
  const Vector6 F = sensitivity(Vector6{0.1, 1, 1, 1, 1, 1});
  const Correction departure(Vector6{0, 0, 20, 0, 0, 0});
  CHECK(fine_motion_speed(normalised_velocity(F, confidence(Vector6::Zero())), departure) == Approx(50.0));
  CHECK(fine_motion_speed(normalised_velocity(F, confidence(Vector6::Constant(1))), departure) ==
        Approx(25.0));
}

}  // namespace slp
