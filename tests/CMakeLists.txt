find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 executable per library; the test files mirror the library's headers.
set(slp_test_libraries_names slp_names)
set(slp_test_libraries_grammar slp_grammar taocpp::pegtl)  # the grammar test runs PEGTL's analyze()
set(slp_test_libraries_runtime slp_runtime)
set(slp_test_libraries_language slp_language)
set(slp_test_libraries_interpreter slp_interp)
set(slp_test_libraries_lsp slp_lsp)
set(slp_test_libraries_bus slp_bus slp_msgs slp_devices CycloneDDS::ddsc)  # the wire tests read the generated types
foreach(folder names grammar runtime language lsp interpreter bus)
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

# The language server against `slp check` (tests/lsp_client.cpp): every check script whose
# command line is the check of its file alone, and every program, opened by a scripted client; the
# diagnostics it publishes must be the check's.
add_executable(lsp_client lsp_client.cpp)
target_link_libraries(lsp_client PRIVATE nlohmann_json::nlohmann_json)
set(lsp_programs)
file(GLOB_RECURSE check_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check/*.slp)
foreach(script ${check_scripts})
  file(STRINGS ${script} args REGEX "^# args: ")
  if(args MATCHES "^# args: check (--format json |--verbose )?{file}$")
    list(APPEND lsp_programs ${script})
  endif()
endforeach()
file(GLOB programs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/programs/*.slp)
list(APPEND lsp_programs ${programs})
add_test(NAME lsp/equals-check COMMAND lsp_client $<TARGET_FILE:slp> ${lsp_programs})
set_tests_properties(lsp/equals-check PROPERTIES TIMEOUT 300)

# `slp lsp` with a real client: headless Neovim 0.7 (tests/lsp/neovim_test.sh); skipped only where
# nvim is missing.
add_test(NAME lsp/neovim COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lsp/neovim_test.sh $<TARGET_FILE:slp>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(lsp/neovim PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The report page in a real browser: headless Chromium (tests/report/browser_test.sh) loads the
# page of a run and of a study; the screenshots are compared by png_diff (libpng). Skipped only
# where chromium is missing or cannot start (and not then with SLP_REQUIRE_BROWSER=1, as in CI).
find_package(PNG REQUIRED)
add_executable(png_diff report/png_diff.cpp)
target_link_libraries(png_diff PRIVATE PNG::PNG)
add_test(NAME report/browser COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.sh $<TARGET_FILE:slp>
  ${PROJECT_SOURCE_DIR} $<TARGET_FILE:png_diff>)
set_tests_properties(report/browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# Every program's events (--events) against its summary, trace, output commands and lines
# (tests/report/events_test.sh, events_check.pl).
add_test(NAME report/events COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report/events_test.sh $<TARGET_FILE:slp>
  ${PROJECT_SOURCE_DIR})
set_tests_properties(report/events PROPERTIES TIMEOUT 300)

# The layering of docs/style.md: grammar and runtime never include each other, PEGTL stays in grammar,
# the language (language/) has no front end: no interpreter/, CLI11 or line editing, included or linked.
# What slp_language links, and what those targets link in turn.
get_target_property(slp_language_links slp_language LINK_LIBRARIES)
foreach(library ${slp_language_links})
  if(TARGET ${library})
    get_target_property(imported ${library} IMPORTED)
    if(NOT imported)
      get_target_property(links ${library} LINK_LIBRARIES)
      if(links)
        list(APPEND slp_language_links ${links})
      endif()
    endif()
  endif()
endforeach()
string(REPLACE ";" "," slp_language_links "${slp_language_links}")
get_target_property(slp_lsp_links slp_lsp LINK_LIBRARIES)  # the language server's, directly
string(REPLACE ";" "," slp_lsp_links "${slp_lsp_links}")
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  "-DLANGUAGE_LINKS=${slp_language_links}" "-DLSP_LINKS=${slp_lsp_links}"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

# The docs stand alone (issue 16): links and `.md` names only of files in the repository.
add_test(NAME docs_stand_alone COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.cmake)

# No function of language/, interpreter/ or runtime/ over 100 lines that docs/style.md's table does
# not name with why (tools/function_sizes; skipped where Universal Ctags is missing).
add_test(NAME function_sizes COMMAND ${PROJECT_SOURCE_DIR}/tools/function_sizes --check)
set_tests_properties(function_sizes PROPERTIES SKIP_RETURN_CODE 77)

# Test names CTest discovery can carry.
add_test(NAME format COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
add_test(NAME test_names COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)
# The fuzz targets' dictionary is what the sources give (fuzz/run checks it too, in CI's last
# step: a keyword added without it failed there only).
add_test(NAME fuzz_dictionary COMMAND ${PROJECT_SOURCE_DIR}/fuzz/make_dict --check
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# `slp repl` in a pseudo-terminal, driven by tmux (tests/repl); skipped only where tmux is missing.
add_test(NAME repl/terminal COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repl/terminal_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR}/definitions/layup)
set_tests_properties(repl/terminal PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# docs/repl.md's transcript, typed into a pseudo-terminal and piped in (tests/repl/transcript_test.sh).
add_test(NAME repl/transcript COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repl/transcript_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR})
set_tests_properties(repl/transcript PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# `slp define` (tests/define): answers piped in, the files written compared byte for byte with
# tests/define/expected and the transcript with docs/definitions.md; and in a pseudo-terminal (tmux).
add_test(NAME define/pipe COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/define/pipe_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR})
set_tests_properties(define/pipe PROPERTIES TIMEOUT 300)
add_test(NAME define/terminal COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/define/terminal_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR}/definitions/layup)
set_tests_properties(define/terminal PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The cell across processes (tests/bus/cross_process_test.sh): each test starts its own `slp slave`
# on loopback and a DDS domain of its own (so they run in parallel), and ends it. bus_intruder is
# the participant that tries to command a secured cell.
add_executable(bus_intruder bus/intruder/bus_intruder.cpp)
target_link_libraries(bus_intruder PRIVATE slp_bus slp_msgs CycloneDDS::ddsc)
# The first of the DDS domains the bus tests use, one each: another checkout running its bus tests at
# the same time on this machine needs another (-DSLP_BUS_TEST_DOMAIN=100, say).
set(SLP_BUS_TEST_DOMAIN 180 CACHE STRING "The first DDS domain id of the bus tests (0 to 210)")
set(bus_domain ${SLP_BUS_TEST_DOMAIN})
foreach(mode same-output slave-killed no-slave slave-late error-code wrong-count malformed-nan
        malformed-code malformed-seq liveliness-lost restart-resume two-partitions stream stream-stale
        secured digital-io missing-device real-cell motion-limit sensor-max-age stream-forged)
  add_test(NAME bus/${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/cross_process_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} ${bus_domain} $<TARGET_FILE:bus_intruder>)
  set_tests_properties(bus/${mode} PROPERTIES TIMEOUT 300)
  math(EXPR bus_domain "${bus_domain} + 1")
endforeach()
# The hostile participant's modes (issue 23) on domains 211 up, above the unit tests' (docs/devices.md).
set(bus_domain 211)
foreach(mode hostile-values forged-names flood one-run lost-writer duplicates own-stall)
  add_test(NAME bus/${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/cross_process_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} ${bus_domain} $<TARGET_FILE:bus_intruder>)
  set_tests_properties(bus/${mode} PROPERTIES TIMEOUT 300)
  math(EXPR bus_domain "${bus_domain} + 1")
endforeach()
# Issue 23's later modes on domains 221 up (218-219 are the unit tests of I/O lines).
set(bus_domain 221)
foreach(mode secured-expiry first-contact real-hold)
  add_test(NAME bus/${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/cross_process_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} ${bus_domain} $<TARGET_FILE:bus_intruder>)
  set_tests_properties(bus/${mode} PROPERTIES TIMEOUT 300)
  math(EXPR bus_domain "${bus_domain} + 1")
endforeach()
# Every program of programs/ and programs/studies/ across processes, against in process.
add_test(NAME bus/every-program COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/every_program_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} 179)
set_tests_properties(bus/every-program PROPERTIES TIMEOUT 900)

# What answers on the bus, the devices file, the REPL across processes (tests/bus/devices_test.sh):
# domains 150-159, each test its own, its own slaves started and ended.
set(bus_domain 150)
foreach(mode listing nothing devices-file partitions repl io)
  add_test(NAME bus/devices-${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bus/devices_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} ${bus_domain})
  set_tests_properties(bus/devices-${mode} PROPERTIES TIMEOUT 300)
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
# The example outputs of docs/commands.md and docs/devices.md, each after its `<!-- output checked:
# ID -->` line, are what slp prints (tests/docs_outputs.sh); the bus's on DDS domain 157, its own.
add_test(NAME docs/outputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs_outputs.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} 157)
set_tests_properties(docs/outputs PROPERTIES TIMEOUT 300)

# Record and replay (tests/replay): every program recorded and replayed bit for bit, and the edges
# one mode a test (the bus mode on DDS domain 170, a slave of its own).
add_test(NAME replay/every-program COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/replay/every_program_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR})
set_tests_properties(replay/every-program PROPERTIES TIMEOUT 600)
foreach(mode changed cycles damaged readings outputs bus)
  add_test(NAME replay/${mode} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay_test.sh ${mode}
    $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} 170)
  set_tests_properties(replay/${mode} PROPERTIES TIMEOUT 300)
endforeach()
# Files other tools open (tests/outputs): the wide trace of every program read back against its
# long trace.
add_test(NAME outputs/wide-trace COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/outputs/wide_trace_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR})
set_tests_properties(outputs/wide-trace PROPERTIES TIMEOUT 300)
# `--mcap`: read back by a reader of the test's own (tests/outputs/mcap_dump.cpp), against the trace.
add_executable(mcap_dump outputs/mcap_dump.cpp)
target_link_libraries(mcap_dump PRIVATE nlohmann_json::nlohmann_json)
add_test(NAME outputs/mcap COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/outputs/mcap_test.sh
  $<TARGET_FILE:slp> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:mcap_dump>)
set_tests_properties(outputs/mcap PROPERTIES TIMEOUT 300)
