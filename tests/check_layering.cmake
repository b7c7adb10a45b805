# Fails when a library, or a room of language/, includes a header it must not see (docs/style.md,
# *Layers* and *The rooms of language/*).
set(failures "")
function(forbid folder pattern what)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${folder}/*.hpp ${SOURCE_DIR}/${folder}/*.cpp)
  foreach(f ${files})
    file(STRINGS ${f} hits REGEX "${pattern}")
    if(hits)
      list(APPEND failures "${f}: ${what}: ${hits}")
    endif()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()
# names/ is below every other library: case folding and did-you-mean for grammar and runtime alike.
forbid(names "#include [<\"](grammar|runtime|language|interpreter|bus|tao|fmt|Eigen|CLI|dds)/"
       "names includes another library")
forbid(grammar "#include [<\"](runtime|interpreter)/" "grammar includes runtime or interpreter")
forbid(runtime "#include [<\"](grammar|interpreter)/" "runtime includes grammar or interpreter")
forbid(runtime "#include [<\"]tao/pegtl" "PEGTL outside grammar/")
forbid(interpreter "#include [<\"]tao/pegtl" "PEGTL outside grammar/")
forbid(language "#include [<\"]tao/pegtl" "PEGTL outside grammar/")
# The language is every front end's (the command line, the REPL, an editor service): no front end in it.
forbid(grammar "#include [<\"]language/" "grammar includes language")
forbid(runtime "#include [<\"]language/" "runtime includes language")
forbid(language "#include [<\"]interpreter/" "language includes the front ends (interpreter/)")
forbid(language "#include [<\"]CLI/" "CLI11 outside the front ends")
forbid(language "#include [<\"](histedit|editline/|readline/)" "line editing outside the front ends")
# LANGUAGE_LINKS: what slp_language links (tests/CMakeLists.txt), comma-separated.
string(REPLACE "," ";" language_links "${LANGUAGE_LINKS}")
if(NOT language_links)
  list(APPEND failures "LANGUAGE_LINKS not given: the test cannot see what slp_language links")
endif()
foreach(library ${language_links})
  if(library MATCHES "CLI11|LibEdit|edit|slp_interp")
    list(APPEND failures "slp_language links ${library}: a front end's library")
  endif()
  if(library MATCHES "slp_bus|CycloneDDS|ddsc")
    list(APPEND failures "slp_language links ${library}: the bus is the front end's (interpreter/bus_cell.hpp)")
  endif()
endforeach()
foreach(folder grammar runtime language interpreter)
  forbid(${folder} "#include [<\"](dds/|slp_msgs)" "Cyclone DDS outside bus/")
endforeach()
forbid(runtime "#include [<\"]bus/" "runtime includes bus")
# The language server (lsp/) is a front end above the language, below the `slp` program: no
# CLI11, no line editing, no bus; and nothing below it includes it. Its JSON library stays in it.
forbid(lsp "#include [<\"](interpreter|bus)/" "lsp includes the command line or the bus")
forbid(lsp "#include [<\"]CLI/" "CLI11 outside the front ends")
forbid(lsp "#include [<\"](histedit|editline/|readline/)" "line editing in the language server")
forbid(lsp "#include [<\"](tao/pegtl|dds/|slp_msgs)" "PEGTL or Cyclone DDS in the language server")
foreach(folder names grammar runtime language bus)
  forbid(${folder} "#include [<\"]lsp/" "a library below the language server includes it")
endforeach()
foreach(folder names grammar runtime language bus interpreter)
  forbid(${folder} "#include [<\"]nlohmann/" "nlohmann/json outside lsp/")
endforeach()
string(REPLACE "," ";" lsp_links "${LSP_LINKS}")
if(NOT lsp_links)
  list(APPEND failures "LSP_LINKS not given: the test cannot see what slp_lsp links")
endif()
foreach(library ${lsp_links})
  if(library MATCHES "CLI11|LibEdit|edit|slp_interp|slp_bus|CycloneDDS|ddsc")
    list(APPEND failures "slp_lsp links ${library}: the command line's, line editing's or the bus's")
  endif()
endforeach()
# The rooms of language/ (docs/style.md): the phases meet through values, each sees only those
# below it. The checks run nothing; the evaluator, the live cell and the run's outputs know no
# session.
function(forbid_files files pattern what)
  foreach(name ${files})
    set(f ${SOURCE_DIR}/language/${name})
    if(NOT EXISTS ${f})
      list(APPEND failures "${f}: a room of language/ the layering test knows is missing")
      continue()
    endif()
    file(STRINGS ${f} hits REGEX "${pattern}")
    if(hits)
      list(APPEND failures "${f}: ${what}: ${hits}")
    endif()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()
set(checks name_check.hpp name_check.cpp name_resolver.hpp name_resolver.cpp cell_checks.hpp
    cell_checks.cpp program_check.hpp program_check.cpp)
forbid_files("${checks}" "#include [<\"]language/(session|evaluator|live_cell|run_outputs|cell_names)\\.hpp"
             "the checks include what runs a program")
forbid_files("name_resolver.hpp;name_resolver.cpp" "#include [<\"]language/(name_check\\.cpp|cell_checks)"
             "the resolver includes the walk or the cell's checks")
# The bindings' table and the slots, which the checks fill and what runs a program reads, include
# neither.
forbid_files("resolution.hpp;resolution.cpp"
             "#include [<\"]language/(name_check|name_resolver|cell_checks|program_check|session|evaluator|cell_names)"
             "the bindings' table includes the checks or what runs a program")
set(runners evaluator.hpp evaluator_impl.hpp evaluator.cpp evaluator_motion.cpp evaluator_control.cpp
    evaluator_io.cpp cell_names.hpp cell_names.cpp live_cell.hpp live_cell.cpp
    run_outputs.hpp run_outputs.cpp run_options.hpp variables.hpp variables.cpp)
forbid_files("${runners}" "#include [<\"]language/session\\.hpp" "a room below the session includes it")
forbid_files("${runners}" "#include [<\"]language/(program_check|name_resolver|cell_checks)\\.hpp"
             "what runs a program includes the checks")
# The evaluator's class (evaluator_impl.hpp) is its rooms' own: everyone else sees evaluator.hpp.
foreach(folder names grammar runtime language lsp bus interpreter)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${folder}/*.hpp ${SOURCE_DIR}/${folder}/*.cpp)
  foreach(f ${files})
    get_filename_component(name ${f} NAME)
    if(NOT name MATCHES "^evaluator(_[a-z]+)?\\.cpp$")
      file(STRINGS ${f} hits REGEX "#include [<\"]language/evaluator_impl\\.hpp")
      if(hits)
        list(APPEND failures "${f}: outside the evaluator's rooms, includes its class: ${hits}")
      endif()
    endif()
  endforeach()
endforeach()
# A cell on the bus reaches the language as a RemoteCell (language/remote_cell.hpp) from the front end.
forbid(language "#include [<\"]bus/" "language includes bus (a front end's: interpreter/bus_cell.hpp)")
if(failures)
  string(REPLACE ";" "\n" text "${failures}")
  message(FATAL_ERROR "layering violated:\n${text}")
endif()
