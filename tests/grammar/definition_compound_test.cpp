// The compound lines of an installed task (docs/definitions.md, "Compound sensors"): what they
// give, and their errors positioned, all of a file in one go.
#include <string>

#include <catch2/catch.hpp>

#include "grammar/definition_parse.hpp"
#include "test_support.hpp"

namespace slp {
namespace {

// A cell of one dynamic sensor `camera` of two attributes on actuator `puma`.
const std::string cell_head =
    "1\ncamera\ndynamic\n83 10 2\nbtow\nwtob\n(1,0,0), (0,0,0)\n(-1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n"
    "1\npuma 80\n0.2 0.01\n0.1 0.005\n"
    "puma camera 1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 1\n";

DefinitionResult<InstalledTaskRecord> parse(const std::string& text) {
  return parse_installed_task(SourceFile("itask", text));
}

}  // namespace

TEST_CASE("compound lines give a compound sensor's attributes, corrections and extension lines") {
  const auto result = parse(cell_head +
                            "compound edges: width = btow OF camera - wtob OF camera   # the ply\n"
                            "(1, 0, 0), (0, 0, 0)\n"
                            "size width: error / 20\n"
                            "range width: -254 to 254\n"
                            "COMPOUND edges: middle = (btow OF camera + wtob OF camera) / 2\n"
                            "(0, 0, 0), (0, 0, 0)\n");
  INFO(test::listing_with_notes(result.diagnostics));
  REQUIRE(result.record);
  REQUIRE(result.record->compounds.size() == 1);
  const CompoundRecord& edges = result.record->compounds[0];
  CHECK(edges.name.spelling == "edges");
  REQUIRE(edges.attributes.size() == 2);
  CHECK(edges.attributes[0].name.spelling == "width");
  CHECK(edges.attributes[0].expression_text == "btow OF camera - wtob OF camera");
  CHECK(edges.attributes[0].expression_range.begin.line == 15);
  CHECK(edges.attributes[0].expression_range.begin.column == 25);
  CHECK(edges.attributes[0].translation.values == std::array<double, 3>{1, 0, 0});
  CHECK(edges.attributes[1].expression_text == "(btow OF camera + wtob OF camera) / 2");
  REQUIRE(edges.size_functions.size() == 1);
  CHECK(edges.size_functions[0].expression_text == "error / 20");
  REQUIRE(edges.ranges.size() == 1);
  CHECK(edges.ranges[0].low == -254);
  CHECK(result.record->sensors.size() == 1);  // not counted with the sensors
}

TEST_CASE("an actuator called `compound` still heads its relationship blocks") {
  const auto result = parse(
      "1\ncamera\ndynamic\n83 10 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n1\ncompound 80\n0.2 0.01\n0.1 "
      "0.005\n"
      "compound camera 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n");
  INFO(test::listing_with_notes(result.diagnostics));
  REQUIRE(result.record);
  CHECK(result.record->relationships.size() == 1);
  CHECK(result.record->compounds.empty());
}

TEST_CASE("bad compound lines are errors at their places, every one at once") {
  const auto result = parse(cell_head +
                            "compound edges: width = btow OF camera\n"  // line 16
                            "(1, 0, 0)\n"
                            "compound camera: v = btow OF camera\n"  // 17
                            "(1, 0, 0), (0, 0, 0)\n"
                            "compound puma: v = btow OF camera\n"  // 19
                            "(1, 0, 0), (0, 0, 0)\n"
                            "compound edges: g = btow OF camera\n"  // 21
                            "(1, 0, 0), (0, 0, 0)\n"
                            "free g: 3\n"  // 23
                            "range q: 1 to 2\n"
                            "compound edges: g = wtob OF camera\n"
                            "(1, 0, 0), (0, 0, 0)\n");
  CHECK_FALSE(result.record);
  const std::string listing = test::listing_with_notes(result.diagnostics);
  CHECK_THAT(listing,
             Catch::Contains("17:1: expected `(` to start the rotation axis of the correction of `width OF "
                             "edges`, found `compound`"));
  CHECK_THAT(listing, Catch::Contains("17:10: compound sensor `camera` has the name of a sensor"));
  CHECK_THAT(listing, Catch::Contains("19:10: compound sensor `puma` has the name of an actuator"));
  CHECK_THAT(listing, Catch::Contains("23:1: compound sensor `edges` reads its parts: give the "
                                      "free-space reading to the part's attribute, not to `g`"));
  CHECK_THAT(listing, Catch::Contains("25:17: compound sensor `edges` defines attribute `g` twice"));
  CHECK_THAT(listing, Catch::Contains("24:7: sensor `edges` has no attribute `q`"));
}

}  // namespace slp
