# Benchmarks (Google Benchmark and peer-comparison scripts); not part of ctest: speed is measured
# here, never in unit tests. Each module adds its own executable.
find_package(benchmark REQUIRED)

# Simulator (issue 5): throughput; bench/sim_vs_siconos.py compares with Siconos.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE roughvib_sim benchmark::benchmark)

# Spectra (issue 4): signal_bench times a raw float64 file; bench/signal_bench.py runs it beside
# scipy/numpy (run it with /usr/bin/python3).
add_executable(signal_bench signal_bench.cpp)
target_link_libraries(signal_bench PRIVATE roughvib_signal nlohmann_json::nlohmann_json)

# Fits (issue 7): bench/fit_vs_lmfit.py runs fit_bench beside lmfit.
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE roughvib_fit benchmark::benchmark)
target_compile_definitions(fit_bench PRIVATE ROUGHVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Importers (issue 3): 1 GiB CSV -> HDF5 in bounded memory; run build/bin/bench_io_import.
add_executable(bench_io_import io_import_bench.cpp)
target_link_libraries(bench_io_import PRIVATE roughvib_io benchmark::benchmark)

# TDMS chunked import: 1 GiB generated in /tmp, throughput and peak RSS (io-binary).
add_executable(io_tdms_bench io_tdms_bench.cpp)
target_link_libraries(io_tdms_bench PRIVATE roughvib_io benchmark::benchmark)
target_include_directories(io_tdms_bench PRIVATE ${PROJECT_SOURCE_DIR})

if(NOT DEFINED ROUGHVIB_SHARED_DIR)
  set(ROUGHVIB_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")
endif()

# Lemke's method on the rank-2 flat-slider LCPs, a frictional flat slider and the Siconos set;
# Siconos's own lcp_lexicolemke (libsiconos-numerics-dev) in the same binary when available.
add_executable(lcp_bench lcp_bench.cpp)
target_link_libraries(lcp_bench PRIVATE roughvib_sim benchmark::benchmark)
target_compile_definitions(lcp_bench PRIVATE ROUGHVIB_SHARED_DIR="${ROUGHVIB_SHARED_DIR}")
find_path(SICONOS_NUMERICS_INCLUDE_DIR LCP_Solvers.h PATH_SUFFIXES siconos/numerics)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
if(SICONOS_NUMERICS_INCLUDE_DIR AND SICONOS_NUMERICS_LIBRARY)
  target_include_directories(lcp_bench SYSTEM PRIVATE ${SICONOS_NUMERICS_INCLUDE_DIR}
                             ${SICONOS_NUMERICS_INCLUDE_DIR}/..)
  target_link_libraries(lcp_bench PRIVATE ${SICONOS_NUMERICS_LIBRARY})
  target_compile_definitions(lcp_bench PRIVATE ROUGHVIB_HAVE_SICONOS=1)
  message(STATUS "lcp_bench: comparing with Siconos (${SICONOS_NUMERICS_LIBRARY})")
else()
  message(STATUS "lcp_bench: libsiconos-numerics-dev not found, Siconos comparison left out")
endif()

# Section 4.4 (issue 6): the whole Fig. 11 study timed, thread scaling, ratio against the
# paper's fixed-step method; run build/bin/rough_bench (JSON on stdout).
add_executable(rough_bench rough_bench.cpp)
target_link_libraries(rough_bench PRIVATE roughvib_study nlohmann_json::nlohmann_json)
target_compile_definitions(rough_bench PRIVATE ROUGHVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Campaign-level steps against the number of recordings (issue 34): the structural-line step and
# the whole chain after the record analysis on N synthetic recordings; run
# build/bin/campaign_scale_bench [N ...] (JSON on stdout).
add_executable(campaign_scale_bench campaign_scale_bench.cpp)
target_link_libraries(campaign_scale_bench PRIVATE roughvib_campaign nlohmann_json::nlohmann_json)
