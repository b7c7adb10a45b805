cmake_minimum_required(VERSION 3.25)
project(slp VERSION 0.1.0 LANGUAGES CXX C)  # C: the bus types idlc generates

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLP_WERROR "Treat compiler warnings as errors" OFF)
option(SLP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLP_BUILD_TESTS "Build the unit and script tests" ON)
option(SLP_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" OFF)
option(SLP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only: CC=clang-14 CXX=clang++-14)" OFF)

# Every dependency comes from Debian's packages (tools/bootstrap installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pegtl 3.2 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(LibEdit REQUIRED)
find_package(Threads REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)  # bus/ only: the device bus
find_package(nlohmann_json 3 REQUIRED)  # lsp/ only: the language server's JSON-RPC

add_compile_options(-Wall -Wextra -Wpedantic)
if(SLP_WERROR)
  add_compile_options(-Werror)
endif()
if(SLP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLP_FUZZ)
  # Both compilers: the bus's IDL types are generated C (bus/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR
      "SLP_FUZZ=ON needs clang with libFuzzer (CC=clang-14 CXX=clang++-14, tools/bootstrap installs it)")
  endif()
  # Every library is instrumented for coverage and checked; each target in fuzz/ adds libFuzzer's
  # main (-fsanitize=fuzzer). An error of either sanitizer is a crash the fuzzer reports.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(names)
add_subdirectory(grammar)
add_subdirectory(runtime)
add_subdirectory(bus)
add_subdirectory(language)
add_subdirectory(lsp)
add_subdirectory(interpreter)

if(SLP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SLP_FUZZ)
  add_subdirectory(fuzz)
endif()
