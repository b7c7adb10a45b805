# The front ends: the command line, the REPL, the reports' commands; the language is slp_language.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/interpreter/version.hpp @ONLY)

file(GLOB slp_interp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM slp_interp_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/fmt_library.cpp)
add_library(slp_interp STATIC ${slp_interp_sources})
target_include_directories(slp_interp PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slp_interp PUBLIC slp_language slp_lsp slp_names slp_grammar slp_runtime slp_bus CLI11::CLI11 LibEdit::LibEdit fmt::fmt
                      Threads::Threads)

add_executable(slp main.cpp)
target_link_libraries(slp PRIVATE slp_interp)

# Start-up (docs/performance.md, "Start-up"): the dynamic linker's work is most of a small command's
# time, so slp links the C++ runtime, fmt (its compiled part in fmt_library.cpp) and libedit with
# the libraries it needs statically, where their static libraries are installed (Debian's
# libstdc++-dev, libedit-dev, libtinfo-dev, libbsd-dev, libmd-dev): it then loads libc and libm
# alone. Not in the sanitizer and fuzzing builds, whose runtimes want the shared C++ library.
find_library(slp_static_edit NAMES libedit.a)
find_library(slp_static_tinfo NAMES libtinfo.a)
find_library(slp_static_bsd NAMES libbsd.a)
find_library(slp_static_md NAMES libmd.a)
mark_as_advanced(slp_static_edit slp_static_tinfo slp_static_bsd slp_static_md)
if(NOT SLP_SANITIZE AND NOT SLP_FUZZ)
  target_sources(slp PRIVATE fmt_library.cpp)
  target_link_options(slp PRIVATE -static-libstdc++ -static-libgcc -Wl,--as-needed)
  if(slp_static_edit AND slp_static_tinfo AND slp_static_bsd AND slp_static_md)
    target_link_libraries(slp PRIVATE ${slp_static_edit} ${slp_static_tinfo} ${slp_static_bsd} ${slp_static_md})
  endif()
endif()
set_target_properties(slp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
