# Benchmarks (Google Benchmark). Run full-size once, by hand; see each file's header.
find_package(benchmark REQUIRED)

# TDMS chunked import: 1 GiB generated in /tmp, throughput and peak RSS (io-binary).
add_executable(io_tdms_bench io_tdms_bench.cpp)
target_link_libraries(io_tdms_bench PRIVATE roughvib_io benchmark::benchmark)
target_include_directories(io_tdms_bench PRIVATE ${PROJECT_SOURCE_DIR})
