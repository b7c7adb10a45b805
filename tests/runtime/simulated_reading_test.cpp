#include "runtime/simulated_reading.hpp"

#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

namespace slp {
namespace {

Attribute attribute_along(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return Attribute{
      "a", AttributeCorrection{p, q}, {}, std::nullopt, 0.0, std::nullopt, std::nullopt, std::nullopt, {}};
}

}  // namespace

TEST_CASE("no size function inverts as the identity", "[simulated_reading]") {
  const SizeInverse identity;
  CHECK(identity.is_linear());
  CHECK(identity(2.5) == 2.5);
  CHECK(SizeInverse(SizeFunction{})(-4.0) == -4.0);
}

TEST_CASE("a linear size function is inverted exactly without calling it again", "[simulated_reading]") {
  int calls = 0;
  const SizeInverse inverse([&calls](double error) {
    ++calls;
    return error / 10;
  });
  CHECK(inverse.is_linear());
  const int probing_calls = calls;
  CHECK(inverse(1.0) == 10.0);
  CHECK(inverse(-0.25) == -2.5);
  CHECK(inverse(0.0) == 0.0);
  CHECK(calls == probing_calls);

  const SizeInverse reversed([](double error) { return -2.0 * error; });  // a sensor wired backwards
  CHECK(reversed.is_linear());
  CHECK(reversed(3.0) == -1.5);
}

TEST_CASE("a nonlinear size function is inverted numerically", "[simulated_reading]") {
  const SizeFunction cubic = [](double e) { return e * e * e / 1000 + e / 100; };
  const SizeInverse inverse(cubic);
  CHECK_FALSE(inverse.is_linear());
  for (const double move : {0.0, 1e-6, 0.01, 0.37, 5.0, -2.0, 1234.5}) {
    const double error = inverse(move);
    CHECK(cubic(error) == Approx(move).margin(1e-12));
  }
  // Sign-keeping quadratic: steep at large errors, flat at 0.
  const SizeFunction quadratic = [](double e) { return e * std::abs(e) / 50; };
  const SizeInverse quadratic_inverse(quadratic);
  CHECK(quadratic_inverse(2.0) == Approx(10.0).epsilon(1e-12));
  CHECK(quadratic_inverse(-0.02) == Approx(-1.0).epsilon(1e-12));
  // Decreasing and nonlinear: the bracket is searched on both sides of 0.
  const SizeInverse decreasing([](double e) { return -(e + e * e * e); });
  CHECK(decreasing(10.0) == Approx(-2.0).epsilon(1e-12));
  // Affine (size(0) ≠ 0) is not linear through 0 but still inverts.
  const SizeInverse affine([](double e) { return e / 4 + 0.5; });
  CHECK_FALSE(affine.is_linear());
  CHECK(affine(1.0) == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("a linear-looking function that bends far out is not taken as linear", "[simulated_reading]") {
  const SizeInverse clipped([](double e) { return std::clamp(e, -500.0, 500.0) / 10; });
  CHECK_FALSE(clipped.is_linear());
  CHECK(clipped(3.0) == Approx(30.0).epsilon(1e-12));
  // 50 is the most the function gives: beyond it the error is out of reach and very large.
  CHECK(std::abs(clipped(60.0)) > 1e6);
}

TEST_CASE("an attribute sees its own component of the sensor-frame error", "[simulated_reading]") {
  const Correction error(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6));
  const SimulatedAttribute along_y(attribute_along(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()), {});
  CHECK(along_y.move_size(error) == 2.0);
  const SimulatedAttribute against_x(attribute_along(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d::Zero()), {});
  CHECK(against_x.move_size(error) == -1.0);
  const SimulatedAttribute about_z(attribute_along(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)), {});
  CHECK(about_z.turns());
  CHECK(about_z.move_size(error) == 6.0);
  // A turn about an axis through an offset point sees the turn, not the translation.
  const SimulatedAttribute offset_axis(attribute_along(Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(1, 0, 0)),
                                       {});
  CHECK(offset_axis.move_size(error) == 4.0);
  const SimulatedAttribute blind(attribute_along(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), {});
  CHECK(blind.move_size(error) == 0.0);
}

TEST_CASE("zero error reads as the set-point and a positive move reads below it", "[simulated_reading]") {
  const SimulatedAttribute btow(attribute_along(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()),
                                [](double e) { return e / 10; });
  CHECK(btow.reading(0.0, 128.0) == 128.0);
  CHECK(btow.reading(1.0, 128.0) == 118.0);
  CHECK(btow.reading(-0.5, 0.0) == 5.0);
}

TEST_CASE("a ranged attribute reads whole units and low - 1 outside its range", "[simulated_reading]") {
  Attribute definition = attribute_along(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero());
  definition.range = ReadingRange{1, 255};
  const SimulatedAttribute btow(definition, [](double e) { return e / 10; });
  CHECK(btow.reading(0.026, 128.0) == 128.0);  // 127.74
  CHECK(btow.reading(0.036, 128.0) == 128.0);  // 127.64 rounds up
  CHECK(btow.reading(0.06, 128.0) == 127.0);   // 127.4 rounds down
  CHECK(btow.reading(-12.7, 128.0) == 255.0);  // the edge of the range is in it
  CHECK(btow.reading(12.7, 128.0) == 1.0);
  CHECK(btow.reading(12.8, 128.0) == 0.0);   // 0 < 1: no edge in view
  CHECK(btow.reading(-12.8, 128.0) == 0.0);  // 256 > 255
}

}  // namespace slp
