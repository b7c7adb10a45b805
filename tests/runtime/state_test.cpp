#include "runtime/state.hpp"

#include <catch2/catch.hpp>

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

}  // namespace slp
