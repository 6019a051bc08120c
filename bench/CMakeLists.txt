# Benchmarks (Google Benchmark). Not part of ctest: run build/bin/bench_* by hand.
find_package(benchmark REQUIRED)

add_executable(bench_io_import io_import_bench.cpp)
target_link_libraries(bench_io_import PRIVATE roughvib_io benchmark::benchmark)
