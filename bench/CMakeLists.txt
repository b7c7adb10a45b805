# Benchmarks: built with -DSLP_BUILD_BENCH=ON, run by bench/*.sh; never part of the tests.
add_executable(generate_program generate_program.cpp)
