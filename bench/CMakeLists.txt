# Benchmarks (not timed tests). signal_bench: spectra of a raw float64 file, timed and compared
# with scipy/numpy by bench/signal_bench.py (run it with /usr/bin/python3).
add_executable(signal_bench signal_bench.cpp)
target_link_libraries(signal_bench PRIVATE roughvib_signal nlohmann_json::nlohmann_json)
