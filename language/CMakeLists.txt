# The language: the checks and the evaluator, for every front end (the command line, the REPL, a
# future editor service). Links no CLI11 and no line editing (tests/check_layering.cmake).
file(GLOB slp_language_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_language STATIC ${slp_language_sources})
target_include_directories(slp_language PUBLIC ${PROJECT_SOURCE_DIR})
# No slp_bus: a cell on the bus reaches the evaluator as a RemoteCell (remote_cell.hpp) from the
# front end (interpreter/bus_cell.hpp).
target_link_libraries(slp_language PUBLIC slp_names slp_grammar slp_runtime fmt::fmt Threads::Threads)
