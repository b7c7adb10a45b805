#include "runtime/sensor.hpp"

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/definition_error.hpp"

namespace slp {
namespace {

const std::vector<AttributeCorrection> two_translations = {
    {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}, {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}};

Sensor areacam(const Vector6& noise = Vector6{0.1, 0.1, 0, 0, 0, 0}) {
  return Sensor("areacam", SensorMounting::static_sensor, 100, 20, 2, {"xcofg", "ycofg"}, two_translations,
                noise);
}

}  // namespace

TEST_CASE("a sensor keeps its attributes in order, looked up ignoring case", "[sensor]") {
  const Sensor camera = test::layup_camera();
  REQUIRE(camera.attributes().size() == 2);
  CHECK(camera.attributes()[1].name == "wtob");
  CHECK(camera.attribute_index("BTOW") == 0u);
  CHECK(camera.attribute_index("WtoB") == 1u);
  CHECK_FALSE(camera.attribute_index("angle").has_value());
  CHECK(camera.attribute(0).range->high == 255);
  CHECK(to_string(camera.mounting()) == "dynamic");
}

TEST_CASE("the size function is the attribute's, else the sensor's, else the identity", "[sensor]") {
  Sensor s = areacam();
  CHECK(s.size(0, 7.0) == 7.0);
  s.set_size_function([](double e) { return e / 10; });
  CHECK(s.size(0, 7.0) == Approx(0.7));
  s.set_size_function("ycofg", [](double e) { return -2 * e; });
  CHECK(s.size(1, 7.0) == -14.0);
  CHECK(s.size(0, -7.0) == Approx(-0.7));
}

TEST_CASE("an attribute count that disagrees with the names is rejected", "[sensor]") {
  try {
    Sensor("areacam", SensorMounting::static_sensor, 100, 20, 3, {"xcofg", "ycofg"}, two_translations,
           Vector6::Zero());
    FAIL("no error");
  } catch (const DefinitionError& e) {
    CHECK(std::string(e.what()) ==
          "sensor `areacam`: attribute count 3 does not match the 2 attribute names given");
    CHECK(e.kind() == DefinitionKind::sensor);
    CHECK(e.name() == "areacam");
  }
}

TEST_CASE("an attribute count that disagrees with the corrections is rejected", "[sensor]") {
  CHECK_THROWS_WITH(Sensor("areacam", SensorMounting::static_sensor, 100, 20, 2, {"xcofg", "ycofg"},
                           {two_translations[0]}, Vector6::Zero()),
                    "sensor `areacam`: attribute count 2 does not match the 1 corrections given");
}

TEST_CASE("a negative noise variance is rejected naming the component", "[sensor]") {
  CHECK_THROWS_WITH(areacam(Vector6{0.1, -0.1, 0, 0, 0, 0}),
                    "sensor `areacam`: noise variance of component y is -0.1; a variance cannot be negative");
}

TEST_CASE("a bus address outside 0 to 255 is rejected", "[sensor]") {
  CHECK_THROWS_WITH(Sensor("areacam", SensorMounting::static_sensor, 300, 20, 2, {"xcofg", "ycofg"},
                           two_translations, Vector6::Zero()),
                    "sensor `areacam`: bus address 300 is outside 0 to 255");
}

TEST_CASE("a duplicate attribute name is rejected as an attribute of the sensor", "[sensor]") {
  try {
    Sensor("areacam", SensorMounting::static_sensor, 100, 20, 2, {"xcofg", "XCOFG"}, two_translations,
           Vector6::Zero());
    FAIL("no error");
  } catch (const DefinitionError& e) {
    CHECK(std::string(e.what()) == "sensor `areacam`: attribute `XCOFG` is defined twice (first as `xcofg`)");
    CHECK(e.kind() == DefinitionKind::attribute);
    CHECK(e.name() == "XCOFG");
    CHECK(e.owner() == "areacam");
  }
}

TEST_CASE("a correction direction or axis that is not a unit vector is rejected", "[sensor]") {
  CHECK_THROWS_WITH(
      Sensor("tilt", SensorMounting::dynamic_sensor, 1, 1, 1, {"angle"},
             {{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 2, 0)}}, Vector6::Zero()),
      "attribute `angle` of sensor `tilt`: the rotation axis (0, 2, 0) has length 2; it must be a unit "
      "vector");
  CHECK_THROWS_WITH(
      Sensor("edge", SensorMounting::dynamic_sensor, 1, 1, 1, {"pos"},
             {{Eigen::Vector3d(1, 1, 0), Eigen::Vector3d::Zero()}}, Vector6::Zero()),
      "attribute `pos` of sensor `edge`: the translation direction (1, 1, 0) has length 1.414; it "
      "must be a unit vector");
  // A turn about an axis through a point: p is a point, any length.
  CHECK_NOTHROW(Sensor("pivot", SensorMounting::dynamic_sensor, 1, 1, 1, {"angle"},
                       {{Eigen::Vector3d(0, 0, 15), Eigen::Vector3d(1, 0, 0)}}, Vector6::Zero()));
}

TEST_CASE("extension lines naming an unknown attribute or an empty range are rejected", "[sensor]") {
  Sensor s = areacam();
  CHECK_THROWS_WITH(s.set_range("zcofg", 0, 1), "sensor `areacam` has no attribute `zcofg`");
  CHECK_THROWS_WITH(
      s.set_range("xcofg", 5, 1),
      "attribute `xcofg` of sensor `areacam`: range 5 to 1 is empty; the low end must not exceed the "
      "high end");
  CHECK_THROWS_WITH(s.set_met_band("xcofg", -0.5),
                    "attribute `xcofg` of sensor `areacam`: met band -0.5 is negative");
  s.set_met_band("XCOFG", 0.5);
  CHECK(s.attribute(0).met_band == 0.5);
}

}  // namespace slp
