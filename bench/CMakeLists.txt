# Benchmarks (not part of ctest): speed is measured here, never in unit tests.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE roughvib_sim benchmark::benchmark)
