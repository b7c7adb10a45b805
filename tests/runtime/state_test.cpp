#include "runtime/state.hpp"

#include <catch2/catch.hpp>

#include <optional>

#include "layup_cell.hpp"
#include "runtime/definition_error.hpp"

namespace slp {

TEST_CASE("a state's intermediate point is its estimate plus its departure", "[state]") {
  StateTable states = test::layup_states();
  const State& end = *states.find("end");
  CHECK(end.name() == "END");
  CHECK(end.intermediate().vector() == Vector6{945, 0, 160, 0, 0, 0});
  CHECK(end.taught() == Pose(950, 0, 150, 0, 0, 0));
}

TEST_CASE("states never taught start at the origin", "[state]") {
  const State s("PARK", Correction(), Vector6::Zero(), Vector6::Zero());
  CHECK(s.estimate() == Pose());
}

TEST_CASE("an indexed working copy starts at the estimate, advances, and is discarded", "[state]") {
  StateTable states = test::layup_states();
  State& stack = *states.find("STACK");
  CHECK_FALSE(stack.is_indexing());
  CHECK(stack.working_copy() == stack.estimate());
  const Correction pitch = as_offset(Pose(40, 0, 0, 0, 0, 0));
  stack.advance_working_copy(pitch);
  stack.advance_working_copy(pitch);
  CHECK(stack.current().vector() == Vector6{580, -300, 100, 0, 0, 0});
  CHECK(stack.estimate().vector() == Vector6{500, -300, 100, 0, 0, 0});  // the taught value is kept
  stack.end_indexing();
  CHECK(stack.current() == stack.estimate());
}

TEST_CASE("negative system noise or tolerance is rejected naming the state and component", "[state]") {
  try {
    State("START", Correction(), Vector6{1, 1, 1, 0, 0, -1}, Vector6::Ones());
    FAIL("no error");
  } catch (const DefinitionError& e) {
    CHECK(std::string(e.what()) ==
          "state `START`: system noise of component t is -1; a variance cannot be negative");
    CHECK(e.kind() == DefinitionKind::state);
    CHECK(e.name() == "START");
  }
  CHECK_THROWS_WITH(State("END", Correction(), Vector6::Zero(), Vector6{0.1, 1, -1, 1, 1, 1}),
                    "state `END`: tolerance of component z is -1; a tolerance cannot be negative");
}

TEST_CASE("duplicate states and positions of unknown states are rejected", "[state]") {
  StateTable states = test::layup_states();
  CHECK_THROWS_WITH(states.add(State("start", Correction(), Vector6::Zero(), Vector6::Zero())),
                    "state `start` is defined twice (first as `START`)");
  try {
    states.teach("HOLE", Pose());
    FAIL("no error");
  } catch (const DefinitionError& e) {
    CHECK(std::string(e.what()) == "position of `HOLE`: no state `HOLE` is defined");
    CHECK(e.kind() == DefinitionKind::position);
  }
}

TEST_CASE("a state's slot is its place in the file, and a name reserved for a state keeps its slot",
          "[state][names]") {
  StateTable states = test::layup_states();  // STACK, SAFE, START, END
  REQUIRE(states.slot_count() == 4);
  CHECK(states.slot_of("start") == std::optional<std::size_t>(2));
  CHECK(states.at_slot(2) == states.find("START"));
  CHECK(states.find("START")->slot() == 2);
  CHECK_FALSE(states.slot_of("above"));
  // Two states a program will teach, reserved in this order, created in the other.
  CHECK(states.reserve("Above") == 4);
  CHECK(states.reserve("here") == 5);
  CHECK(states.reserve("ABOVE") == 4);  // reserved already
  CHECK(states.slot_count() == 6);
  CHECK(states.at_slot(4) == nullptr);
  CHECK(states.find("above") == nullptr);  // not a state until it is added
  CHECK(states.size() == 4);
  State& here = states.add(State("HERE", Correction(), Vector6::Zero(), Vector6::Zero()));
  State& above = states.add(State("above", Correction(), Vector6::Zero(), Vector6::Zero()));
  CHECK(states.at_slot(5) == &here);
  CHECK(states.at_slot(4) == &above);
  CHECK(above.slot() == 4);
  CHECK(states.slot_of("above") == std::optional<std::size_t>(4));
  CHECK(states.reserve("here") == 5);  // a state already: its slot
  CHECK(states.slot_count() == 6);
  // A state no name was reserved for takes the next slot.
  CHECK(states.add(State("PARK", Correction(), Vector6::Zero(), Vector6::Zero())).slot() == 6);
}

TEST_CASE("a state table's stamp is its own, and a copy's is the same", "[state][names]") {
  const StateTable one = test::layup_states();
  const StateTable other = test::layup_states();
  const StateTable copy = one;
  CHECK(one.stamp() != other.stamp());
  CHECK(copy.stamp() == one.stamp());
}

TEST_CASE("a state table counts its searches by name, never a search by slot", "[state][names]") {
  StateTable states = test::layup_states();
  const std::size_t before = states.lookups();
  CHECK(states.at_slot(1) != nullptr);
  CHECK(states.lookups() == before);
  CHECK(states.find("safe") != nullptr);
  CHECK(states.slot_of("safe"));
  CHECK(states.lookups() > before + 1);
}

}  // namespace slp
