# Benchmarks (Google Benchmark); not part of ctest. Each module adds its own executable here.
find_package(benchmark REQUIRED)

# Fits (issue 7): bench/fit_vs_lmfit.py runs fit_bench beside lmfit.
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE roughvib_fit benchmark::benchmark)
target_compile_definitions(fit_bench PRIVATE ROUGHVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
