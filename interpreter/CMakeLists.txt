# The front ends: the command line, the REPL, the reports' commands; the language is slp_language.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/interpreter/version.hpp @ONLY)

file(GLOB slp_interp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM slp_interp_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(slp_interp STATIC ${slp_interp_sources})
target_include_directories(slp_interp PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slp_interp PUBLIC slp_language slp_lsp slp_names slp_grammar slp_runtime slp_bus CLI11::CLI11 LibEdit::LibEdit fmt::fmt
                      Threads::Threads)

add_executable(slp main.cpp)
target_link_libraries(slp PRIVATE slp_interp)
set_target_properties(slp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
