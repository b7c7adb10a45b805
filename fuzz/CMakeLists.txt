# libFuzzer targets (docs/building.md, "Fuzzing"). Configured with -DSLP_FUZZ=ON and clang, which
# compiles the libraries with -fsanitize=fuzzer-no-link,address,undefined (the top-level file).
add_library(slp_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(slp_fuzz_support PUBLIC slp_interp)
target_compile_definitions(slp_fuzz_support PUBLIC SLP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(slp_fuzz_targets fuzz_check fuzz_definitions fuzz_learned_model fuzz_repl fuzz_lsp fuzz_record)
foreach(target ${slp_fuzz_targets})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE slp_fuzz_support slp_lsp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(fuzz_targets DEPENDS ${slp_fuzz_targets} slp)
