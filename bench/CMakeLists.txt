# Benchmarks (Google Benchmark). Run full-size, once, on a quiet machine; see README.
find_package(benchmark REQUIRED)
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
