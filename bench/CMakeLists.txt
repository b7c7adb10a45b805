# Benchmarks: built with -DSLP_BUILD_BENCH=ON, run by bench/*.sh; never part of the tests.
add_executable(generate_program generate_program.cpp)

# The servo engine's work per feedback iteration (bench/engine_bench.cpp).
find_package(benchmark REQUIRED)
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE slp_runtime benchmark::benchmark)

# A servo iteration's round trip across processes over the bus (bench/bus_round_trip.cpp).
add_executable(bus_round_trip bus_round_trip.cpp)
target_link_libraries(bus_round_trip PRIVATE slp_bus)

# The language server's diagnostics after a change (bench/lsp_bench.cpp, bench/lsp_bench.sh).
add_executable(lsp_bench lsp_bench.cpp)
target_link_libraries(lsp_bench PRIVATE slp_lsp)
