# Benchmarks (not part of ctest): speed is measured here, never in unit tests.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE roughvib_sim benchmark::benchmark)
# Benchmarks (not timed tests). signal_bench: spectra of a raw float64 file, timed and compared
# with scipy/numpy by bench/signal_bench.py (run it with /usr/bin/python3).
add_executable(signal_bench signal_bench.cpp)
target_link_libraries(signal_bench PRIVATE roughvib_signal nlohmann_json::nlohmann_json)
