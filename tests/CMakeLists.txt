find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 executable per library; the test files mirror the library's headers.
set(slp_test_libraries_grammar slp_grammar taocpp::pegtl)  # the grammar test runs PEGTL's analyze()
set(slp_test_libraries_runtime slp_runtime)
set(slp_test_libraries_interpreter slp_interp)
set(slp_test_libraries_bus slp_bus slp_msgs CycloneDDS::ddsc)  # wire_names_test reads the generated types
foreach(folder grammar runtime interpreter bus)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(test_sources)
    add_executable(test_${folder} ${test_sources})
    target_link_libraries(test_${folder} PRIVATE ${slp_test_libraries_${folder}} Catch2::Catch2WithMain)
    target_compile_definitions(test_${folder} PRIVATE
      SLP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLP_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/definitions")
    catch_discover_tests(test_${folder} TEST_PREFIX "${folder}/" PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# Script tests: every .slp under tests/scripts and programs/, with inline expectations.
add_executable(script_runner script_runner.cpp)
file(GLOB_RECURSE slp_scripts CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*.slp ${PROJECT_SOURCE_DIR}/programs/*.slp)
foreach(script ${slp_scripts})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${script})
  add_test(NAME script/${name} COMMAND script_runner $<TARGET_FILE:slp> ${script})
  set_tests_properties(script/${name} PROPERTIES TIMEOUT 600)
endforeach()

# The layering of STYLE.md: grammar and runtime never include each other, PEGTL stays in grammar.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

# Test names CTest discovery can carry.
add_test(NAME test_names COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)

# `slp repl` in a pseudo-terminal, driven by tmux (tests/repl); skipped only where tmux is missing.
add_test(NAME repl/terminal COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repl/terminal_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR}/definitions/layup)
set_tests_properties(repl/terminal PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The cell across processes (tests/bus/cross_process_test.sh): each test starts its own `slp slave`
# on loopback and a DDS domain of its own (so they run in parallel), and ends it.
set(bus_domain 180)
foreach(mode same-output slave-killed no-slave)
  add_test(NAME bus/${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/cross_process_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} ${bus_domain})
  set_tests_properties(bus/${mode} PROPERTIES TIMEOUT 300)
  math(EXPR bus_domain "${bus_domain} + 1")
endforeach()

# Hostile input (tests/hostile/*.cases): each table's cases under CPU and memory limits.
add_executable(hostile_runner hostile_runner.cpp)
set(hostile_flags)
if(SLP_SANITIZE)
  set(hostile_flags --sanitized)
endif()
file(GLOB hostile_tables CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hostile/*.cases)
foreach(table ${hostile_tables})
  get_filename_component(name ${table} NAME_WE)
  add_test(NAME hostile/${name} COMMAND hostile_runner --slp $<TARGET_FILE:slp>
    --source ${PROJECT_SOURCE_DIR} ${hostile_flags} ${table})
  set_tests_properties(hostile/${name} PROPERTIES TIMEOUT 1500)
endforeach()

# docs/language.md's examples for the peg-transfer cell check clean (tests/docs_examples.sh).
add_test(NAME docs/language_examples COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR})
